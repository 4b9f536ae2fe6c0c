// Transfer RL: theta_i^0 = theta*_{i-1}, the previous task's result.

#include <filesystem>

#include "policy_learner.hpp"
#include "uabs/core/binary_io.hpp"

namespace uabs::learn {

namespace {

class TransferLearner final : public PolicyLearner {
 public:
  using PolicyLearner::PolicyLearner;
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

MethodInfo transferMethod() {
  return {"transfer", "transfer RL", "tab:blue", true, "reinforce",
          [](const MethodSetup& s) { return std::make_unique<TransferLearner>(s); }};
}

}  // namespace uabs::learn
