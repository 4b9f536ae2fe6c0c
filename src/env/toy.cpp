#include "uabs/env/toy.hpp"

#include <string>

namespace uabs::env {

std::vector<Vec2> toyPerimeter(const Area& a, bool clockwise) {
  // With y pointing north, clockwise from the bottom-right corner runs west along the
  // bottom edge first; counter-clockwise runs north along the east edge.
  const Vec2 br(a.x_max, a.y_min), bl(a.x_min, a.y_min), tl(a.x_min, a.y_max), tr(a.x_max, a.y_max);
  if (clockwise) return {br, bl, tl, tr, br};
  return {br, tr, tl, bl, br};
}

std::vector<traffic::ScriptedVehicle> toyVehicles(const ToyConfig& config, const Area& area, bool clockwise) {
  std::vector<traffic::ScriptedVehicle> out;
  const auto path = toyPerimeter(area, clockwise);
  for (std::size_t g = 0; g < config.start_steps.size(); ++g)
    out.push_back({"gue" + std::to_string(g + 1), path, config.vehicle_speed_mps, config.start_steps[g]});
  return out;
}

}  // namespace uabs::env
