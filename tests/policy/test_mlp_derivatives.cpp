// First and second derivatives of MlpPolicy against finite differences.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "policy/helpers.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/policy/mlp.hpp"

namespace uabs::policy {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::randomActions;
using testing::randomInputs;
using testing::randomVector;

/// ||a - b|| / max(||a||, ||b||): a norm-based relative error.
double relativeError(const VectorXd& a, const VectorXd& b) {
  const double scale = std::max(a.norm(), b.norm());
  return scale > 0.0 ? (a - b).norm() / scale : 0.0;
}
double relativeError(const MatrixXd& a, const MatrixXd& b) {
  const double scale = std::max(a.norm(), b.norm());
  return scale > 0.0 ? (a - b).norm() / scale : 0.0;
}

/// A random problem: a policy, a theta far from the init (weights large enough that tanh
/// is well into its non-linear range), a batch and per-step weights of both signs.
struct Problem {
  MlpPolicy pi;
  VectorXd theta;
  MatrixXd X;
  std::vector<int> actions;

  Problem(std::vector<int> hidden, int input_dim, int num_actions, Index T, std::uint64_t seed)
      : pi(input_dim, num_actions, MlpConfig{std::move(hidden), 1.0}) {
    Rng rng(seed);
    theta = pi.initialParameters(rng);
    // Scale the weights up (x2.5) and give the biases random values.
    theta *= 2.5;
    for (int k = 1; k < static_cast<int>(pi.widths().size()); ++k)
      for (int i = 0; i < pi.widths()[static_cast<std::size_t>(k)]; ++i)
        theta[pi.biasOffset(k) + i] = 0.5 * rng.normal();
    X = randomInputs(rng, T, input_dim);
    actions = randomActions(rng, T, num_actions);
  }
};

std::string shapeName(const std::vector<int>& hidden) {
  std::ostringstream s;
  s << '{';
  for (std::size_t i = 0; i < hidden.size(); ++i) s << (i ? "," : "") << hidden[i];
  s << '}';
  return s.str();
}

const std::vector<std::vector<int>> kShapes = {{}, {8}, {16, 8}};

TEST(PolicyMlpDerivatives, HiddenUnitsAreNonLinear) {
  // Guards the derivative tests below: at their theta a good share of the tanh units
  // must be saturated, or second-order terms of tanh would go untested.
  const Problem p({16, 8}, 6, 5, 40, 101);
  const MlpPolicy& pi = p.pi;
  const auto W1 = Eigen::Map<const MatrixXd>(p.theta.data() + pi.weightOffset(1), 16, 6);
  const auto b1 = Eigen::Map<const VectorXd>(p.theta.data() + pi.biasOffset(1), 16);
  const MatrixXd a1 = (W1 * p.X.transpose()).colwise() + b1;
  const double saturated = (a1.array().abs() > 1.0).cast<double>().mean();
  EXPECT_GT(saturated, 0.2);
}

TEST(PolicyMlpDerivatives, GradientMatchesCentralDifferences) {
  std::uint64_t seed = 200;
  for (const auto& hidden : kShapes) {
    const Problem p(hidden, 6, 5, 23, ++seed);
    Rng rng(seed + 1000);
    const VectorXd w = randomVector(rng, 23);  // both signs
    ASSERT_LT(w.minCoeff(), 0.0);
    const auto F = [&](const VectorXd& th) { return w.dot(p.pi.logProbabilities(th, p.X, p.actions)); };
    const VectorXd g = p.pi.logProbGradient(p.theta, p.X, p.actions, w);
    ASSERT_EQ(g.size(), p.pi.numParameters());
    VectorXd fd(g.size());
    const double h = 1e-5;
    VectorXd th = p.theta;
    for (Index i = 0; i < g.size(); ++i) {
      th[i] = p.theta[i] + h;
      const double fp = F(th);
      th[i] = p.theta[i] - h;
      const double fm = F(th);
      th[i] = p.theta[i];
      fd[i] = (fp - fm) / (2 * h);
    }
    EXPECT_LT(relativeError(g, fd), 1e-5) << "hidden " << shapeName(hidden);
    EXPECT_GT(g.norm(), 1e-3);
  }
}

/// Phi(theta) = sum_t [ alpha_t l_t + beta_t / 2 (l_t - l_t(theta0))^2 ] has, at theta0,
/// phi' = alpha and phi'' = beta, and gradient sum_t (alpha_t + beta_t (l_t - l_t0)) grad l_t.
/// Its Hessian at theta0 is exactly the operator logProbHvp applies.
VectorXd phiGradient(const Problem& p, const VectorXd& l0, const VectorXd& alpha, const VectorXd& beta,
                     const VectorXd& theta) {
  const VectorXd l = p.pi.logProbabilities(theta, p.X, p.actions);
  const VectorXd w = alpha + (beta.array() * (l - l0).array()).matrix();
  return p.pi.logProbGradient(theta, p.X, p.actions, w);
}

TEST(PolicyMlpDerivatives, HvpMatchesCentralDifferencesOfGradient) {
  std::uint64_t seed = 300;
  const Index T = 29;
  for (const auto& hidden : kShapes) {
    for (const std::string which : {"alpha+beta", "beta=0", "alpha=0"}) {
      const Problem p(hidden, 7, 4, T, ++seed);
      Rng rng(seed + 1000);
      VectorXd alpha = randomVector(rng, T);
      VectorXd beta = randomVector(rng, T);
      if (which == "beta=0") beta.setZero();
      if (which == "alpha=0") alpha.setZero();
      VectorXd v = randomVector(rng, p.pi.numParameters());
      v.normalize();
      const VectorXd l0 = p.pi.logProbabilities(p.theta, p.X, p.actions);

      VectorXd g_alpha;
      const VectorXd hv = p.pi.logProbHvp(p.theta, p.X, p.actions, alpha, beta, v, &g_alpha);
      const double h = 1e-5;
      const VectorXd fd = (phiGradient(p, l0, alpha, beta, p.theta + h * v) -
                           phiGradient(p, l0, alpha, beta, p.theta - h * v)) /
                          (2 * h);
      EXPECT_LT(relativeError(hv, fd), 1e-5) << "hidden " << shapeName(hidden) << ", " << which;
      EXPECT_GT(hv.norm(), 1e-3) << "hidden " << shapeName(hidden) << ", " << which;

      // The gradient returned alongside equals logProbGradient with w = alpha.
      const VectorXd g = p.pi.logProbGradient(p.theta, p.X, p.actions, alpha);
      EXPECT_LT((g_alpha - g).norm(), 1e-12 * std::max(1.0, g.norm())) << shapeName(hidden) << ", " << which;
      // Without the out-parameter the product is the same.
      EXPECT_EQ(hv, p.pi.logProbHvp(p.theta, p.X, p.actions, alpha, beta, v));
    }
  }
}

TEST(PolicyMlpDerivatives, HvpIsLinearInTheWeightsAndTheDirection) {
  const Problem p({16, 8}, 6, 5, 31, 350);
  Rng rng(351);
  const Index n = p.pi.numParameters();
  const VectorXd a1 = randomVector(rng, 31), b1 = randomVector(rng, 31);
  const VectorXd a2 = randomVector(rng, 31), b2 = randomVector(rng, 31);
  const VectorXd u = randomVector(rng, n), v = randomVector(rng, n);
  const auto H = [&](const VectorXd& a, const VectorXd& b, const VectorXd& d) {
    return p.pi.logProbHvp(p.theta, p.X, p.actions, a, b, d);
  };
  const VectorXd lhs = H(a1 + 2 * a2, b1 + 2 * b2, u);
  const VectorXd rhs = H(a1, b1, u) + 2 * H(a2, b2, u);
  EXPECT_LT(relativeError(lhs, rhs), 1e-12);
  EXPECT_LT(relativeError(H(a1, b1, u - 3 * v), H(a1, b1, u) - 3 * H(a1, b1, v)), 1e-12);
}

TEST(PolicyMlpDerivatives, HvpIsSymmetric) {
  std::uint64_t seed = 400;
  for (const auto& hidden : kShapes) {
    const Problem p(hidden, 6, 5, 40, ++seed);
    Rng rng(seed + 1000);
    const VectorXd alpha = randomVector(rng, 40);
    const VectorXd beta = randomVector(rng, 40);
    const VectorXd u = randomVector(rng, p.pi.numParameters());
    const VectorXd v = randomVector(rng, p.pi.numParameters());
    const VectorXd Hu = p.pi.logProbHvp(p.theta, p.X, p.actions, alpha, beta, u);
    const VectorXd Hv = p.pi.logProbHvp(p.theta, p.X, p.actions, alpha, beta, v);
    const double uHv = u.dot(Hv);
    const double vHu = v.dot(Hu);
    // Keep the comparison well posed: u.Hv must not be a near-cancellation.
    ASSERT_GT(std::abs(uHv), 1e-4 * u.norm() * Hv.norm()) << shapeName(hidden);
    EXPECT_LT(std::abs(uHv - vHu) / std::max(std::abs(uHv), std::abs(vHu)), 1e-10) << shapeName(hidden);
  }
}

/// Full Hessian of Phi(theta) = sum_t c_t exp(l_t) (the CoMPS inner objective, phi = exp):
/// columns from HVPs with alpha = beta = c .* exp(l), against a finite-difference Hessian
/// of the scalar Phi alone.
TEST(PolicyMlpDerivatives, FullHessianOfExpObjectiveMatchesFiniteDifferences) {
  std::uint64_t seed = 500;
  for (const auto& hidden : std::vector<std::vector<int>>{{4}, {3, 3}}) {
    const Index T = 6;
    const Problem p(hidden, 3, 3, T, ++seed);
    Rng rng(seed + 1000);
    const VectorXd c = randomVector(rng, T, 2.0);
    const auto Phi = [&](const VectorXd& th) {
      return c.dot(p.pi.logProbabilities(th, p.X, p.actions).array().exp().matrix());
    };
    const Index n = p.pi.numParameters();
    const VectorXd weights = (c.array() * p.pi.logProbabilities(p.theta, p.X, p.actions).array().exp()).matrix();

    MatrixXd H(n, n);
    for (Index j = 0; j < n; ++j)
      H.col(j) = p.pi.logProbHvp(p.theta, p.X, p.actions, weights, weights, VectorXd::Unit(n, j));

    // H_ij ~ [Phi(+i+j) - Phi(+i-j) - Phi(-i+j) + Phi(-i-j)] / (4 h^2)
    const double h = 1e-4;
    MatrixXd fd(n, n);
    VectorXd th = p.theta;
    for (Index i = 0; i < n; ++i) {
      for (Index j = i; j < n; ++j) {
        double acc = 0.0;
        for (int si : {1, -1})
          for (int sj : {1, -1}) {
            th = p.theta;
            th[i] += si * h;
            th[j] += sj * h;
            acc += si * sj * Phi(th);
          }
        fd(i, j) = fd(j, i) = acc / (4 * h * h);
      }
    }
    EXPECT_LT(relativeError(H, fd), 1e-5) << shapeName(hidden);
    EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm()) << shapeName(hidden);
    EXPECT_GT(H.norm(), 1e-2);

    // The gradient of Phi, too: sum_t c_t exp(l_t) grad l_t.
    VectorXd g_out;
    p.pi.logProbHvp(p.theta, p.X, p.actions, weights, weights, VectorXd::Zero(n), &g_out);
    VectorXd g_fd(n);
    for (Index i = 0; i < n; ++i) {
      th = p.theta;
      th[i] += 1e-6;
      const double fp = Phi(th);
      th[i] -= 2e-6;
      g_fd[i] = (fp - Phi(th)) / 2e-6;
    }
    EXPECT_LT(relativeError(g_out, g_fd), 1e-6) << shapeName(hidden);
  }
}

}  // namespace
}  // namespace uabs::policy

namespace uabs::policy {
namespace {

// Batches are processed in column chunks (about 230 rows for width 66); a long batch must
// give the same results as the sum of its rows taken one at a time.
TEST(PolicyMlpDerivatives, LongBatchesEqualSumsOfSingleRows) {
  const Index T = 530;
  const Problem p({64, 32}, 66, 9, T, 600);
  Rng rng(601);
  const VectorXd alpha = randomVector(rng, T);
  const VectorXd beta = randomVector(rng, T);
  const VectorXd v = randomVector(rng, p.pi.numParameters());

  const VectorXd l = p.pi.logProbabilities(p.theta, p.X, p.actions);
  VectorXd g_alpha;
  const VectorXd g = p.pi.logProbGradient(p.theta, p.X, p.actions, alpha);
  const VectorXd hv = p.pi.logProbHvp(p.theta, p.X, p.actions, alpha, beta, v, &g_alpha);

  VectorXd g_sum = VectorXd::Zero(g.size());
  VectorXd hv_sum = VectorXd::Zero(g.size());
  for (Index t = 0; t < T; ++t) {
    const MatrixXd x = p.X.row(t);
    const std::vector<int> a{p.actions[static_cast<std::size_t>(t)]};
    EXPECT_NEAR(l[t], p.pi.logProbabilities(p.theta, x, a)[0], 1e-12) << t;
    g_sum += p.pi.logProbGradient(p.theta, x, a, alpha.segment(t, 1));
    hv_sum += p.pi.logProbHvp(p.theta, x, a, alpha.segment(t, 1), beta.segment(t, 1), v);
  }
  EXPECT_LT(relativeError(g, g_sum), 1e-12);
  EXPECT_LT(relativeError(g_alpha, g_sum), 1e-12);
  EXPECT_LT(relativeError(hv, hv_sum), 1e-12);

  // The out-parameter overloads give the same, and reuse a correctly sized output.
  VectorXd out = VectorXd::Constant(g.size(), 7.0);
  const double* data = out.data();
  p.pi.logProbGradient(p.theta, p.X, p.actions, alpha, out);
  EXPECT_EQ(out, g);
  EXPECT_EQ(out.data(), data);
  p.pi.logProbHvp(p.theta, p.X, p.actions, alpha, beta, v, out);
  EXPECT_EQ(out, hv);
  EXPECT_EQ(out.data(), data);
}

}  // namespace
}  // namespace uabs::policy
