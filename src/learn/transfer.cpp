// Transfer RL: theta_i^0 = theta*_{i-1}, the previous task's result.

#include "policy_learner.hpp"

namespace uabs::learn {

namespace {

class TransferLearner final : public PolicyLearner {
 public:
  // carried_: theta*_{i-1}
  explicit TransferLearner(const MethodSetup& setup) : PolicyLearner(setup, "theta_previous.vec") {}

 protected:
  Eigen::VectorXd initialisation(int task) override {
    return carried_.size() > 0 ? carried_ : freshInitialisation(task);
  }
  void finishTask(int, const Eigen::VectorXd&, const Eigen::VectorXd& theta_star, std::vector<env::Experience>&&, int,
                  TaskOutcome&) override {
    carried_ = theta_star;
  }
};

}  // namespace

MethodInfo transferMethod() {
  return {"transfer", "transfer RL", "tab:blue", true, {"reinforce"},
          [](const MethodSetup& s) { return std::make_unique<TransferLearner>(s); }};
}

}  // namespace uabs::learn
