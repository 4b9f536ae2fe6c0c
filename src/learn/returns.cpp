#include "uabs/learn/returns.hpp"

#include <cmath>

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

Eigen::VectorXd returnWeights(const Eigen::VectorXd& rewards, double gamma, ReturnWeights kind) {
  Eigen::VectorXd g = discountedReturns(rewards, gamma);
  if (kind == ReturnWeights::Normalized && g.size() > 1) {
    const double mean = g.mean();
    const double sd = std::sqrt((g.array() - mean).square().sum() / static_cast<double>(g.size()));
    g = (g.array() - mean) / (sd > 1e-12 ? sd : 1.0);
  }
  return g;
}

}  // namespace uabs::learn
