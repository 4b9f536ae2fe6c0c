#include "uabs/learn/returns.hpp"

namespace uabs::learn {

// eq. (8): G[t] = sum_{t'=t}^{T} gamma^{t'-t} r[t']
Eigen::VectorXd discountedReturns(const Eigen::VectorXd& rewards, double gamma) {
  Eigen::VectorXd g(rewards.size());
  double acc = 0.0;
  for (Eigen::Index t = rewards.size() - 1; t >= 0; --t) {
    acc = rewards[t] + gamma * acc;
    g[t] = acc;
  }
  return g;
}

}  // namespace uabs::learn
