#include <gtest/gtest.h>

#include <numeric>

#include "support/toy_fixture.hpp"
#include "uabs/learn/actors.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/learn/reinforce.hpp"
#include "uabs/learn/returns.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace {

using namespace uabs;

TEST(Returns, DiscountedReturnsByHand) {
  Eigen::VectorXd r(4);
  r << 1, 0, 2, 3;
  const Eigen::VectorXd G = env::discountedReturns(r, 0.5);
  // G[3] = 3, G[2] = 2 + 1.5 = 3.5, G[1] = 0 + 1.75, G[0] = 1 + 0.875
  EXPECT_DOUBLE_EQ(G[3], 3.0);
  EXPECT_DOUBLE_EQ(G[2], 3.5);
  EXPECT_DOUBLE_EQ(G[1], 1.75);
  EXPECT_DOUBLE_EQ(G[0], 1.875);
  EXPECT_DOUBLE_EQ(env::discountedReturn(r, 0.5), 1.875);
}

TEST(Returns, NormalizedWeightsAreStandardisedReturns) {
  Eigen::VectorXd r(5);
  r << 3, 0, 1, 4, 2;
  const Eigen::VectorXd G = env::discountedReturns(r, 0.8);
  const Eigen::VectorXd w = learn::returnWeights(r, 0.8, learn::ReturnWeights::Normalized);
  EXPECT_NEAR(w.mean(), 0.0, 1e-12);
  EXPECT_NEAR(std::sqrt(w.squaredNorm() / 5.0), 1.0, 1e-12);
  // an affine map of G with a positive slope: the order of the steps is kept
  for (int t = 1; t < 5; ++t) EXPECT_EQ(G[t] > G[t - 1], w[t] > w[t - 1]);
  EXPECT_EQ(learn::returnWeights(r, 0.8, learn::ReturnWeights::Raw), G);
  // constant returns: all weights zero, no division by zero
  const Eigen::VectorXd flat = learn::returnWeights(Eigen::VectorXd::Zero(4), 0.8, learn::ReturnWeights::Normalized);
  EXPECT_TRUE(flat.isZero());
}

TEST(Reinforce, GradientIsSumOfScoreTimesReturn) {
  // eq. (8) against a per-step sum of single-row gradients.
  policy::MlpPolicy pol(4, 9, policy::MlpConfig{{6}, 1.0});
  Rng rng(3);
  const Eigen::VectorXd theta = pol.initialParameters(rng);
  env::Experience e;
  e.states = Eigen::MatrixXd::Random(7, 4);
  e.actions = {0, 3, 8, 2, 2, 5, 1};
  e.rewards = Eigen::VectorXd::Random(7).cwiseAbs();
  const Eigen::VectorXd G = env::discountedReturns(e.rewards, 0.8);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(theta.size());
  for (int t = 0; t < 7; ++t) {
    const Eigen::MatrixXd row = e.states.row(t);
    expected += G[t] * pol.logProbGradient(theta, row, {e.actions[static_cast<std::size_t>(t)]}, Eigen::VectorXd::Ones(1));
  }
  EXPECT_LT((learn::policyGradient(pol, theta, e, 0.8) - expected).norm(), 1e-12 * (1.0 + expected.norm()));
}

TEST(Reinforce, SgdStepIsEtaTimesGradient) {
  policy::MlpPolicy pol(4, 9, policy::MlpConfig{{6}, 1.0});
  Rng rng(4);
  Eigen::VectorXd theta = pol.initialParameters(rng);
  const Eigen::VectorXd before = theta;
  env::Experience e;
  e.states = Eigen::MatrixXd::Random(5, 4);
  e.actions = {1, 2, 3, 4, 5};
  e.rewards = Eigen::VectorXd::Ones(5);
  learn::ReinforceConfig c;
  c.learning_rate = 0.25;
  learn::Reinforce reinforce(pol, c);
  reinforce.update(theta, e);  // eq. (9)
  const Eigen::VectorXd g = learn::policyGradient(pol, before, e, c.discount);
  EXPECT_LT((theta - (before + 0.25 * g)).norm(), 1e-12 * (1.0 + g.norm()));
}

// REINFORCE with the paper's eta = 0.001 and gamma = 0.8 on one fixed toy task: the last
// 50 of 500 episodes collect more packets than the first 50, for each of 5 seeds.
TEST(Reinforce, LearnsTheToyTaskForEveryFixedSeed) {
  const env::TaskParams params = fixture::toyTaskParams();
  traffic::ScriptedTraffic traffic(env::toyVehicles(env::ToyConfig{}, params.area, true));
  env::UabsEnv environment(params, traffic);
  const auto encoder = env::makeEncoder(fixture::toyEncoder());
  for (std::uint64_t seed : {11, 12, 13, 14, 15}) {
    learn::MethodSetup setup;
    setup.method = std::string("conventional");
    setup.input_dim = encoder->dim();
    setup.seed = seed;
    const auto method = learn::makeMethod(setup);
    learn::TaskRun run;
    run.env = &environment;
    run.encoder = encoder.get();
    run.episodes = 500;
    run.seed = seed;
    run.traffic_seed = [](int) { return 0; };
    const auto out = method->runTask(run);
    ASSERT_EQ(out.packets.size(), 500u);
    const double first = std::accumulate(out.packets.begin(), out.packets.begin() + 50, 0.0) / 50.0;
    const double last = std::accumulate(out.packets.end() - 50, out.packets.end(), 0.0) / 50.0;
    EXPECT_GT(last, first) << "seed " << seed;
    EXPECT_GT(last, first + 10.0) << "seed " << seed << ": barely learned (" << first << " -> " << last << ")";
  }
}

TEST(Actors, GreedyMovesTowardsCoverage) {
  env::TaskParams params = fixture::toyTaskParams();
  params.uabs.start = {0.0, 20.0};
  // One GUE standing 3 m east of the UABS's start: greedy must step right.
  traffic::ScriptedTraffic traffic({{"g", {{3.0, 20.0}, {3.0, 20.000001}}, 1e-9, 0}});
  env::UabsEnv environment(params, traffic);
  environment.reset(1, 0);
  learn::GreedyActor greedy;
  Rng rng(1);
  const Eigen::VectorXd x;
  EXPECT_EQ(greedy.act(x, environment, rng).action, static_cast<int>(env::Action::Right));
  // Far away (outside every coverage radius): the tie goes to the move nearest to it.
  traffic::ScriptedTraffic far({{"g", {{0.0, 39.0}, {0.0, 39.000001}}, 1e-9, 0}});
  env::UabsEnv environment2(params, far);
  environment2.reset(1, 0);
  EXPECT_EQ(greedy.act(x, environment2, rng).action, static_cast<int>(env::Action::Up));
}

}  // namespace
