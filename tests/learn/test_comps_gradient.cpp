#include <gtest/gtest.h>

#include <cmath>

#include "support/comps_problem.hpp"
#include "uabs/learn/comps.hpp"
#include "uabs/learn/returns.hpp"

namespace {

using namespace uabs;

using Problem = fixture::CompsProblem;
using fixture::relativeError;

TEST(CompsInnerStep, IsEquationThirteen) {
  const Problem p(1);
  const double eta = 0.05;
  const auto s = learn::innerStep(p.pol, p.theta0, p.episode, 0.8, eta, 0.0);
  // theta0 + eta sum_t rho_t G_t grad log pi_theta0(a_t|s_t), term by term.
  const Eigen::VectorXd G = env::discountedReturns(p.episode.rewards, 0.8);
  Eigen::VectorXd expected = p.theta0;
  for (int t = 0; t < p.episode.states.rows(); ++t) {
    const Eigen::MatrixXd row = p.episode.states.row(t);
    const std::vector<int> a{p.episode.actions[static_cast<std::size_t>(t)]};
    const double pi0 = std::exp(p.pol.logProbabilities(p.theta0, row, a)[0]);
    const double rho = pi0 / p.episode.behaviour[t];
    EXPECT_NEAR(s.rho[t], rho, 1e-12 * rho);
    expected += eta * rho * G[t] * p.pol.logProbGradient(p.theta0, row, a, Eigen::VectorXd::Ones(1));
  }
  EXPECT_LT(relativeError(s.theta, expected), 1e-12);
}

TEST(CompsInnerStep, TruncationCapsTheRatio) {
  const Problem p(2);
  const auto s = learn::innerStep(p.pol, p.theta0, p.episode, 0.8, 0.05, 0.5);
  const Eigen::VectorXd G = env::discountedReturns(p.episode.rewards, 0.8);
  int truncated = 0;
  for (Eigen::Index t = 0; t < G.size(); ++t) {
    EXPECT_NEAR(s.weight[t], G[t] * std::min(s.rho[t], 0.5), 1e-12);
    truncated += s.rho[t] >= 0.5 ? 1 : 0;
  }
  EXPECT_GT(truncated, 0);  // the test exercises the truncated branch
}

// The meta-gradient goes exactly through the inner step: it matches central finite
// differences of theta0 -> J~(theta~*(theta0)) (eq. (13)-(14)) to 1e-6 relative.
TEST(CompsMetaGradient, MatchesFiniteDifferencesOfTheMetaObjective) {
  for (std::uint64_t seed : {3, 4, 5}) {
    for (double clip : {0.0, 1e9, 0.7}) {
      const Problem p(seed);
      const double eta = 0.05;
      const auto m = learn::metaGradient(p.pol, p.theta0, p.episode, p.skilled, 0.8, eta, clip, true);
      EXPECT_NEAR(m.loss, p.metaObjective(p.theta0, eta, clip), 1e-12 * std::abs(m.loss));
      // With truncation, skip the draw if a ratio sits within the FD step of the cap.
      if (clip > 0.0 && clip < 1e8) {
        const auto s = learn::innerStep(p.pol, p.theta0, p.episode, 0.8, eta, clip);
        bool near_cap = false;
        for (Eigen::Index t = 0; t < s.rho.size(); ++t) near_cap = near_cap || std::abs(s.rho[t] - clip) < 1e-3;
        if (near_cap) continue;
      }
      Eigen::VectorXd fd(p.theta0.size());
      const double h = 1e-5;
      for (Eigen::Index k = 0; k < p.theta0.size(); ++k) {
        Eigen::VectorXd plus = p.theta0, minus = p.theta0;
        plus[k] += h;
        minus[k] -= h;
        fd[k] = (p.metaObjective(plus, eta, clip) - p.metaObjective(minus, eta, clip)) / (2 * h);
      }
      EXPECT_LT(relativeError(m.gradient, fd), 1e-6) << "seed " << seed << " clip " << clip;
    }
  }
}

TEST(CompsMetaGradient, FirstOrderDropsTheCurvatureTerm) {
  const Problem p(6);
  const double eta = 0.05;
  const auto exact = learn::metaGradient(p.pol, p.theta0, p.episode, p.skilled, 0.8, eta, 0.0, true);
  const auto first = learn::metaGradient(p.pol, p.theta0, p.episode, p.skilled, 0.8, eta, 0.0, false);
  const auto s = learn::innerStep(p.pol, p.theta0, p.episode, 0.8, eta, 0.0);
  const Eigen::VectorXd g = p.pol.logProbGradient(s.theta, p.skilled.states, p.skilled.actions,
                                                  Eigen::VectorXd::Constant(12, -1.0));
  EXPECT_LT(relativeError(first.gradient, g), 1e-12);
  EXPECT_GT(relativeError(exact.gradient, first.gradient), 1e-4);  // second order matters here
}

TEST(CompsMetaGradient, BehaviourCloningLossIsNegativeLogLikelihood) {
  const Problem p(7);
  double expected = 0.0;
  const Eigen::VectorXd l = p.pol.logProbabilities(p.theta0, p.skilled.states, p.skilled.actions);
  for (Eigen::Index t = 0; t < l.size(); ++t) expected -= l[t];
  EXPECT_DOUBLE_EQ(learn::behaviourCloningLoss(p.pol, p.theta0, p.skilled), expected);
  EXPECT_GT(expected, 0.0);
}

}  // namespace
