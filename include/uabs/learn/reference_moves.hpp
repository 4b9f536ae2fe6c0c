#pragma once
/// \file reference_moves.hpp
/// The pieces the reference policies are made of, one home each, shared by the one-UABS
/// actors (actors.hpp, centroid.cpp) and their fleet forms (fleet_references.hpp):
///  - uniformAction:   random's draw;
///  - expectedCovered: the expected number of covered GUEs at a position (greedy's score),
///                     optionally weighted per GUE;
///  - greedyMove:      greedy's choice of move, with its tie rule;
///  - moveToward:      the move that ends nearest to a point (centroid's);
///  - kMeansCentroids: the ground users inside the area, clustered around given centres.
/// A move set `legal` (one flag per action, hover always legal) restricts the choice to
/// the moves the world would not turn into hover (the fleet's separation rule); null
/// means every move is legal, as for one UABS.

#include <array>
#include <span>
#include <vector>

#include "uabs/core/geometry.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/env/action.hpp"
#include "uabs/env/experience.hpp"
#include "uabs/env/task.hpp"
#include "uabs/radio/channel_model.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::learn {

using MoveSet = std::array<bool, env::kNumActions>;

/// random: a ~ uniform over the 9 actions, probability 1/9 (one draw from `rng`).
env::ActionChoice uniformAction(Rng& rng);

/// p_u[t+1] of a UABS at `from` taking action `a` (eq. (2) with the task's speed, step,
/// diagonal rule and area).
Vec2 movedTo(const env::TaskParams& params, const Vec2& from, int a);

/// sum_g w_g P_cov(|p - p_g|, h) over the GUEs of `gues` in frame order, P_cov the channel's
/// coverage probability (eq. (1), (5)-(7)); w_g = 1 when `weights` is empty.
double expectedCovered(const radio::ChannelModel& channel, double altitude_m, const Vec2& p,
                       const traffic::VehicleFrame& gues, std::span<const double> weights = {});

/// greedy: the legal move from `from` whose position maximises expectedCovered (with
/// `weights`); ties (within 1e-12) go to the move that ends nearest to the nearest GUE
/// whose weight exceeds 1/2 (every GUE when `weights` is empty), then to the lower action
/// (hover first). Hover when there is no GUE.
int greedyMove(const env::TaskParams& params, const radio::ChannelModel& channel, const Vec2& from,
               const traffic::VehicleFrame& gues, std::span<const double> weights = {},
               const MoveSet* legal = nullptr);

/// centroid: the legal move from `from` that ends nearest to `target`; hover (action 0)
/// wins ties, and a move must get nearer by more than 1e-12 m^2 to beat it.
int moveToward(const env::TaskParams& params, const Vec2& from, const Vec2& target, const MoveSet* legal = nullptr);

/// The most Lloyd iterations of centroid's k-means: far more than a few dozen GUEs in U <= 8
/// clusters need to settle (it stops as soon as no GUE changes cluster), and a bound on
/// the cost of a step when the assignment cycles.
inline constexpr int kLloydIterations = 50;

/// k-means (Lloyd) of the GUEs of `gues` inside `area`, k = centres.size(), started from
/// `centres`: each GUE goes to its nearest centre (ties to the lower index), each centre
/// becomes the mean of its GUEs (summed in frame order) and stays where it is when it has
/// none; repeated until no GUE changes cluster, at most `max_iterations` times. Returns the
/// centres; counts[k] = the GUEs of cluster k (0: an empty cluster).
std::vector<Vec2> kMeansCentroids(const traffic::VehicleFrame& gues, const Area& area, std::vector<Vec2> centres,
                                  int max_iterations, std::vector<int>& counts);

}  // namespace uabs::learn
