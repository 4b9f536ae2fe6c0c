// CoMPS as a method: adapt with REINFORCE from the meta-learned theta_i^0, keep the
// task's full and skilled experience sets, then meta-update theta^0 (eq. (15)) from the
// store alone - no old task is ever simulated again.

#include <filesystem>

#include "policy_learner.hpp"
#include "uabs/core/binary_io.hpp"
#include "uabs/learn/experience_store.hpp"

namespace uabs::learn {

namespace {

constexpr std::uint64_t kMetaStream = 0xC0475;
constexpr std::uint64_t kReservoirStream = 0x5E5E;

class CompsLearner final : public PolicyLearner {
 public:
  explicit CompsLearner(const MethodSetup& setup)
      : PolicyLearner(setup),
        store_(setup.store_folder),
        meta_optimizer_(setup.comps.meta_optimizer, setup.comps.meta_learning_rate),
        skilled_(setup.comps.skilled, setup.comps.skilled_k) {}

  std::optional<Eigen::VectorXd> nextInitialisation() const override {
    if (theta0_.size() == 0) return std::nullopt;
    return theta0_;
  }
  void saveState(const std::filesystem::path& folder) const override {
    if (theta0_.size() > 0) writeVectorFile(folder / "theta0.vec", theta0_);
  }
  void loadState(const std::filesystem::path& folder) override {
    if (std::filesystem::exists(folder / "theta0.vec")) theta0_ = readVectorFile(folder / "theta0.vec");
  }
  const ExperienceStore& store() const noexcept { return store_; }

 protected:
  Eigen::VectorXd initialisation(int task) override {
    if (theta0_.size() == 0) theta0_ = freshInitialisation(task);
    return theta0_;
  }
  bool keepsExperience() const override { return true; }

  void finishTask(int task, const Eigen::VectorXd&, const Eigen::VectorXd&, std::vector<env::Experience>&& experiences,
                  int best, TaskOutcome& outcome) override {
    const auto& c = setup_.comps;
    // E_i and E*_i (eq. (11)-(12)); with a bounded store, keep a uniform reservoir.
    bool keep = true;
    if (c.max_stored_tasks > 0 && static_cast<int>(store_.size()) >= c.max_stored_tasks) {
      Rng r(deriveSeed(deriveSeed(setup_.seed, kReservoirStream), static_cast<std::uint64_t>(task)));
      const auto slot = r.uniformInt(static_cast<std::uint64_t>(task) + 1);
      keep = slot < static_cast<std::uint64_t>(c.max_stored_tasks);
      if (keep) store_.remove(store_.keys()[static_cast<std::size_t>(slot)]);
    }
    if (keep) store_.add(task, experiences, best);
    experiences.clear();
    // eq. (15), I_meta times.
    Rng rng(deriveSeed(deriveSeed(setup_.seed, kMetaStream), static_cast<std::uint64_t>(task)));
    const double eta = c.inner_learning_rate.value_or(setup_.reinforce.learning_rate);
    meta_optimizer_.reset();
    const InnerRule rule{c.inner_step, setup_.reinforce.optimizer};
    outcome.meta = metaUpdate(policy_, theta0_, store_, c, setup_.reinforce.discount, eta, meta_optimizer_, rng,
                              setup_.reinforce.returns, rule, &skilled_);
  }

 private:
  Eigen::VectorXd theta0_;
  ExperienceStore store_;
  Optimizer meta_optimizer_;
  SkilledChooser skilled_;  ///< eq. (14)'s episodes (comps.skilled); keeps its top-k rankings
};

}  // namespace

MethodInfo compsMethod() {
  return {"comps", "CoMPS (meta-RL)", "tab:red", true, "reinforce, comps",
          [](const MethodSetup& s) { return std::make_unique<CompsLearner>(s); }};
}

}  // namespace uabs::learn
