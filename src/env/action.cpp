#include "uabs/env/action.hpp"

#include <cmath>

namespace uabs::env {

const char* actionName(int a) noexcept {
  constexpr std::array<const char*, kNumActions> names{"hover",    "left",     "up",         "right",    "down",
                                                       "up_left",  "up_right", "down_right", "down_left"};
  return a >= 0 && a < kNumActions ? names[static_cast<std::size_t>(a)] : "?";
}

Vec2 displacement(int a, double speed_mps, double dt_s, DiagonalStep diagonal) noexcept {
  const auto d = actionDirection(a);
  Vec2 step(d[0], d[1]);
  const bool diag = d[0] != 0 && d[1] != 0;
  const double scale = (diag && diagonal == DiagonalStep::UnitSpeed) ? 1.0 / std::sqrt(2.0) : 1.0;
  return step * (speed_mps * dt_s * scale);
}

Vec2 moveUabs(const Vec2& p, int a, double speed_mps, double dt_s, DiagonalStep diagonal, const Area& area) noexcept {
  return area.clamp(p + displacement(a, speed_mps, dt_s, diagonal));
}

}  // namespace uabs::env
