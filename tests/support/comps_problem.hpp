#pragma once
// A small net and two synthetic episodes in double precision for the CoMPS tests: the
// full-set episode was played by a behaviour policy theta_b, the skilled one is any
// action sequence.

#include <Eigen/Core>

#include "uabs/learn/comps.hpp"

namespace uabs::fixture {

struct CompsProblem {
  policy::MlpPolicy pol{5, 9, policy::MlpConfig{{6}, 1.0}};
  Eigen::VectorXd theta0;
  env::Experience episode;
  env::Experience skilled;

  explicit CompsProblem(std::uint64_t seed, int T = 12) {
    Rng rng(seed);
    theta0 = pol.initialParameters(rng);
    const Eigen::VectorXd theta_b = theta0 + 0.3 * Eigen::VectorXd::NullaryExpr(theta0.size(), [&] { return rng.normal(); });
    episode.states = Eigen::MatrixXd::NullaryExpr(T, 5, [&] { return rng.normal(); });
    episode.rewards = Eigen::VectorXd::NullaryExpr(T, [&] { return static_cast<double>(rng.uniformInt(4)); });
    for (int t = 0; t < T; ++t) {
      const Eigen::VectorXd x = episode.states.row(t).transpose();
      double p = 0.0;
      episode.actions.push_back(pol.sample(theta_b, x, rng, &p));
      episode.behaviour.conservativeResize(t + 1);
      episode.behaviour[t] = p;
    }
    skilled.states = Eigen::MatrixXd::NullaryExpr(T, 5, [&] { return rng.normal(); });
    for (int t = 0; t < T; ++t) skilled.actions.push_back(static_cast<int>(rng.uniformInt(9)));
    skilled.rewards = Eigen::VectorXd::Ones(T);
    skilled.behaviour = Eigen::VectorXd::Constant(T, 1.0 / 9.0);
  }

  /// theta0 -> J~(theta~*(theta0)), eqs. (13)-(14) with the paper's plain inner step.
  double metaObjective(const Eigen::VectorXd& th, double eta, double clip) const {
    return learn::behaviourCloningLoss(pol, learn::innerStep(pol, th, episode, 0.8, eta, clip).theta, skilled);
  }
};

inline double relativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / std::max(1e-300, std::max(a.norm(), b.norm()));
}

}  // namespace uabs::fixture
