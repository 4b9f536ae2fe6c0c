// Conventional RL: REINFORCE from a fresh initialisation on every task.

#include "policy_learner.hpp"

namespace uabs::learn {

namespace {

class ConventionalLearner final : public PolicyLearner {
 public:
  using PolicyLearner::PolicyLearner;

 protected:
  Eigen::VectorXd initialisation(int task) override { return freshInitialisation(task); }
  void finishTask(int, const Eigen::VectorXd&, const Eigen::VectorXd&, std::vector<env::Experience>&&, int,
                  TaskOutcome&) override {}
};

}  // namespace

MethodInfo conventionalMethod() {
  return {"conventional", "conventional RL", "tab:green", true, {"reinforce"},
          [](const MethodSetup& s) { return std::make_unique<ConventionalLearner>(s); }};
}

}  // namespace uabs::learn
