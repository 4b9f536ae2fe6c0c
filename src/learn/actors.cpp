#include "uabs/learn/actors.hpp"

#include "uabs/learn/reference_moves.hpp"

namespace uabs::learn {

PolicyActor::PolicyActor(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta, bool argmax)
    : policy_(policy), theta_(theta), argmax_(argmax), probs_(policy.numActions()) {}

env::ActionChoice FleetPolicyActor::act(const Eigen::VectorXd& x, const env::FleetEnv&, int agent, Rng& rng) {
  double p = 0.0;
  const int a = policy_.sample(thetas_[static_cast<std::size_t>(agent)], x, rng, &p);
  return {a, p};
}

env::ActionChoice PolicyActor::act(const Eigen::VectorXd& features, const env::UabsEnv&, Rng& rng) {
  if (!argmax_) {
    double p = 0.0;
    const int a = policy_.sample(theta_, features, rng, &p);
    return {a, p};
  }
  policy_.probabilities(theta_, features, probs_);
  Eigen::Index best = 0;
  probs_.maxCoeff(&best);
  return {static_cast<int>(best), probs_[best]};
}

env::ActionChoice RandomActor::act(const Eigen::VectorXd&, const env::UabsEnv&, Rng& rng) { return uniformAction(rng); }

double GreedyActor::expectedCovered(const env::UabsEnv& env, const Vec2& p) {
  return learn::expectedCovered(env.channel(), env.params().uabs.altitude_m, p, *env.observation().vehicles);
}

env::ActionChoice GreedyActor::act(const Eigen::VectorXd&, const env::UabsEnv& env, Rng&) {
  return {greedyMove(env.params(), env.channel(), env.uabsPosition(), *env.observation().vehicles), 1.0};
}

}  // namespace uabs::learn
