// Few-shot adaptation from a given theta: the task-phase learner (REINFORCE or PPO) with a
// policy and optimiser of its own.

#include "uabs/learn/adaptation.hpp"

#include <memory>
#include <string>

#include "uabs/core/error.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/env/fleet_env.hpp"
#include "uabs/learn/actors.hpp"
#include "uabs/learn/reinforce.hpp"
#include "uabs/learn/task_phase.hpp"

namespace uabs::learn {

namespace {
constexpr std::uint64_t kInitStream = 0x1417;
constexpr int kEvaluationEpisodes = 1 << 20;  // evaluation n uses the seeds of episode kEvaluationEpisodes + n

/// The checkpoint loop of both adaptations, the one home of their episode seeds: for each
/// n of `checkpoints` (ascending, >= 0), `adapt(seeds)` plays and learns the adaptation
/// episodes not yet played (0..n-1), then `evaluate(seeds)` plays evaluation n, whose
/// result is kept. Run: TaskRun or FleetTaskRun.
template <class Result, class Run, class Adapt, class Evaluate>
std::vector<Result> atCheckpoints(const Run& run, const std::vector<int>& checkpoints, const char* who, Adapt&& adapt,
                                  Evaluate&& evaluate) {
  std::vector<Result> out;
  int done = 0;
  for (const int n : checkpoints) {
    if (n < done) throw Error(std::string(who) + ": checkpoints must be ascending and >= 0");
    for (; done < n; ++done) adapt(episodeSeeds(run.seed, run.index, done, run.traffic_seed(done)));
    out.push_back(evaluate(episodeSeeds(run.seed, run.index, kEvaluationEpisodes + n, run.traffic_seed(n))));
  }
  return out;
}
}  // namespace

Eigen::VectorXd freshInitialisation(const policy::MlpPolicy& policy, std::uint64_t seed, int task) {
  Rng rng(deriveSeed(deriveSeed(seed, kInitStream), static_cast<std::uint64_t>(task)));
  return policy.initialParameters(rng);
}

std::vector<double> adaptAndEvaluate(const MethodSetup& setup, const Eigen::VectorXd& theta0, const TaskRun& run,
                                     const std::vector<int>& checkpoints) {
  const policy::MlpPolicy policy(setup.input_dim, env::kNumActions, setup.policy);
  const auto phase = makeTaskPhase(policy, setup.section<ReinforceConfig>("reinforce"));  // the learners' own
  phase->beginTask();
  Eigen::VectorXd theta = theta0;
  PolicyActor actor(policy, theta);
  return atCheckpoints<double>(
      run, checkpoints, "adaptAndEvaluate",
      [&](const env::EpisodeSeeds& seeds) {
        phase->update(theta, env::runEpisode(*run.env, *run.encoder, actor, seeds));  // eqs. (8)-(9), or PPO
      },
      [&](const env::EpisodeSeeds& seeds) { return env::runEpisode(*run.env, *run.encoder, actor, seeds).packets(); });
}

std::vector<std::vector<double>> adaptFleetAndEvaluate(const MethodSetup& setup,
                                                       const std::vector<Eigen::VectorXd>& thetas0,
                                                       const FleetTaskRun& run, const std::vector<int>& checkpoints) {
  if (run.env == nullptr || static_cast<std::size_t>(run.env->agents()) != thetas0.size())
    throw Error("adaptFleetAndEvaluate: one initialisation per UABS of the environment");
  const policy::MlpPolicy policy(setup.input_dim, env::kNumActions, setup.policy);
  std::vector<std::unique_ptr<TaskPhase>> phases;  // each UABS its own, as FleetLearner's
  for (std::size_t u = 0; u < thetas0.size(); ++u) {
    phases.push_back(makeTaskPhase(policy, setup.section<ReinforceConfig>("reinforce")));
    phases.back()->beginTask();
  }
  std::vector<Eigen::VectorXd> thetas = thetas0;
  FleetPolicyActor actor(policy, thetas);
  return atCheckpoints<std::vector<double>>(
      run, checkpoints, "adaptFleetAndEvaluate",
      [&](const env::EpisodeSeeds& seeds) {
        const auto e = env::runFleetEpisode(*run.env, *run.encoder, actor, seeds);
        for (std::size_t u = 0; u < thetas.size(); ++u) phases[u]->update(thetas[u], e[u]);  // eqs. (8)-(9), or PPO
      },
      [&](const env::EpisodeSeeds& seeds) {
        std::vector<double> per_uabs;
        for (const auto& e : env::runFleetEpisode(*run.env, *run.encoder, actor, seeds)) per_uabs.push_back(e.packets());
        return per_uabs;
      });
}

}  // namespace uabs::learn
