#pragma once
/// \file toy.hpp
/// The toy example of Section IV-A: a 40 m x 40 m square, G = 3 GUEs at 1 m/s starting at
/// t_g = 1, 2, 3 from the bottom-right corner (40, 0) and moving along the perimeter,
/// clockwise in task 1 and counter-clockwise in task 2; the UABS starts at p_u[0] =
/// [20, 0]. Tasks alternate with the index i (even i: clockwise).
///
/// The radio values that make the toy work (Table I's SNR_th = 50 dB cannot be reached)
/// are the toy preset's, see docs/model.md.

#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/task.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace uabs::env {

struct ToyConfig {
  double side_m = 40.0;                ///< the square is [0, side]^2
  double vehicle_speed_mps = 1.0;      ///< v_g
  std::vector<int> start_steps{1, 2, 3};  ///< t_g, one per GUE (G = its size)

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("side_m", side_m, positive(), "side of the square area [m]");
    v("vehicle_speed_mps", vehicle_speed_mps, positive(), "GUE speed v_g [m/s]");
    v("start_steps", start_steps, atLeast(0), "t_g of each GUE (G = number of entries)");
  }
  template <class R>
  void validate(const R& r) const {
    if (start_steps.empty()) r.failField("start_steps", "needs at least one GUE");
  }
};

/// Task i of the toy stream: clockwise for even i, counter-clockwise for odd i.
inline bool toyClockwise(int task_index) noexcept { return task_index % 2 == 0; }

/// The perimeter path from the bottom-right corner, once around the square.
std::vector<Vec2> toyPerimeter(double side_m, bool clockwise);

/// The GUEs of a toy task.
std::vector<traffic::ScriptedVehicle> toyVehicles(const ToyConfig& config, bool clockwise);

}  // namespace uabs::env
