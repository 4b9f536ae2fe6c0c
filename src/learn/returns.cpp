#include "uabs/learn/returns.hpp"

#include <cmath>

namespace uabs::learn {

Eigen::VectorXd returnWeights(const Eigen::VectorXd& rewards, double gamma, ReturnWeights kind) {
  Eigen::VectorXd g = env::discountedReturns(rewards, gamma);  // eq. (8)
  if (kind == ReturnWeights::Normalized && g.size() > 1) {
    const double mean = g.mean();
    const double sd = std::sqrt((g.array() - mean).square().sum() / static_cast<double>(g.size()));
    g = (g.array() - mean) / (sd > 1e-12 ? sd : 1.0);
  }
  return g;
}

}  // namespace uabs::learn
