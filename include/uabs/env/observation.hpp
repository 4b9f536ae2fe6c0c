#pragma once
/// \file observation.hpp
/// The state s[t] = (p_u[t], p[t]) of Section II-A, as the environment exposes it.

#include "uabs/core/geometry.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::env {

struct Observation {
  int t = 0;                                         ///< time step
  int horizon = 0;                                   ///< T
  Vec2 uabs = Vec2::Zero();                          ///< p_u[t]
  const traffic::VehicleFrame* vehicles = nullptr;   ///< p[t] (active GUEs)
  const Area* area = nullptr;                        ///< operating area
};

}  // namespace uabs::env
