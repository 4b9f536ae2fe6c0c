// The corridors of the conflicting urban task distribution (corridors.hpp).
#include "uabs/traffic/corridors.hpp"

#include <algorithm>

#include "uabs/core/error.hpp"
#include "uabs/core/rng.hpp"

namespace uabs::traffic {

const NetEdge* oppositeEdge(const NetInfo& net, const NetEdge& e) {
  const NetEdge* best = nullptr;
  double best_d = 2.0 * kOppositeTolerance_m;
  for (const auto& o : net.edges) {
    if (&o == &e || !o.passenger) continue;
    const double a = (o.start - e.end).norm(), b = (o.end - e.start).norm();
    if (a > kOppositeTolerance_m || b > kOppositeTolerance_m || a + b >= best_d) continue;
    best = &o;
    best_d = a + b;
  }
  return best;
}

std::vector<Corridor> pickCorridors(const NetInfo& net, const Router& route, const SyntheticDemandConfig& config,
                                    const Area& area) {
  const std::string where = (net.source.empty() ? std::string("net") : net.source) + ": conflicting corridors";
  if (!route) throw Error(where + ": no router given");
  const AreaEdges edges(net, area);
  const auto& candidates = edges.candidates();
  if (candidates.size() < 2) throw Error(where + ": fewer than two passenger edges lie inside the operating area");
  const auto routeOk = [&](const RouteFound& r) {
    return !r.edges.empty() && (!config.routes_inside_area || edges.routeInside(r));
  };
  Rng rng(config.corridor_seed);
  const auto n = static_cast<std::uint64_t>(candidates.size());
  std::vector<Corridor> out;
  for (int c = 0; c < config.corridors; ++c) {
    bool found = false;
    for (int attempt = 0; attempt < config.max_tries && !found; ++attempt) {
      const NetEdge* a = candidates[rng.uniformInt(n)];
      const NetEdge* b = candidates[rng.uniformInt(n)];
      if (a == b || (b->end - a->start).norm() < config.corridor_min_length_m) continue;
      const NetEdge* a_back = oppositeEdge(net, *a);
      const NetEdge* b_back = oppositeEdge(net, *b);
      if (a_back == nullptr || b_back == nullptr || !a_back->inside(area) || !b_back->inside(area)) continue;
      Corridor k{route(a->id, b->id), route(b_back->id, a_back->id)};
      if (!routeOk(k.forward) || !routeOk(k.backward)) continue;
      out.push_back(std::move(k));
      found = true;
    }
    if (!found)
      throw Error(where + ": corridor " + std::to_string(c) + " not found in " + std::to_string(config.max_tries) +
                  " tries (two-way edges at least " + std::to_string(config.corridor_min_length_m) +
                  " m apart with routes both ways" + (config.routes_inside_area ? " inside the area" : "") +
                  "; lower corridor_min_length_m or set routes_inside_area false)");
  }
  return out;
}

}  // namespace uabs::traffic
