#pragma once
/// \file observation.hpp
/// The state s[t] = (p_u[t], p[t]) of Section II-A, as the environment exposes it; in a
/// fleet, as UABS `agent` sees it (its own p_u[t], the other UABS's, the same p[t]).

#include <vector>

#include "uabs/core/geometry.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::env {

struct Observation {
  int t = 0;                                         ///< time step
  int horizon = 0;                                   ///< T
  Vec2 uabs = Vec2::Zero();                          ///< p_u[t]
  const traffic::VehicleFrame* vehicles = nullptr;   ///< p[t] (active GUEs)
  const Area* area = nullptr;                        ///< operating area
  int agent = 0;                                     ///< which UABS of the fleet (0 for the one UABS)
  std::vector<Vec2> others;                          ///< p_u[t] of the other UABS in index order; empty for U = 1
};

}  // namespace uabs::env
