// CoMPS's named variants: the inner step through reinforce.optimizer (comps.inner_step =
// optimizer) and the skilled sets of eq. (14) (comps.skilled = best | latest | topk).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "support/comps_problem.hpp"
#include "uabs/learn/comps.hpp"
#include "uabs/learn/experience_store.hpp"

namespace {

using namespace uabs;
namespace fs = std::filesystem;

using Problem = fixture::CompsProblem;
using fixture::relativeError;

learn::InnerRule adamRule() {
  learn::InnerRule r;
  r.rule = learn::InnerStepRule::Optimizer;
  r.optimizer.kind = learn::OptimizerKind::Adam;
  return r;
}

TEST(CompsInnerStep, AdamRuleIsAdamsFirstStep) {
  const Problem p(1);
  const double eta = 0.01;
  const auto sgd = learn::innerStep(p.pol, p.theta0, p.episode, 0.8, eta, 0.0);
  const auto adam = learn::innerStep(p.pol, p.theta0, p.episode, 0.8, eta, 0.0, learn::ReturnWeights::Raw, adamRule());
  const Eigen::VectorXd u = (sgd.theta - p.theta0) / eta;
  // Adam from zero moments: m^ = u, v^ = u^2, step = eta u / (|u| + eps)
  const Eigen::VectorXd expected = p.theta0 + eta * (u.array() / (u.array().abs() + 1e-8)).matrix();
  EXPECT_LT(relativeError(adam.theta - p.theta0, expected - p.theta0), 1e-6);
  EXPECT_TRUE(sgd.scale.size() == 0);
}

TEST(CompsInnerStep, CapRuleShortensOnlyLongSteps) {
  const Problem p(2);
  const double eta = 0.05;
  const auto sgd = learn::innerStep(p.pol, p.theta0, p.episode, 0.8, eta, 0.0);
  const double norm = ((sgd.theta - p.theta0) / eta).norm();
  learn::InnerRule r;
  r.rule = learn::InnerStepRule::Optimizer;
  r.optimizer.max_gradient_norm = 10.0 * norm;  // inactive: the paper's step
  const auto loose = learn::innerStep(p.pol, p.theta0, p.episode, 0.8, eta, 0.0, learn::ReturnWeights::Raw, r);
  EXPECT_LT(relativeError(loose.theta, sgd.theta), 1e-15);
  r.optimizer.max_gradient_norm = 0.25 * norm;  // active: a step of length eta * cap
  const auto capped = learn::innerStep(p.pol, p.theta0, p.episode, 0.8, eta, 0.0, learn::ReturnWeights::Raw, r);
  EXPECT_NEAR((capped.theta - p.theta0).norm(), eta * 0.25 * norm, 1e-12 * norm);
}

// With the preconditioner held at its value at theta0, the meta-gradient is the exact
// gradient of theta0 -> J~(theta0 + eta D0 u(theta0)): central differences agree.
TEST(CompsMetaGradient, PreconditionedMatchesFiniteDifferencesWithFrozenD) {
  const Problem p(3);
  const double eta = 0.01;
  const auto rule = adamRule();
  const auto m = learn::metaGradient(p.pol, p.theta0, p.episode, p.skilled, 0.8, eta, 0.0, true, learn::ReturnWeights::Raw, rule);
  const Eigen::VectorXd D = learn::innerStep(p.pol, p.theta0, p.episode, 0.8, eta, 0.0, learn::ReturnWeights::Raw, rule).scale;
  ASSERT_EQ(D.size(), p.theta0.size());
  auto objective = [&](const Eigen::VectorXd& th) {
    const Eigen::VectorXd u = (learn::innerStep(p.pol, th, p.episode, 0.8, 1.0, 0.0).theta - th);
    return learn::behaviourCloningLoss(p.pol, th + eta * D.cwiseProduct(u), p.skilled);
  };
  Eigen::VectorXd fd(p.theta0.size());
  const double h = 1e-5;
  for (Eigen::Index k = 0; k < fd.size(); ++k) {
    Eigen::VectorXd a = p.theta0, b = p.theta0;
    a[k] += h;
    b[k] -= h;
    fd[k] = (objective(a) - objective(b)) / (2 * h);
  }
  EXPECT_LT(relativeError(m.gradient, fd), 1e-6);
  EXPECT_NEAR(m.loss, objective(p.theta0), 1e-9 * std::abs(m.loss));
}

TEST(CompsSkilled, BestLatestAndTopK) {
  const fs::path dir = fs::temp_directory_path() / ("uabs_test_skilled_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  learn::ExperienceStore store(dir);
  Rng rng(4);
  std::vector<env::Experience> set;
  for (const double packets : {3.0, 7.0, 7.0, 1.0, 5.0}) {
    env::Experience e;
    e.states = Eigen::MatrixXd::Zero(2, 3);
    e.actions = {0, 1};
    e.rewards = Eigen::VectorXd::Constant(2, packets / 2.0);
    e.behaviour = Eigen::VectorXd::Constant(2, 0.5);
    set.push_back(e);
  }
  store.add(0, set, 1);  // n* = 1, the first of the two maxima
  learn::SkilledChooser best(learn::SkilledSet::Best, 3), latest(learn::SkilledSet::Latest, 3), top(learn::SkilledSet::TopK, 3);
  EXPECT_EQ(best.candidates(store, 0), std::vector<int>{1});
  EXPECT_EQ(latest.candidates(store, 0), std::vector<int>{4});
  EXPECT_EQ(top.candidates(store, 0), (std::vector<int>{1, 2, 4}));
  std::set<double> seen;
  for (int i = 0; i < 60; ++i) seen.insert(top.choose(store, 0, rng).packets());
  EXPECT_EQ(seen, (std::set<double>{7.0, 5.0}));
  // Best and Latest draw nothing from the rng
  Rng a(9), b(9);
  (void)best.choose(store, 0, a);
  (void)latest.choose(store, 0, a);
  EXPECT_EQ(a.uniformInt(1000000), b.uniformInt(1000000));
  fs::remove_all(dir);
}

}  // namespace
