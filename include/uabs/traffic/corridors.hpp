#pragma once
/// \file corridors.hpp
/// Corridors of the conflicting urban task distribution (SyntheticDemandConfig::corridors
/// > 0, docs/model.md "Conflicting urban tasks"): C routes across the operating area, fixed
/// once per net and corridor_seed, each driven from A to B (its forward route) on even tasks
/// and from B back to A (its backward route, on the opposite edges) on odd tasks.
///
/// A corridor is drawn by picking a passenger edge A and an edge B inside the area whose
/// straight-line distance (A's start to B's end) is at least corridor_min_length_m, such that
/// both A and B have an opposite edge (start and end swapped within kOppositeTolerance_m), a
/// route A -> B and a route opposite(B) -> opposite(A) exist, and, when routes_inside_area,
/// both routes stay inside the area. SUMO-free, like the generator.

#include <cstdint>
#include <string>
#include <vector>

#include "uabs/traffic/synthetic_demand.hpp"

namespace uabs::traffic {

/// Two edges are opposite when each one's start lies this close to the other's end [m].
inline constexpr double kOppositeTolerance_m = 30.0;

/// One corridor: the route of each direction.
struct Corridor {
  RouteFound forward;   ///< A -> B (even tasks)
  RouteFound backward;  ///< opposite(B) -> opposite(A) (odd tasks)
  /// The route of task `index`'s ground users on this corridor.
  const RouteFound& route(int index) const noexcept { return index % 2 == 0 ? forward : backward; }
};

/// The opposite edge of `e` in `net` (the nearest within kOppositeTolerance_m), or null.
const NetEdge* oppositeEdge(const NetInfo& net, const NetEdge& e);

/// The config.corridors corridors of `net` in `area`, drawn with config.corridor_seed.
/// Throws Error naming the net when it finds fewer in config.max_tries draws per corridor.
std::vector<Corridor> pickCorridors(const NetInfo& net, const Router& route, const SyntheticDemandConfig& config,
                                    const Area& area);

}  // namespace uabs::traffic
