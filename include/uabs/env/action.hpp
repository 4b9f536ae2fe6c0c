#pragma once
/// \file action.hpp
/// The UABS action space A = {hover, A_D} of Section II-A, A_D = {left, up, right, down,
/// up-left, up-right, down-right, down-left} (the paper's order), and the position update
/// p_u[t+1] = f(p_u[t], a[t]) of eq. (2).

#include <array>

#include "uabs/core/config_fields.hpp"
#include "uabs/core/geometry.hpp"

namespace uabs::env {

enum class Action : int { Hover = 0, Left, Up, Right, Down, UpLeft, UpRight, DownRight, DownLeft };

inline constexpr int kNumActions = 9;

/// How far a diagonal move goes.
enum class DiagonalStep {
  UnitSpeed,  ///< every move covers v_u * dt (diagonals move v_u dt / sqrt(2) per axis)
  PerAxis,    ///< diagonals move v_u dt along each axis (sqrt(2) v_u dt in all)
};

/// The direction of an action on the grid, components in {-1, 0, 1} (x east, y north).
constexpr std::array<int, 2> actionDirection(int a) noexcept {
  constexpr std::array<std::array<int, 2>, kNumActions> dirs{{
      {0, 0},    // hover
      {-1, 0},   // left
      {0, 1},    // up
      {1, 0},    // right
      {0, -1},   // down
      {-1, 1},   // up-left
      {1, 1},    // up-right
      {1, -1},   // down-right
      {-1, -1},  // down-left
  }};
  return dirs[static_cast<std::size_t>(a)];
}

/// Short name of an action for logs ("hover", "left", ..., "down_left").
const char* actionName(int a) noexcept;

/// Displacement of the UABS for action a in one step of dt seconds at speed v_u.
Vec2 displacement(int a, double speed_mps, double dt_s, DiagonalStep diagonal) noexcept;

/// eq. (2): p_u[t+1] = f(p_u[t], a[t]), kept inside the operating area.
Vec2 moveUabs(const Vec2& p, int a, double speed_mps, double dt_s, DiagonalStep diagonal, const Area& area) noexcept;

}  // namespace uabs::env

template <>
struct uabs::config::EnumNames<uabs::env::DiagonalStep> {
  static constexpr std::array<std::pair<uabs::env::DiagonalStep, const char*>, 2> values{{
      {uabs::env::DiagonalStep::UnitSpeed, "unit_speed"},
      {uabs::env::DiagonalStep::PerAxis, "per_axis"},
  }};
};
