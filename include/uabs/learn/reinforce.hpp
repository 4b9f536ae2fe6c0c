#pragma once
/// \file reinforce.hpp
/// Conventional RL (Section III-A): REINFORCE with the gradient estimate
///   eq. (8)  grad J = sum_t grad log pi_theta(a[t] | s[t]) G[t]
/// computed at the end of each episode, and the update
///   eq. (9)  theta <- theta + eta grad J.

#include <Eigen/Core>
#include <string>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/experience.hpp"
#include "uabs/learn/optimizer.hpp"
#include "uabs/learn/ppo_config.hpp"
#include "uabs/learn/returns.hpp"
#include "uabs/learn/task_phase.hpp"
#include "uabs/policy/mlp.hpp"

namespace uabs::learn {

struct ReinforceConfig {
  double learning_rate = 0.001;  ///< eta (Table I)
  double discount = 0.8;         ///< gamma (Table I)
  ReturnWeights returns = ReturnWeights::Raw;
  OptimizerConfig optimizer;
  double entropy_bonus = 0.0;          ///< beta: ascend J + beta sum_t H(pi(.|s[t])) (0 = the paper)
  std::string task_phase = "reinforce";  ///< the within-task learner (task_phase.hpp)
  PpoConfig ppo;                       ///< its settings when task_phase = "ppo"

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("learning_rate", learning_rate, positive(), "eta (Table I): REINFORCE learning rate, eq. (9)");
    v("discount", discount, {0.0, 1.0, false, true}, "gamma (Table I): discount factor in (0, 1]");
    v("returns", returns, any(), "raw: G[t] as in eq. (8); normalized: G[t] standardised within the episode");
    v("optimizer", optimizer, any(), "update rule for eq. (9)");
    v("entropy_bonus", entropy_bonus, nonNegative(),
      "beta: also ascend beta * sum_t H(pi(.|s[t])), the policy's entropy (0 = the paper's eq. (8))");
    v("task_phase", task_phase, any(),
      "within-task learner of conventional, transfer and CoMPS: reinforce (eqs. (8)-(9), the paper) or ppo");
    v("ppo", ppo, any(), "PPO's settings (task_phase = ppo)");
  }

  template <class R>
  void validate(const R& r) const {
    if (!isTaskPhase(task_phase)) r.failField("task_phase", "unknown task-phase learner \"" + task_phase + "\" (one of: " + taskPhaseNames() + ")");
  }
};

/// eq. (8) for one episode's experience (with `returns` weights; Raw is the paper's).
Eigen::VectorXd policyGradient(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta,
                               const env::Experience& e, double gamma, ReturnWeights returns = ReturnWeights::Raw);

/// The REINFORCE learner of one task: one update (eq. (9)) per episode.
class Reinforce final : public TaskPhase {
 public:
  Reinforce(const policy::MlpPolicy& policy, ReinforceConfig config);

  /// Starts a task (resets the optimizer's moments).
  void beginTask() override;
  /// eq. (9) with the gradient of eq. (8) from episode e (plus the entropy bonus, if any).
  void update(Eigen::VectorXd& theta, const env::Experience& e) override;

  const ReinforceConfig& config() const noexcept { return config_; }

 private:
  const policy::MlpPolicy& policy_;
  ReinforceConfig config_;
  Optimizer optimizer_;
};

}  // namespace uabs::learn
