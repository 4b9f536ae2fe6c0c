#include "uabs/learn/reinforce.hpp"

#include "uabs/learn/entropy.hpp"
#include "uabs/learn/returns.hpp"

namespace uabs::learn {

// eq. (8): sum_t grad log pi(a[t]|s[t]) G[t], i.e. the gradient of sum_t G[t] l_t.
Eigen::VectorXd policyGradient(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta,
                               const env::Experience& e, double gamma, ReturnWeights returns) {
  const Eigen::VectorXd G = returnWeights(e.rewards, gamma, returns);
  return policy.logProbGradient(theta, e.states, e.actions, G);
}

Reinforce::Reinforce(const policy::MlpPolicy& policy, ReinforceConfig config)
    : policy_(policy), config_(config), optimizer_(config.optimizer, config.learning_rate) {}

void Reinforce::beginTask() { optimizer_.reset(); }

// eq. (9): theta <- theta + eta grad J
// With an entropy bonus beta > 0: the ascent direction is eq. (8) + beta grad H.
void Reinforce::update(Eigen::VectorXd& theta, const env::Experience& e) {
  if (config_.entropy_bonus > 0.0) {
    Eigen::VectorXd g = policyGradient(policy_, theta, e, config_.discount, config_.returns);
    g += config_.entropy_bonus * entropyGradient(policy_, theta, e.states);
    optimizer_.ascend(theta, g);
    return;
  }
  optimizer_.ascend(theta, policyGradient(policy_, theta, e, config_.discount, config_.returns));
}

TaskPhaseInfo reinforcePhase() {
  return {"reinforce", "REINFORCE, eqs. (8)-(9): one gradient step per episode (the paper)",
          [](const policy::MlpPolicy& policy, const ReinforceConfig& c) { return std::make_unique<Reinforce>(policy, c); }};
}

}  // namespace uabs::learn
