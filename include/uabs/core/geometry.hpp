#pragma once
/// \file geometry.hpp
/// Positions on the ground plane (metres) and the rectangular operating area.

#include <Eigen/Core>
#include <algorithm>

namespace uabs {

/// A point or displacement on the plane, in metres.
using Vec2 = Eigen::Vector2d;

/// Axis-aligned rectangle [x_min, x_max] x [y_min, y_max] in metres.
struct Area {
  double x_min = 0.0;
  double y_min = 0.0;
  double x_max = 0.0;
  double y_max = 0.0;

  double width() const noexcept { return x_max - x_min; }
  double height() const noexcept { return y_max - y_min; }
  bool valid() const noexcept { return x_max > x_min && y_max > y_min; }
  bool contains(const Vec2& p) const noexcept {
    return p.x() >= x_min && p.x() <= x_max && p.y() >= y_min && p.y() <= y_max;
  }
  /// The nearest point of the area (the UABS never leaves it).
  Vec2 clamp(const Vec2& p) const noexcept {
    return {std::clamp(p.x(), x_min, x_max), std::clamp(p.y(), y_min, y_max)};
  }
  Vec2 center() const noexcept { return {0.5 * (x_min + x_max), 0.5 * (y_min + y_max)}; }

  /// Configuration fields (see config_fields.hpp).
  template <class V>
  void fields(V& v) {
    v("x_min", x_min, {}, "west edge [m]");
    v("y_min", y_min, {}, "south edge [m]");
    v("x_max", x_max, {}, "east edge [m]");
    v("y_max", y_max, {}, "north edge [m]");
  }
  template <class R>
  void validate(const R& r) const {
    if (!(x_max > x_min)) r.failField("x_max", "must be greater than x_min");
    if (!(y_max > y_min)) r.failField("y_max", "must be greater than y_min");
  }
};

}  // namespace uabs
