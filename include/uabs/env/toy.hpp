#pragma once
/// \file toy.hpp
/// The toy example of Section IV-A: a 40 m x 40 m square, G = 3 GUEs at 1 m/s starting at
/// t_g = 1, 2, 3 from the bottom-right corner and moving along the perimeter, clockwise
/// in task 1 and counter-clockwise in task 2; the UABS starts at "the bottom-right corner
/// of the square area, i.e. p_u[0] = [20, 0]". Both phrases hold with the area
/// [-20, 20] x [0, 40] (the toy preset), so the UABS starts where the GUEs enter and must
/// follow them west (clockwise) or north (counter-clockwise). Tasks alternate with the
/// index i (even i: clockwise). docs/model.md discusses the reading.
///
/// The radio values that make the toy work (Table I's SNR_th = 50 dB cannot be reached)
/// are the toy preset's, see docs/model.md.

#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/task.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace uabs::env {

struct ToyConfig {
  double vehicle_speed_mps = 1.0;      ///< v_g
  std::vector<int> start_steps{1, 2, 3};  ///< t_g, one per GUE (G = its size)

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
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

/// The perimeter of `area` from its bottom-right corner (x_max, y_min), once around.
std::vector<Vec2> toyPerimeter(const Area& area, bool clockwise);

/// The GUEs of a toy task on `area` (the task's operating area).
std::vector<traffic::ScriptedVehicle> toyVehicles(const ToyConfig& config, const Area& area, bool clockwise);

}  // namespace uabs::env
