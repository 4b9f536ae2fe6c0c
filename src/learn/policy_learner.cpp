#include "policy_learner.hpp"

#include <chrono>

#include "uabs/core/binary_io.hpp"
#include "uabs/learn/actors.hpp"

namespace uabs::learn {

namespace {
constexpr std::uint64_t kInitStream = 0x1417;
}

PolicyLearner::PolicyLearner(const MethodSetup& setup)
    : setup_(setup), policy_(setup.input_dim, env::kNumActions, setup.policy), reinforce_(policy_, setup.reinforce) {}

Eigen::VectorXd PolicyLearner::freshInitialisation(int task) const {
  Rng rng(deriveSeed(deriveSeed(setup_.seed, kInitStream), static_cast<std::uint64_t>(task)));
  return policy_.initialParameters(rng);
}

TaskOutcome PolicyLearner::runTask(const TaskRun& run) {
  const auto start = std::chrono::steady_clock::now();
  TaskOutcome out;
  const Eigen::VectorXd theta0 = initialisation(run.index);
  out.theta0 = theta0;
  Eigen::VectorXd theta = theta0;
  if (run.initial_rollout) {
    PolicyActor argmax(policy_, theta0, true);
    const auto seeds = episodeSeeds(run.seed, run.index, -1, run.traffic_seed(0));
    out.initial_trajectory = env::runEpisode(*run.env, *run.encoder, argmax, seeds).trajectory;
  }
  std::vector<env::Experience> kept;
  if (keepsExperience()) kept.reserve(static_cast<std::size_t>(run.episodes));
  reinforce_.beginTask();
  double best = -1.0;
  for (int n = 0; n < run.episodes; ++n) {
    PolicyActor actor(policy_, theta);
    const auto seeds = episodeSeeds(run.seed, run.index, n, run.traffic_seed(n));
    env::Experience e = env::runEpisode(*run.env, *run.encoder, actor, seeds, run.observer);
    const double ret = env::discountedReturn(e.rewards, setup_.reinforce.discount);
    out.packets.push_back(e.packets());
    out.returns.push_back(ret);
    out.coverage.push_back(e.coverageRatio());
    if (e.packets() > best) {  // n* = argmax_n sum_t r_{i,n}[t] (first one on ties)
      best = e.packets();
      out.best_episode = n;
    }
    if (run.sink != nullptr) run.sink->onEpisode({run.index, n, &e, ret, seeds});
    reinforce_.update(theta, e);  // eqs. (8)-(9)
    if (keepsExperience()) kept.push_back(std::move(e));
    if (run.stop != nullptr && run.stop->load() && n + 1 < run.episodes) {
      out.aborted = true;
      break;
    }
  }
  if (!out.aborted) {
    out.theta_star = theta;
    finishTask(run.index, theta0, theta, std::move(kept), out.best_episode, out);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

namespace {

/// Conventional RL: a fresh initialisation for every task.
class ConventionalLearner final : public PolicyLearner {
 public:
  using PolicyLearner::PolicyLearner;
  MethodKind kind() const override { return MethodKind::Conventional; }

 protected:
  Eigen::VectorXd initialisation(int task) override { return freshInitialisation(task); }
  void finishTask(int, const Eigen::VectorXd&, const Eigen::VectorXd&, std::vector<env::Experience>&&, int,
                  TaskOutcome&) override {}
};

/// Transfer RL: theta_i^0 = theta*_{i-1}.
class TransferLearner final : public PolicyLearner {
 public:
  using PolicyLearner::PolicyLearner;
  MethodKind kind() const override { return MethodKind::Transfer; }
  std::optional<Eigen::VectorXd> nextInitialisation() const override {
    if (previous_.size() == 0) return std::nullopt;
    return previous_;
  }
  void saveState(const std::filesystem::path& folder) const override {
    if (previous_.size() > 0) writeVectorFile(folder / "theta_previous.vec", previous_);
  }
  void loadState(const std::filesystem::path& folder) override {
    if (std::filesystem::exists(folder / "theta_previous.vec")) previous_ = readVectorFile(folder / "theta_previous.vec");
  }

 protected:
  Eigen::VectorXd initialisation(int task) override {
    return previous_.size() > 0 ? previous_ : freshInitialisation(task);
  }
  void finishTask(int, const Eigen::VectorXd&, const Eigen::VectorXd& theta_star, std::vector<env::Experience>&&, int,
                  TaskOutcome&) override {
    previous_ = theta_star;
  }

 private:
  Eigen::VectorXd previous_;
};

}  // namespace

std::unique_ptr<Method> makeConventional(const MethodSetup& s) { return std::make_unique<ConventionalLearner>(s); }
std::unique_ptr<Method> makeTransfer(const MethodSetup& s) { return std::make_unique<TransferLearner>(s); }

}  // namespace uabs::learn
