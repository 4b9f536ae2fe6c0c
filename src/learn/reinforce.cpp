#include "uabs/learn/reinforce.hpp"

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
void Reinforce::update(Eigen::VectorXd& theta, const env::Experience& e) {
  optimizer_.ascend(theta, policyGradient(policy_, theta, e, config_.discount, config_.returns));
}

}  // namespace uabs::learn
