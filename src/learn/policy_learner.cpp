// The learners' shared part: theta_i^0, the argmax rollout of it, a REINFORCE update
// after every episode, theta*_i at the end.

#include "policy_learner.hpp"

#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/learn/adaptation.hpp"

namespace uabs::learn {

PolicyLearner::PolicyLearner(const MethodSetup& setup, std::string carried_file)
    : Method(setup),
      policy_(setup.input_dim, env::kNumActions, setup.policy),
      reinforce_config_(setup.section<ReinforceConfig>("reinforce")),
      phase_(makeTaskPhase(policy_, reinforce_config_)),
      carried_file_(std::move(carried_file)),
      actor_(policy_, theta_) {}

std::optional<Eigen::VectorXd> PolicyLearner::nextInitialisation() const {
  if (carried_.size() == 0) return std::nullopt;
  return carried_;
}

bool PolicyLearner::replaceNextInitialisation(const Eigen::VectorXd& theta0) {
  if (carried_file_.empty() || carried_.size() == 0) return false;
  if (theta0.size() != carried_.size())
    throw Error("method " + name() + ": a next initialisation of " + std::to_string(theta0.size()) +
                " parameters replaces one of " + std::to_string(carried_.size()));
  carried_ = theta0;
  return true;
}

void PolicyLearner::saveState(const std::filesystem::path& folder) const {
  if (!carried_file_.empty() && carried_.size() > 0) writeVectorFile(folder / carried_file_, carried_);
}

void PolicyLearner::loadState(const std::filesystem::path& folder) {
  if (!carried_file_.empty() && std::filesystem::exists(folder / carried_file_))
    carried_ = readVectorFile(folder / carried_file_);
}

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
  phase_->beginTask();
}

void PolicyLearner::afterEpisode(env::Experience&& e) {
  phase_->update(theta_, e);  // eqs. (8)-(9), or PPO
  if (keepsExperience()) kept_.push_back(std::move(e));
}

namespace {

/// pi_theta with its own copy of the network and of theta (makeActor).
class OwnedPolicyActor final : public env::Actor {
 public:
  OwnedPolicyActor(const policy::MlpPolicy& policy, Eigen::VectorXd theta, bool argmax)
      : policy_(policy), theta_(std::move(theta)), actor_(policy_, theta_, argmax) {}
  env::ActionChoice act(const Eigen::VectorXd& x, const env::UabsEnv& env, Rng& rng) override {
    return actor_.act(x, env, rng);
  }

 private:
  policy::MlpPolicy policy_;
  Eigen::VectorXd theta_;
  PolicyActor actor_;
};

}  // namespace

std::optional<Eigen::VectorXd> PolicyLearner::deployable(bool adapted) const {
  if (adapted && last_adapted_.size() > 0) return last_adapted_;
  if (auto next = nextInitialisation()) return next;
  return freshInitialisation(next_task_);
}

std::unique_ptr<env::Actor> PolicyLearner::makeActor(const Eigen::VectorXd* theta, bool argmax) const {
  return std::make_unique<OwnedPolicyActor>(policy_, theta != nullptr ? *theta : freshInitialisation(next_task_), argmax);
}

void PolicyLearner::endTask(const TaskRun& run, TaskOutcome& out) {
  out.theta_star = theta_;
  last_adapted_ = theta_;
  next_task_ = run.index + 1;
  finishTask(run.index, theta0_, theta_, std::move(kept_), out.best_episode, out);
  kept_.clear();
}

}  // namespace uabs::learn
