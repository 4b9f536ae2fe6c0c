#pragma once
/// \file adaptation.hpp
/// Few-shot adaptation from a given initialisation, for the held-out evaluation of
/// `uabs experiment` (experiment/heldout.hpp): plain REINFORCE (eqs. (8)-(9)) from theta
/// on one task with its own policy and optimiser, so that the learner the theta came from
/// is never touched (no state, no experience store).

#include <cstdint>
#include <vector>

#include "uabs/learn/fleet_learner.hpp"
#include "uabs/learn/method.hpp"

namespace uabs::learn {

/// The fresh theta_i^0 a learner with `setup` draws for task i (conventional RL's, and
/// every learner's at i = 0).
Eigen::VectorXd freshInitialisation(const policy::MlpPolicy& policy, std::uint64_t seed, int task);

/// From `theta0`, runs REINFORCE episodes 0, 1, ... on `run` (run.env, run.encoder,
/// run.seed, run.index, run.traffic_seed; run.episodes is ignored) and, when the policy has
/// had n updates for each n of `checkpoints` (ascending, >= 0), one evaluation episode of
/// theta_n with sampled actions, as the stream's episodes are, whose packets it returns (in
/// the order of `checkpoints`). The evaluation episodes are not learned from; evaluation n
/// shares the traffic of adaptation episode n but has its own action and packet seeds.
std::vector<double> adaptAndEvaluate(const MethodSetup& setup, const Eigen::VectorXd& theta0, const TaskRun& run,
                                     const std::vector<int>& checkpoints);

/// adaptAndEvaluate for a fleet: UABS u starts from thetas0[u] and, after every fleet
/// episode on `run` (run.env, run.encoder, run.seed, run.index, run.traffic_seed), adapts
/// by its own task phase on its own experience, as within a task of learn::FleetLearner
/// in every fleet.learning mode. Returns, per checkpoint, UABS u's packets in the
/// evaluation episode (the fleet's are their sum). The same episode seeds as
/// adaptAndEvaluate, so with U = 1 the two give the same numbers.
std::vector<std::vector<double>> adaptFleetAndEvaluate(const MethodSetup& setup,
                                                       const std::vector<Eigen::VectorXd>& thetas0,
                                                       const FleetTaskRun& run, const std::vector<int>& checkpoints);

}  // namespace uabs::learn
