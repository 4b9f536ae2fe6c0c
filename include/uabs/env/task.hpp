#pragma once
/// \file task.hpp
/// A learning task tau_0 = [p_u[0], tau] (Section II-A): the UABS start position and a
/// traffic pattern, together with the radio and motion parameters every episode of the
/// task shares. The traffic pattern itself lives behind a traffic::TrafficSource.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/core/geometry.hpp"
#include "uabs/env/action.hpp"
#include "uabs/env/fleet.hpp"
#include "uabs/radio/channel.hpp"

namespace uabs::env {

/// The UABS: start position, altitude and speed (of every UABS of a fleet: altitude,
/// speed and moves are shared; the fleet's own settings are env::FleetConfig, fleet.hpp).
struct UabsConfig {
  std::array<double, 2> start{0.0, 0.0};  ///< p_u[0] [m] (of UABS 0 in a fleet)
  double altitude_m = 100.0;              ///< constant flight height above the GUE antennas
  double speed_mps = 20.0;                ///< v_u (Table I)
  DiagonalStep diagonal = DiagonalStep::UnitSpeed;
  /// Read, never written: `count` and `other_starts` were the fleet's keys before the
  /// `fleet` section (fleet.size, fleet.starts). The stored configuration of a state
  /// folder written then (service.json, live.json) has them at their one-UABS values, 1 and
  /// []; those values are accepted so that such a folder restarts unchanged, any other
  /// is an error that names the new key.
  int legacy_count = 1;
  std::vector<std::array<double, 2>> legacy_other_starts;

  Vec2 startPosition() const { return {start[0], start[1]}; }

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("start", start, any(), "UABS start position p_u[0] = [x, y] [m], inside the area (of UABS 0 in a fleet)");
    v("altitude_m", altitude_m, between(1.0, 10000.0), "UABS altitude above the GUE antennas [m]");
    v("speed_mps", speed_mps, between(0.0, 1000.0), "UABS speed v_u [m/s] (Table I)");
    v("diagonal", diagonal, any(), "unit_speed: every move covers v_u dt; per_axis: diagonals cover sqrt(2) v_u dt");
    if constexpr (config::kReading<V>) {
      v("count", legacy_count, any(), "");
      v("other_starts", legacy_other_starts, any(), "");
    }
  }
  template <class R>
  void validate(const R& r) const {
    if (legacy_count != 1)
      r.failField("count", "is now fleet.size (task.uabs.count is read only at 1, as stored state folders have it)");
    if (!legacy_other_starts.empty())
      r.failField("other_starts", "is now fleet.starts (task.uabs.other_starts is read only as [], as stored state "
                                  "folders have it)");
  }
};

/// Everything about a task except the traffic: area, horizon, packets, UABS, radio.
struct TaskParams {
  Area area{0.0, 0.0, 1500.0, 900.0};  ///< operating area; the UABS never leaves it
  int horizon_steps = 300;             ///< T: steps per episode
  double step_s = 1.0;                 ///< t (Table I): seconds per step
  int c_max = 10;                      ///< C_max: packets the UABS receives per step at most
  double p_msg = 1.0;                  ///< probability that an active GUE makes a packet in a step
  UabsConfig uabs;
  radio::ChannelConfig radio;
  /// The fleet (U, separation, starts of UABS 1..U-1, C_max per UABS, association,
  /// channel): not a field of `task` but the configuration's `fleet` section, which
  /// runner::taskParams copies in; the tasks layer fills `fleet.starts` per task.
  FleetConfig fleet;

  /// p_u[0] of UABS 0..U-1: UABS 0 at uabs.start, UABS 1..U-1 at fleet.starts (the one
  /// home of that order; the fleet's starts before tasks::placeFleet has drawn them are
  /// UABS 0's alone).
  std::vector<Vec2> fleetStarts() const {
    std::vector<Vec2> all{uabs.startPosition()};
    for (const auto& s : fleet.starts) all.emplace_back(s[0], s[1]);
    return all;
  }
  /// The inverse: UABS 0 to uabs.start, UABS 1..U-1 to fleet.starts (one UABS: []).
  void setFleetStarts(const std::vector<Vec2>& all) {
    uabs.start = {all.at(0).x(), all.at(0).y()};
    fleet.starts.clear();
    for (std::size_t u = 1; u < all.size(); ++u) fleet.starts.push_back({all[u].x(), all[u].y()});
  }

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("area", area, any(), "operating area [m] in the traffic's frame (SUMO net x/y)");
    v("horizon_steps", horizon_steps, between(1, 1000000), "T: time steps per episode");
    v("step_s", step_s, between(0.001, 3600.0), "t (Table I): seconds per time step");
    v("c_max", c_max, between(0, 1000000), "C_max (Table I): most packets received per step");
    v("p_msg", p_msg, probability(), "p_msg (Table I): packet probability per GUE per step");
    v("uabs", uabs, any(), "the UABS");
    v("radio", radio, any(), "air-to-ground channel (Section II-B)");
  }

  template <class R>
  void validate(const R& r) const {
    if (!area.contains(uabs.startPosition())) r.failField("uabs", "start position lies outside the area");
  }
};

}  // namespace uabs::env
