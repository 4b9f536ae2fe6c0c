#pragma once
/// \file live_view.hpp
/// Watching an episode as it runs: the hook a traffic source offers (TrafficSource::
/// liveView()) when it drives a viewer, today sumo-gui over TraCI (sumo_traffic.hpp).
///
/// The env, in GUI mode, calls after reset() and after every step():
/// \code
///   if (auto* view = source.liveView())
///     view->show(p_u, coverage_radius_m, covered_ids);
/// \endcode
/// where `coverage_radius_m` is the horizontal radius of the coverage disc drawn around the
/// UABS (e.g. from radio::Channel::maxCoveredDistance and the altitude) and `covered_ids`
/// are the ids (as in TrafficSource::vehicles()) of the ground vehicles covered at this
/// step. The view draws the UABS as a point of interest, the disc as a translucent polygon
/// that follows it, colours covered vehicles, paces the steps (real-time factor) and saves
/// screenshots, as its configuration says (SumoGuiConfig).

#include <span>

#include "uabs/core/geometry.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::traffic {

/// One UABS as a view draws it: its position, its coverage disc and its users (the
/// vehicles it covers; in a fleet, those it serves).
struct ViewMark {
  Vec2 position = Vec2::Zero();
  double coverage_radius_m = 0.0;
  std::span<const VehicleId> users;
};

class LiveView {
 public:
  virtual ~LiveView() = default;

  /// Shows every UABS of `fleet` (metres, the traffic's frame) with its coverage disc and
  /// highlights its users. One UABS is drawn in the view's UABS colours; a fleet (two or
  /// more) in one colour per UABS, its disc and its users in that colour. Throws
  /// SimulationError if the viewer is gone (e.g. the sumo-gui window was closed).
  virtual void showFleet(std::span<const ViewMark> fleet) = 0;

  /// One UABS at `uabs` with a disc of `coverage_radius_m` and its `covered` vehicles.
  void show(const Vec2& uabs, double coverage_radius_m, std::span<const VehicleId> covered) {
    const ViewMark one{uabs, coverage_radius_m, covered};
    showFleet(std::span<const ViewMark>(&one, 1));
  }

  /// Screenshots saved so far (absolute paths), in order.
  virtual const std::vector<std::string>& screenshots() const = 0;
};

}  // namespace uabs::traffic
