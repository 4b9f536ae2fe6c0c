#include "uabs/env/toy.hpp"

#include <string>

namespace uabs::env {

std::vector<Vec2> toyPerimeter(double s, bool clockwise) {
  // With y pointing north, clockwise from the bottom-right corner runs west along the
  // bottom edge first (towards the UABS at [s/2, 0]); counter-clockwise runs north.
  if (clockwise) return {{s, 0.0}, {0.0, 0.0}, {0.0, s}, {s, s}, {s, 0.0}};
  return {{s, 0.0}, {s, s}, {0.0, s}, {0.0, 0.0}, {s, 0.0}};
}

std::vector<traffic::ScriptedVehicle> toyVehicles(const ToyConfig& config, bool clockwise) {
  std::vector<traffic::ScriptedVehicle> out;
  const auto path = toyPerimeter(config.side_m, clockwise);
  for (std::size_t g = 0; g < config.start_steps.size(); ++g)
    out.push_back({"gue" + std::to_string(g + 1), path, config.vehicle_speed_mps, config.start_steps[g]});
  return out;
}

}  // namespace uabs::env
