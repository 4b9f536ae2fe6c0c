// CoMPS as a method: adapt with REINFORCE from the meta-learned theta_i^0, keep the
// task's full and skilled experience sets, then meta-update theta^0 (eq. (15)) from the
// store alone - no old task is ever simulated again.

#include "policy_learner.hpp"
#include "uabs/learn/comps.hpp"
#include "uabs/learn/experience_store.hpp"

namespace uabs::learn {

namespace {

constexpr std::uint64_t kMetaStream = 0xC0475;
constexpr std::uint64_t kReservoirStream = 0x5E5E;

class CompsLearner final : public PolicyLearner {
 public:
  explicit CompsLearner(const MethodSetup& setup)
      : PolicyLearner(setup, "theta0.vec"),  // carried_: the meta-learned theta^0
        comps_(setup.section<CompsConfig>("comps")),
        store_(setup.store_folder),
        meta_optimizer_(comps_.meta_optimizer, comps_.meta_learning_rate),
        skilled_(comps_.skilled, comps_.skilled_k) {}

  const ExperienceStore& store() const noexcept { return store_; }

 protected:
  Eigen::VectorXd initialisation(int task) override {
    if (carried_.size() == 0) carried_ = freshInitialisation(task);
    return carried_;
  }
  bool keepsExperience() const override { return true; }

  void finishTask(int task, const Eigen::VectorXd&, const Eigen::VectorXd&, std::vector<env::Experience>&& experiences,
                  int best, TaskOutcome& outcome) override {
    const CompsConfig& c = comps_;
    const ReinforceConfig& r = reinforce_config_;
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
    const double eta = c.inner_learning_rate.value_or(r.learning_rate);
    meta_optimizer_.reset();
    const InnerRule rule{c.inner_step, r.optimizer};
    const MetaUpdateStats m =
        metaUpdate(policy_, carried_, store_, c, r.discount, eta, meta_optimizer_, rng, r.returns, rule, &skilled_);
    outcome.extras["meta_update"] = config::Json{
        {"iterations", m.iterations}, {"first_loss", m.first_loss}, {"last_loss", m.last_loss}, {"seconds", m.seconds}};
  }

 private:
  CompsConfig comps_;
  ExperienceStore store_;
  Optimizer meta_optimizer_;
  SkilledChooser skilled_;  ///< eq. (14)'s episodes (comps.skilled); keeps its top-k rankings
};

}  // namespace

MethodInfo compsMethod() {
  return {"comps", "CoMPS (meta-RL)", "tab:red", true, {"reinforce", "comps"},
          [](const MethodSetup& s) { return std::make_unique<CompsLearner>(s); }};
}

}  // namespace uabs::learn
