// CoMPS as a method: adapt with REINFORCE from the meta-learned theta_i^0, keep the
// task's full and skilled experience sets, then meta-update theta^0 (eq. (15)) from the
// store alone - no old task is ever simulated again.

#include "comps_task_end.hpp"
#include "policy_learner.hpp"
#include "uabs/learn/comps.hpp"
#include "uabs/learn/experience_store.hpp"

namespace uabs::learn {

namespace {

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
    keepTaskExperience(store_, task, experiences, best, comps_, setup_.seed);  // E_i and E*_i (eq. (11)-(12))
    experiences.clear();
    outcome.extras["meta_update"] =  // eq. (15), I_meta times
        metaUpdateAfterTask(policy_, carried_, store_, comps_, reinforce_config_, meta_optimizer_, skilled_, setup_.seed,
                            task);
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
