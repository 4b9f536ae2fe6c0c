// The task-phase learners beyond the paper's REINFORCE: the entropy bonus, PPO (GAE, the
// linear baseline, the clipped surrogate's gradient) and the registry that chooses them.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "support/comps_problem.hpp"
#include "support/toy_fixture.hpp"
#include "uabs/core/error.hpp"
#include "uabs/learn/entropy.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/learn/ppo.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace {

using namespace uabs;

struct Episode {
  policy::MlpPolicy pol{5, 9, policy::MlpConfig{{6}, 1.0}};
  Eigen::VectorXd theta;
  env::Experience e;

  explicit Episode(std::uint64_t seed, int T = 15) {
    Rng rng(seed);
    theta = pol.initialParameters(rng);
    e.states = Eigen::MatrixXd::NullaryExpr(T, 5, [&] { return rng.normal(); });
    e.rewards = Eigen::VectorXd::NullaryExpr(T, [&] { return static_cast<double>(rng.uniformInt(5)); });
    for (int t = 0; t < T; ++t) {
      const Eigen::VectorXd x = e.states.row(t).transpose();
      double p = 0.0;
      e.actions.push_back(pol.sample(theta, x, rng, &p));
      e.behaviour.conservativeResize(t + 1);
      e.behaviour[t] = p;
    }
  }
};

template <class F>
Eigen::VectorXd centralDifferences(F f, const Eigen::VectorXd& x, double h) {
  Eigen::VectorXd g(x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    Eigen::VectorXd a = x, b = x;
    a[j] += h;
    b[j] -= h;
    g[j] = (f(a) - f(b)) / (2.0 * h);
  }
  return g;
}

using fixture::relativeError;

TEST(Entropy, UniformPolicyHasLogNPerStep) {
  policy::MlpPolicy pol(3, 9, policy::MlpConfig{{}, 0.0});
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(pol.numParameters());
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(4, 3);
  EXPECT_NEAR(learn::policyEntropy(pol, zero, X), 4.0 * std::log(9.0), 1e-12);
  // the maximum: its gradient vanishes
  EXPECT_LT(learn::entropyGradient(pol, zero, X).norm(), 1e-12);
}

TEST(Entropy, GradientMatchesFiniteDifferences) {
  const Episode p(3);
  const Eigen::VectorXd g = learn::entropyGradient(p.pol, p.theta, p.e.states);
  const Eigen::VectorXd fd =
      centralDifferences([&](const Eigen::VectorXd& th) { return learn::policyEntropy(p.pol, th, p.e.states); }, p.theta, 1e-6);
  EXPECT_LT(relativeError(g, fd), 1e-7);
}

TEST(Ppo, GaeByHand) {
  Eigen::VectorXd r(3), v(4);
  r << 1, 2, 3;
  v << 0.5, 1.0, -1.0, 0.0;
  const double g = 0.5, l = 0.5;
  // delta = r + g V' - V: [1 + 0.5 - 0.5, 2 - 0.5 - 1, 3 + 0 + 1] = [1, 0.5, 4]
  const Eigen::VectorXd A = learn::gaeAdvantages(r, v, g, l);
  EXPECT_DOUBLE_EQ(A[2], 4.0);
  EXPECT_DOUBLE_EQ(A[1], 0.5 + 0.25 * 4.0);
  EXPECT_DOUBLE_EQ(A[0], 1.0 + 0.25 * 1.5);
  // lambda = 1: the discounted returns minus the baseline
  const Eigen::VectorXd A1 = learn::gaeAdvantages(r, v, g, 1.0);
  const Eigen::VectorXd G = env::discountedReturns(r, g);
  for (int t = 0; t < 3; ++t) EXPECT_NEAR(A1[t], G[t] - v[t], 1e-12);
}

TEST(Ppo, LinearBaselineRecoversALinearTarget) {
  Rng rng(5);
  const Eigen::MatrixXd X = Eigen::MatrixXd::NullaryExpr(40, 3, [&] { return rng.normal(); });
  const Eigen::MatrixXd phi = learn::LinearBaseline::features(X);
  ASSERT_EQ(phi.cols(), 7);
  Eigen::VectorXd w(7);
  w << 1.0, -2.0, 0.5, 3.0, -1.0, 0.25, 4.0;
  learn::LinearBaseline b(1e-9, 2);
  EXPECT_TRUE(b.values(X).isZero());  // before any fit: V = 0
  b.fit(X, phi * w);
  const Eigen::VectorXd v = b.values(X);
  ASSERT_EQ(v.size(), 41);
  EXPECT_LT((v.head(40) - phi * w).norm(), 1e-5 * (phi * w).norm());
  EXPECT_EQ(v[40], 0.0);
}

// The clipped surrogate, summed over t, as a function of theta (the test's own formula).
double surrogate(const Episode& p, const Eigen::VectorXd& th, const Eigen::VectorXd& A, double eps) {
  const Eigen::VectorXd l = p.pol.logProbabilities(th, p.e.states, p.e.actions);
  double s = 0.0;
  for (Eigen::Index t = 0; t < A.size(); ++t) {
    const double r = std::exp(l[t]) / p.e.behaviour[t];
    s += std::min(r * A[t], std::clamp(r, 1.0 - eps, 1.0 + eps) * A[t]);
  }
  return s;
}

TEST(Ppo, SurrogateGradientMatchesFiniteDifferences) {
  const Episode p(7);
  learn::ReinforceConfig c;
  c.task_phase = "ppo";
  const learn::Ppo ppo(p.pol, c);
  const Eigen::VectorXd A = ppo.advantages(p.e);
  // Away from the acting policy, so that some ratios are clipped and some are not.
  Rng rng(8);
  const Eigen::VectorXd th = p.theta + 0.15 * Eigen::VectorXd::NullaryExpr(p.theta.size(), [&] { return rng.normal(); });
  const Eigen::VectorXd l = p.pol.logProbabilities(th, p.e.states, p.e.actions);
  int clipped = 0, free = 0;
  for (Eigen::Index t = 0; t < A.size(); ++t) {
    const double r = std::exp(l[t]) / p.e.behaviour[t];
    ASSERT_GT(std::abs(r - 0.8), 1e-4);  // not on a kink
    ASSERT_GT(std::abs(r - 1.2), 1e-4);
    ((A[t] >= 0 ? r > 1.2 : r < 0.8) ? clipped : free) += 1;
  }
  EXPECT_GT(clipped, 0);
  EXPECT_GT(free, 0);
  const Eigen::VectorXd g = ppo.surrogateGradient(th, p.e, A);
  const Eigen::VectorXd fd = centralDifferences([&](const Eigen::VectorXd& x) { return surrogate(p, x, A, 0.2); }, th, 1e-7);
  EXPECT_LT(relativeError(g, fd), 1e-5);
}

TEST(Ppo, AtTheActingPolicyTheSurrogateGradientIsThePolicyGradient) {
  const Episode p(9);
  learn::ReinforceConfig c;
  c.ppo.epochs = 1;
  const learn::Ppo ppo(p.pol, c);
  const Eigen::VectorXd A = ppo.advantages(p.e);
  // r_t = 1: nothing is clipped and the weights are the advantages
  const Eigen::VectorXd expected = p.pol.logProbGradient(p.theta, p.e.states, p.e.actions, A);
  EXPECT_LT(relativeError(ppo.surrogateGradient(p.theta, p.e, A), expected), 1e-9);
}

TEST(TaskPhase, RegistryNamesAndErrors) {
  EXPECT_TRUE(learn::isTaskPhase("reinforce"));
  EXPECT_TRUE(learn::isTaskPhase("ppo"));
  EXPECT_FALSE(learn::isTaskPhase("sac"));
  policy::MlpPolicy pol(3, 9);
  learn::ReinforceConfig c;
  c.task_phase = "sac";
  try {
    (void)learn::makeTaskPhase(pol, c);
    FAIL() << "an unknown task-phase learner was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "reinforce.task_phase");
    EXPECT_NE(std::string(e.what()).find("ppo"), std::string::npos);
  }
  c.task_phase = "ppo";
  EXPECT_NE(dynamic_cast<learn::Ppo*>(learn::makeTaskPhase(pol, c).get()), nullptr);
}

// PPO on one fixed toy task, as REINFORCE's seeded learning test: the last 50 of 300
// episodes collect more packets than the first 50, for each of 3 seeds.
TEST(Ppo, LearnsTheToyTaskForEveryFixedSeed) {
  const env::TaskParams params = fixture::toyTaskParams();
  traffic::ScriptedTraffic traffic(env::toyVehicles(env::ToyConfig{}, params.area, true));
  env::UabsEnv environment(params, traffic);
  const auto encoder = env::makeEncoder(fixture::toyEncoder());
  for (std::uint64_t seed : {21, 22, 23}) {
    learn::MethodSetup setup;
    setup.method = std::string("conventional");
    setup.input_dim = encoder->dim();
    setup.seed = seed;
    setup.settings["reinforce"] = {{"task_phase", "ppo"}, {"learning_rate", 0.003}};
    const auto method = learn::makeMethod(setup);
    learn::TaskRun run;
    run.env = &environment;
    run.encoder = encoder.get();
    run.episodes = 300;
    run.seed = seed;
    run.traffic_seed = [](int) { return 0; };
    const auto out = method->runTask(run);
    ASSERT_EQ(out.packets.size(), 300u);
    const double first = std::accumulate(out.packets.begin(), out.packets.begin() + 50, 0.0) / 50.0;
    const double last = std::accumulate(out.packets.end() - 50, out.packets.end(), 0.0) / 50.0;
    EXPECT_GT(last, first + 10.0) << "seed " << seed << ": " << first << " -> " << last;
  }
}

}  // namespace
