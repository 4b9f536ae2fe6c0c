// Forward pass, sampling, initialisation and configuration of MlpPolicy.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "policy/helpers.hpp"
#include "uabs/core/config_fields.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/policy/mlp.hpp"

namespace uabs::policy {
namespace {

using testing::randomActions;
using testing::randomInputs;

Eigen::VectorXd randomTheta(Rng& rng, Eigen::Index n, double scale) { return testing::randomVector(rng, n, scale); }

TEST(PolicyMlp, ParameterCountAndLayout) {
  const MlpPolicy pi(5, 3, MlpConfig{{8, 4}, 0.01});
  EXPECT_EQ(pi.inputDim(), 5);
  EXPECT_EQ(pi.numActions(), 3);
  EXPECT_EQ(pi.numParameters(), (8 * 5 + 8) + (4 * 8 + 4) + (3 * 4 + 3));
  EXPECT_EQ(pi.weightOffset(1), 0);
  EXPECT_EQ(pi.biasOffset(1), 40);
  EXPECT_EQ(pi.weightOffset(2), 48);
  EXPECT_EQ(pi.biasOffset(3), 48 + 36 + 12);
  const MlpPolicy linear(5, 3, MlpConfig{{}, 0.01});
  EXPECT_EQ(linear.numParameters(), 3 * 5 + 3);
  EXPECT_THROW(MlpPolicy(0, 3, MlpConfig{}), std::invalid_argument);
  EXPECT_THROW(MlpPolicy(5, 0, MlpConfig{}), std::invalid_argument);
  EXPECT_THROW(MlpPolicy(5, 3, MlpConfig{{8, 0}, 0.01}), std::invalid_argument);
}

TEST(PolicyMlp, LogProbabilitiesMatchNaiveImplementation) {
  Rng rng(11);
  for (const std::vector<int>& hidden : {std::vector<int>{}, std::vector<int>{8}, std::vector<int>{16, 8}}) {
    const MlpPolicy pi(6, 5, MlpConfig{hidden, 1.0});
    const Eigen::VectorXd theta = randomTheta(rng, pi.numParameters(), 0.8);
    const Eigen::MatrixXd X = randomInputs(rng, 37, 6);
    const std::vector<int> actions = randomActions(rng, 37, 5);
    const Eigen::VectorXd l = pi.logProbabilities(theta, X, actions);
    ASSERT_EQ(l.size(), 37);
    Eigen::VectorXd probs(5);
    for (Eigen::Index t = 0; t < X.rows(); ++t) {
      const Eigen::VectorXd x = X.row(t).transpose();
      const std::vector<double> ref = testing::naiveLogProbs(pi.widths(), theta.data(), x.data());
      EXPECT_NEAR(l[t], ref[static_cast<std::size_t>(actions[static_cast<std::size_t>(t)])], 1e-12)
          << "row " << t << " hidden size " << hidden.size();
      pi.probabilities(theta, x, probs);
      for (int a = 0; a < 5; ++a) EXPECT_NEAR(probs[a], std::exp(ref[static_cast<std::size_t>(a)]), 1e-13);
    }
  }
}

TEST(PolicyMlp, ProbabilitiesSumToOneAndSurviveHugeLogits) {
  Rng rng(12);
  const MlpPolicy pi(4, 7, MlpConfig{{8}, 1.0});
  Eigen::VectorXd probs(7);
  for (double scale : {0.1, 1.0, 100.0, 1e4}) {
    const Eigen::VectorXd theta = randomTheta(rng, pi.numParameters(), scale);
    const Eigen::VectorXd x = randomInputs(rng, 4, 1).col(0);
    pi.probabilities(theta, x, probs);
    EXPECT_TRUE(probs.allFinite()) << "scale " << scale;
    EXPECT_NEAR(probs.sum(), 1.0, 1e-12) << "scale " << scale;
    EXPECT_GE(probs.minCoeff(), 0.0);
    // Batched log-probabilities stay finite where a naive log(softmax) would overflow.
    const Eigen::MatrixXd X = x.transpose();
    for (int a = 0; a < 7; ++a) EXPECT_TRUE(std::isfinite(pi.logProbabilities(theta, X, {a})[0]));
  }
}

TEST(PolicyMlp, SampleFrequenciesMatchProbabilities) {
  Rng init(13);
  const int A = 6;
  const MlpPolicy pi(5, A, MlpConfig{{8}, 1.0});
  const Eigen::VectorXd theta = randomTheta(init, pi.numParameters(), 0.7);
  const Eigen::VectorXd x = randomInputs(init, 5, 1).col(0);
  Eigen::VectorXd p(A);
  pi.probabilities(theta, x, p);
  // The test is only meaningful if the policy is clearly non-uniform.
  ASSERT_GT(p.maxCoeff() - p.minCoeff(), 0.05);

  Rng rng(14);
  const int draws = 200000;
  std::vector<int> counts(A, 0);
  for (int n = 0; n < draws; ++n) {
    double prob = -1.0;
    const int a = pi.sample(theta, x, rng, &prob);
    ASSERT_GE(a, 0);
    ASSERT_LT(a, A);
    ASSERT_DOUBLE_EQ(prob, p[a]);
    ++counts[static_cast<std::size_t>(a)];
  }
  double chi2 = 0.0;
  for (int a = 0; a < A; ++a) {
    const double expected = draws * p[a];
    const double diff = counts[static_cast<std::size_t>(a)] - expected;
    chi2 += diff * diff / expected;
  }
  // 5 degrees of freedom: P(chi2 > 25) ~ 1.4e-4.
  EXPECT_LT(chi2, 25.0);
}

TEST(PolicyMlp, SampleInvertsTheCdf) {
  // A policy with all mass on one action: every uniform draw must land there.
  const MlpPolicy pi(2, 4, MlpConfig{{}, 1.0});
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(pi.numParameters());
  theta[pi.biasOffset(1) + 2] = 1000.0;
  Rng rng(15);
  const Eigen::Vector2d x(0.3, -0.2);
  for (int n = 0; n < 1000; ++n) EXPECT_EQ(pi.sample(theta, x, rng), 2);
}

TEST(PolicyMlp, InitialParametersDeterministicAndNearUniform) {
  const MlpPolicy pi(66, 9, MlpConfig{{64, 64}, 0.01});
  Rng a(21), b(21), c(22);
  const Eigen::VectorXd ta = pi.initialParameters(a);
  const Eigen::VectorXd tb = pi.initialParameters(b);
  const Eigen::VectorXd tc = pi.initialParameters(c);
  EXPECT_EQ(ta, tb);
  EXPECT_NE(ta, tc);
  for (int k = 1; k <= 3; ++k) {
    const int n_in = pi.widths()[static_cast<std::size_t>(k - 1)];
    const int n_out = pi.widths()[static_cast<std::size_t>(k)];
    double r = std::sqrt(6.0 / (n_in + n_out));
    if (k == 3) r *= 0.01;
    const auto W = ta.segment(pi.weightOffset(k), static_cast<Eigen::Index>(n_in) * n_out);
    EXPECT_LE(W.cwiseAbs().maxCoeff(), r);
    EXPECT_GT(W.cwiseAbs().maxCoeff(), 0.9 * r);  // U(-r, r) fills its range
    EXPECT_NEAR(W.mean(), 0.0, 0.05 * r);
    EXPECT_TRUE(ta.segment(pi.biasOffset(k), n_out).isZero(0.0));
  }
  Rng rng(23);
  Eigen::VectorXd probs(9);
  double worst = 0.0;
  for (int n = 0; n < 100; ++n) {
    const Eigen::VectorXd x = randomInputs(rng, 66, 1, 2.0).col(0);
    pi.probabilities(ta, x, probs);
    worst = std::max(worst, (probs.array() - 1.0 / 9.0).abs().maxCoeff());
  }
  EXPECT_LT(worst, 5e-3);

  // Without the output scaling the same check fails: it does measure something.
  const MlpPolicy unscaled(66, 9, MlpConfig{{64, 64}, 1.0});
  Rng d(21);
  const Eigen::VectorXd tu = unscaled.initialParameters(d);
  double worst_unscaled = 0.0;
  for (int n = 0; n < 100; ++n) {
    const Eigen::VectorXd x = randomInputs(rng, 66, 1, 2.0).col(0);
    unscaled.probabilities(tu, x, probs);
    worst_unscaled = std::max(worst_unscaled, (probs.array() - 1.0 / 9.0).abs().maxCoeff());
  }
  EXPECT_GT(worst_unscaled, 5e-2) << "worst with scale 0.01: " << worst;
}

TEST(PolicyMlp, RejectsMismatchedArguments) {
  const MlpPolicy pi(3, 2, MlpConfig{{4}, 0.01});
  Rng rng(31);
  const Eigen::VectorXd theta = pi.initialParameters(rng);
  Eigen::VectorXd probs(2);
  EXPECT_THROW(pi.probabilities(theta.head(5), Eigen::Vector3d::Zero(), probs), std::invalid_argument);
  EXPECT_THROW(pi.probabilities(theta, Eigen::Vector2d::Zero(), probs), std::invalid_argument);
  const Eigen::MatrixXd X = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_THROW(pi.logProbabilities(theta, X, {0}), std::invalid_argument);
  EXPECT_THROW(pi.logProbabilities(theta, X, {0, 2}), std::invalid_argument);
  EXPECT_THROW(pi.logProbGradient(theta, X, {0, 1}, Eigen::VectorXd::Ones(3)), std::invalid_argument);
  EXPECT_THROW(pi.logProbHvp(theta, X, {0, 1}, Eigen::VectorXd::Ones(2), Eigen::VectorXd::Ones(2),
                             Eigen::VectorXd::Ones(3)),
               std::invalid_argument);
  Eigen::VectorXd th = theta;
  EXPECT_THROW(pi.logProbGradient(th, X, {0, 1}, Eigen::VectorXd::Ones(2), th), std::invalid_argument);
  Eigen::VectorXd v = Eigen::VectorXd::Ones(pi.numParameters());
  EXPECT_THROW(pi.logProbHvp(theta, X, {0, 1}, Eigen::VectorXd::Ones(2), Eigen::VectorXd::Ones(2), v, v),
               std::invalid_argument);
}

TEST(PolicyMlpConfig, FieldsRoundTripAndChecks) {
  MlpConfig c;
  config::readConfig(config::Json::parse(R"({"hidden": [32, 16, 8], "output_init_scale": 0.1})"), c, "policy.json",
                     "policy");
  EXPECT_EQ(c.hidden, (std::vector<int>{32, 16, 8}));
  EXPECT_DOUBLE_EQ(c.output_init_scale, 0.1);
  const config::Json j = config::toJson(c);
  EXPECT_EQ(j.at("hidden"), config::Json::parse("[32, 16, 8]"));
  MlpConfig back;
  config::readConfig(j, back, "x");
  EXPECT_EQ(back.hidden, c.hidden);

  MlpConfig linear;
  config::readConfig(config::Json::parse(R"({"hidden": []})"), linear, "x");
  EXPECT_TRUE(linear.hidden.empty());

  MlpConfig bad;
  EXPECT_THROW(config::readConfig(config::Json::parse(R"({"hidden": [64, 0]})"), bad, "x"), ConfigError);
  EXPECT_THROW(config::readConfig(config::Json::parse(R"({"output_init_scale": -1})"), bad, "x"), ConfigError);
  EXPECT_THROW(config::readConfig(config::Json::parse(R"({"hiden": [3]})"), bad, "x"), ConfigError);
  try {
    config::readConfig(config::Json::parse(R"({"hidden": [64, 0]})"), bad, "p.json", "policy");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "policy.hidden[1]");
  }
  const auto docs = config::describe<MlpConfig>();
  ASSERT_EQ(docs.size(), 2U);
  EXPECT_EQ(docs[0].key, "hidden");
  EXPECT_EQ(docs[0].default_value, "[64,64]");
  EXPECT_FALSE(docs[1].doc.empty());
}

}  // namespace
}  // namespace uabs::policy

namespace uabs::policy {
namespace {

TEST(PolicyMlpTanh, MatchesStdTanh) {
  std::vector<double> x;
  for (double e = -300; e <= 3; e += 0.01) {
    x.push_back(std::pow(10.0, e));
    x.push_back(-std::pow(10.0, e));
  }
  for (double t = -0.2; t <= 0.2; t += 1e-4) x.push_back(t);  // around the branch switch at |x| = 0.1
  x.push_back(0.1);
  x.push_back(-0.1);
  x.push_back(0.0);
  x.push_back(800.0);
  x.push_back(-800.0);
  x.push_back(1.0);  // odd count: the scalar tail runs too
  std::vector<double> y = x;
  detail::tanhInPlace(y.data(), static_cast<Eigen::Index>(y.size()));
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double ref = std::tanh(x[i]);
    ASSERT_EQ(std::signbit(y[i]), std::signbit(ref)) << x[i];
    if (ref != 0.0) worst = std::max(worst, std::abs(y[i] - ref) / std::abs(ref));
    else EXPECT_EQ(y[i], 0.0);
  }
  EXPECT_LT(worst, 1e-15);
  double special[4] = {-0.0, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                       std::numeric_limits<double>::quiet_NaN()};
  detail::tanhInPlace(special, 4);
  EXPECT_TRUE(special[0] == 0.0 && std::signbit(special[0]));
  EXPECT_EQ(special[1], 1.0);
  EXPECT_EQ(special[2], -1.0);
  EXPECT_TRUE(std::isnan(special[3]));
}

}  // namespace
}  // namespace uabs::policy
