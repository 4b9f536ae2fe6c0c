// The start positions of a fleet: UABS 1..U-1 drawn uniformly in the area, at least
// fleet.min_separation from every UABS placed before (rejection sampling), and the check
// of a given list.

#include <cstdio>

#include "uabs/core/error.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/env/fleet.hpp"

namespace uabs::env {

namespace {
constexpr int kTries = 10000;  // per UABS; far more than a feasible layout needs
}

std::vector<Vec2> drawOtherStarts(const Area& area, const Vec2& start0, int size, double min_separation,
                                  std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec2> placed{start0};
  for (int u = 1; u < size; ++u) {
    bool ok = false;
    for (int k = 0; k < kTries && !ok; ++k) {
      const Vec2 p(rng.uniform(area.x_min, area.x_max), rng.uniform(area.y_min, area.y_max));
      ok = true;
      for (const Vec2& q : placed) ok = ok && (p - q).norm() >= min_separation;
      if (ok) placed.push_back(p);
    }
    if (!ok) {
      char text[240];
      std::snprintf(text, sizeof text,
                    "fleet: cannot place UABS %d at least fleet.min_separation = %g m from the others in the "
                    "%g m x %g m area (fleet.size = %d): lower one of them",
                    u, min_separation, area.width(), area.height(), size);
      throw Error(text);
    }
  }
  return {placed.begin() + 1, placed.end()};
}

std::string separationProblem(const std::vector<Vec2>& starts, double min_separation) {
  for (std::size_t u = 0; u < starts.size(); ++u)
    for (std::size_t v = u + 1; v < starts.size(); ++v) {
      const double d = (starts[u] - starts[v]).norm();
      if (d < min_separation) {
        char text[160];
        std::snprintf(text, sizeof text, "UABS %zu and %zu start %.3f m apart, closer than fleet.min_separation = %.3f m",
                      u, v, d, min_separation);
        return text;
      }
    }
  return {};
}

std::optional<StartsProblem> startsProblem(const std::vector<Vec2>& starts, const Area& area, double min_separation) {
  for (std::size_t k = 0; k < starts.size(); ++k)
    if (!area.contains(starts[k]))
      return StartsProblem{k == 0 ? "task.uabs.start" : "fleet.starts[" + std::to_string(k - 1) + "]",
                           "the start of UABS " + std::to_string(k) + " lies outside the area"};
  if (std::string problem = separationProblem(starts, min_separation); !problem.empty())
    return StartsProblem{"fleet.starts", std::move(problem)};
  return std::nullopt;
}

}  // namespace uabs::env
