// Few-shot adaptation from a given theta: the task-phase learner (REINFORCE or PPO) with a
// policy and optimiser of its own.

#include "uabs/learn/adaptation.hpp"

#include <memory>

#include "uabs/core/error.hpp"
#include "uabs/env/fleet_env.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/learn/actors.hpp"
#include "uabs/learn/reinforce.hpp"
#include "uabs/learn/task_phase.hpp"

namespace uabs::learn {

namespace {
constexpr std::uint64_t kInitStream = 0x1417;
constexpr int kEvaluationEpisodes = 1 << 20;  // evaluation n uses the seeds of episode kEvaluationEpisodes + n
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
  std::vector<double> packets;
  int done = 0;
  for (const int n : checkpoints) {
    if (n < done) throw Error("adaptAndEvaluate: checkpoints must be ascending and >= 0");
    for (; done < n; ++done) {
      const auto seeds = episodeSeeds(run.seed, run.index, done, run.traffic_seed(done));
      const env::Experience e = env::runEpisode(*run.env, *run.encoder, actor, seeds);
      phase->update(theta, e);  // eqs. (8)-(9), or PPO
    }
    const auto seeds = episodeSeeds(run.seed, run.index, kEvaluationEpisodes + n, run.traffic_seed(n));
    packets.push_back(env::runEpisode(*run.env, *run.encoder, actor, seeds).packets());
  }
  return packets;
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
  std::vector<std::vector<double>> packets;
  int done = 0;
  for (const int n : checkpoints) {
    if (n < done) throw Error("adaptFleetAndEvaluate: checkpoints must be ascending and >= 0");
    for (; done < n; ++done) {
      const auto seeds = episodeSeeds(run.seed, run.index, done, run.traffic_seed(done));
      const auto e = env::runFleetEpisode(*run.env, *run.encoder, actor, seeds);
      for (std::size_t u = 0; u < thetas.size(); ++u) phases[u]->update(thetas[u], e[u]);  // eqs. (8)-(9), or PPO
    }
    const auto seeds = episodeSeeds(run.seed, run.index, kEvaluationEpisodes + n, run.traffic_seed(n));
    std::vector<double> per_uabs;
    for (const auto& e : env::runFleetEpisode(*run.env, *run.encoder, actor, seeds)) per_uabs.push_back(e.packets());
    packets.push_back(std::move(per_uabs));
  }
  return packets;
}

}  // namespace uabs::learn
