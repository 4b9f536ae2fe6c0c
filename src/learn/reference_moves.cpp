#include "uabs/learn/reference_moves.hpp"

#include <cmath>
#include <limits>

namespace uabs::learn {

namespace {

bool isLegal(const MoveSet* legal, int a) { return legal == nullptr || (*legal)[static_cast<std::size_t>(a)]; }

/// Squared ground distance from p to the nearest GUE that counts for the tie (weight > 1/2,
/// or every GUE without weights); infinity when none does.
double nearestOpenGue(const Vec2& p, const traffic::VehicleFrame& gues, std::span<const double> weights) {
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t g = 0; g < gues.size(); ++g)
    if (weights.empty() || weights[g] > 0.5) nearest = std::min(nearest, (p - gues[g].position).squaredNorm());
  return nearest;
}

}  // namespace

env::ActionChoice uniformAction(Rng& rng) {
  return {static_cast<int>(rng.uniformInt(static_cast<std::uint64_t>(env::kNumActions))), 1.0 / env::kNumActions};
}

Vec2 movedTo(const env::TaskParams& params, const Vec2& from, int a) {
  return env::moveUabs(from, a, params.uabs.speed_mps, params.step_s, params.uabs.diagonal, params.area);
}

double expectedCovered(const radio::ChannelModel& channel, double altitude_m, const Vec2& p,
                       const traffic::VehicleFrame& gues, std::span<const double> weights) {
  double sum = 0.0;
  if (weights.empty()) {
    for (const auto& v : gues) sum += channel.coverageProbability((p - v.position).norm(), altitude_m);
    return sum;
  }
  for (std::size_t g = 0; g < gues.size(); ++g)
    sum += weights[g] * channel.coverageProbability((p - gues[g].position).norm(), altitude_m);
  return sum;
}

int greedyMove(const env::TaskParams& params, const radio::ChannelModel& channel, const Vec2& from,
               const traffic::VehicleFrame& gues, std::span<const double> weights, const MoveSet* legal) {
  if (gues.empty()) return 0;
  int best = 0;
  double best_score = -1.0;
  double best_tie = std::numeric_limits<double>::infinity();
  for (int a = 0; a < env::kNumActions; ++a) {
    if (!isLegal(legal, a)) continue;
    const Vec2 p = movedTo(params, from, a);
    const double score = expectedCovered(channel, params.uabs.altitude_m, p, gues, weights);
    const double nearest = nearestOpenGue(p, gues, weights);
    const bool better = score > best_score + 1e-12;
    const bool tie = std::abs(score - best_score) <= 1e-12 && nearest < best_tie - 1e-12;
    if (better || tie) {
      best = a;
      best_score = score;
      best_tie = nearest;
    }
  }
  return best;
}

int moveToward(const env::TaskParams& params, const Vec2& from, const Vec2& target, const MoveSet* legal) {
  int best = 0;  // hover first: it wins ties (e.g. when the UABS is at the target)
  double best_d = std::numeric_limits<double>::infinity();
  for (int a = 0; a < env::kNumActions; ++a) {
    if (!isLegal(legal, a)) continue;
    const double d = (movedTo(params, from, a) - target).squaredNorm();
    if (d < best_d - 1e-12) {
      best = a;
      best_d = d;
    }
  }
  return best;
}

std::vector<Vec2> kMeansCentroids(const traffic::VehicleFrame& gues, const Area& area, std::vector<Vec2> centres,
                                  int max_iterations, std::vector<int>& counts) {
  const std::size_t k = centres.size();
  std::vector<int> cluster(gues.size(), -1);  // -1: outside the area
  std::vector<Vec2> sums(k);
  counts.assign(k, 0);
  for (int it = 0; it < max_iterations; ++it) {
    bool changed = false;
    for (std::size_t g = 0; g < gues.size(); ++g) {
      if (!area.contains(gues[g].position)) continue;
      int nearest = 0;
      double nearest_d = std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < k; ++c) {
        const double d = (gues[g].position - centres[c]).squaredNorm();
        if (d < nearest_d) {
          nearest = static_cast<int>(c);
          nearest_d = d;
        }
      }
      changed = changed || cluster[g] != nearest;
      cluster[g] = nearest;
    }
    if (!changed && it > 0) break;  // the centres below are those of this assignment already
    std::fill(sums.begin(), sums.end(), Vec2::Zero());
    counts.assign(k, 0);
    for (std::size_t g = 0; g < gues.size(); ++g)
      if (cluster[g] >= 0) {
        sums[static_cast<std::size_t>(cluster[g])] += gues[g].position;
        ++counts[static_cast<std::size_t>(cluster[g])];
      }
    for (std::size_t c = 0; c < k; ++c)
      if (counts[c] > 0) centres[c] = sums[c] / static_cast<double>(counts[c]);
  }
  return centres;
}

}  // namespace uabs::learn
