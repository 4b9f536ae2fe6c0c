// The learners' shared part: theta_i^0, the argmax rollout of it, a REINFORCE update
// after every episode, theta*_i at the end.

#include "policy_learner.hpp"

#include "uabs/learn/adaptation.hpp"

namespace uabs::learn {

PolicyLearner::PolicyLearner(const MethodSetup& setup)
    : Method(setup),
      policy_(setup.input_dim, env::kNumActions, setup.policy),
      reinforce_(policy_, setup.reinforce),
      actor_(policy_, theta_) {}

Eigen::VectorXd PolicyLearner::freshInitialisation(int task) const {
  return learn::freshInitialisation(policy_, setup_.seed, task);
}

void PolicyLearner::beginTask(const TaskRun& run, TaskOutcome& out) {
  theta0_ = initialisation(run.index);
  out.theta0 = theta0_;
  theta_ = theta0_;
  if (run.initial_rollout) {
    PolicyActor argmax(policy_, theta0_, true);
    const auto seeds = episodeSeeds(run.seed, run.index, -1, run.traffic_seed(0));
    out.initial_trajectory = env::runEpisode(*run.env, *run.encoder, argmax, seeds).trajectory;
  }
  kept_.clear();
  if (keepsExperience()) kept_.reserve(static_cast<std::size_t>(run.episodes));
  reinforce_.beginTask();
}

void PolicyLearner::afterEpisode(env::Experience&& e) {
  reinforce_.update(theta_, e);  // eqs. (8)-(9)
  if (keepsExperience()) kept_.push_back(std::move(e));
}

void PolicyLearner::endTask(const TaskRun& run, TaskOutcome& out) {
  out.theta_star = theta_;
  finishTask(run.index, theta0_, theta_, std::move(kept_), out.best_episode, out);
  kept_.clear();
}

}  // namespace uabs::learn
