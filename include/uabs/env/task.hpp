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
#include "uabs/radio/channel.hpp"

namespace uabs::env {

/// The UABS: start position, altitude and speed; for a fleet (env::FleetEnv) the number
/// U of UABS and the starts of UABS 1..U-1, all sharing altitude, speed and moves.
struct UabsConfig {
  std::array<double, 2> start{0.0, 0.0};  ///< p_u[0] [m] (of UABS 0 in a fleet)
  double altitude_m = 100.0;              ///< constant flight height above the GUE antennas
  double speed_mps = 20.0;                ///< v_u (Table I)
  DiagonalStep diagonal = DiagonalStep::UnitSpeed;
  int count = 1;                                       ///< U (1: the paper)
  std::vector<std::array<double, 2>> other_starts;     ///< p_u[0] of UABS 1..U-1; empty: all at `start`

  Vec2 startPosition() const { return {start[0], start[1]}; }
  /// p_u[0] of UABS 0..U-1.
  std::vector<Vec2> startPositions() const {
    std::vector<Vec2> out(static_cast<std::size_t>(count), startPosition());
    for (std::size_t k = 0; k < other_starts.size() && k + 1 < out.size(); ++k)
      out[k + 1] = Vec2(other_starts[k][0], other_starts[k][1]);
    return out;
  }

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("start", start, any(), "UABS start position p_u[0] = [x, y] [m], inside the area");
    v("altitude_m", altitude_m, between(1.0, 10000.0), "UABS altitude above the GUE antennas [m]");
    v("speed_mps", speed_mps, between(0.0, 1000.0), "UABS speed v_u [m/s] (Table I)");
    v("diagonal", diagonal, any(), "unit_speed: every move covers v_u dt; per_axis: diagonals cover sqrt(2) v_u dt");
    v("count", count, between(1, 1000), "U: number of UABS (1: the paper; U > 1 only through env::FleetEnv so far)");
    v("other_starts", other_starts, any(), "start positions [[x, y], ...] of UABS 1..U-1 [m]; [] = all at start");
  }
  template <class R>
  void validate(const R& r) const {
    if (!other_starts.empty() && other_starts.size() + 1 != static_cast<std::size_t>(count))
      r.failField("other_starts", "has " + std::to_string(other_starts.size()) + " entries; U = " +
                                      std::to_string(count) + " needs U - 1 (or none: every UABS starts at start)");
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
    for (std::size_t k = 0; k < uabs.other_starts.size(); ++k)
      if (!area.contains(Vec2(uabs.other_starts[k][0], uabs.other_starts[k][1])))
        r.failField("uabs", "other_starts[" + std::to_string(k) + "] lies outside the area");
  }
};

}  // namespace uabs::env
