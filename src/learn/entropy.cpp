// The entropy bonus and its gradient (entropy.hpp).

#include "uabs/learn/entropy.hpp"

#include <cmath>
#include <vector>

namespace uabs::learn {

namespace {

/// pi(.|x_t) for every row, as the columns of an A x T matrix.
Eigen::MatrixXd allProbabilities(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta, const Eigen::MatrixXd& X) {
  Eigen::MatrixXd P(policy.numActions(), X.rows());
  Eigen::VectorXd x(X.cols());
  Eigen::VectorXd p(policy.numActions());
  for (Eigen::Index t = 0; t < X.rows(); ++t) {
    x = X.row(t).transpose();
    policy.probabilities(theta, x, p);
    P.col(t) = p;
  }
  return P;
}

double entropyOf(const Eigen::Ref<const Eigen::VectorXd>& p) {
  double h = 0.0;
  for (Eigen::Index a = 0; a < p.size(); ++a)
    if (p[a] > 0.0) h -= p[a] * std::log(p[a]);
  return h;
}

}  // namespace

double policyEntropy(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta, const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd P = allProbabilities(policy, theta, X);
  double h = 0.0;
  for (Eigen::Index t = 0; t < P.cols(); ++t) h += entropyOf(P.col(t));
  return h;
}

Eigen::VectorXd entropyGradient(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta, const Eigen::MatrixXd& X) {
  const Eigen::Index T = X.rows();
  const int A = policy.numActions();
  const Eigen::MatrixXd P = allProbabilities(policy, theta, X);
  Eigen::MatrixXd rows(T * A, X.cols());
  std::vector<int> actions(static_cast<std::size_t>(T * A));
  Eigen::VectorXd c(T * A);
  for (Eigen::Index t = 0; t < T; ++t) {
    const double H = entropyOf(P.col(t));
    for (int a = 0; a < A; ++a) {
      const Eigen::Index k = t * A + a;
      rows.row(k) = X.row(t);
      actions[static_cast<std::size_t>(k)] = a;
      const double p = P(a, t);
      c[k] = p > 0.0 ? -p * (std::log(p) + H) : 0.0;
    }
  }
  return policy.logProbGradient(theta, rows, actions, c);
}

}  // namespace uabs::learn
