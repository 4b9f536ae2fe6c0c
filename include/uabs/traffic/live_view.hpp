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

class LiveView {
 public:
  virtual ~LiveView() = default;

  /// Shows the UABS at `uabs` (metres, the traffic's frame) with a coverage disc of
  /// `coverage_radius_m` and highlights the `covered` vehicles. Throws SimulationError if
  /// the viewer is gone (e.g. the sumo-gui window was closed).
  virtual void show(const Vec2& uabs, double coverage_radius_m, std::span<const VehicleId> covered) = 0;

  /// Screenshots saved so far (absolute paths), in order.
  virtual const std::vector<std::string>& screenshots() const = 0;
};

}  // namespace uabs::traffic
