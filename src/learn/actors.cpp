#include "uabs/learn/actors.hpp"

#include <limits>

namespace uabs::learn {

PolicyActor::PolicyActor(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta, bool argmax)
    : policy_(policy), theta_(theta), argmax_(argmax), probs_(policy.numActions()) {}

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

env::ActionChoice RandomActor::act(const Eigen::VectorXd&, const env::UabsEnv&, Rng& rng) {
  return {static_cast<int>(rng.uniformInt(static_cast<std::uint64_t>(env::kNumActions))), 1.0 / env::kNumActions};
}

double GreedyActor::expectedCovered(const env::UabsEnv& env, const Vec2& p) {
  double sum = 0.0;
  const double h = env.params().uabs.altitude_m;
  for (const auto& v : *env.observation().vehicles) sum += env.channel().coverageProbability((p - v.position).norm(), h);
  return sum;
}

env::ActionChoice GreedyActor::act(const Eigen::VectorXd&, const env::UabsEnv& env, Rng&) {
  const auto& params = env.params();
  const auto& vehicles = *env.observation().vehicles;
  if (vehicles.empty()) return {0, 1.0};
  int best = 0;
  double best_score = -1.0;
  double best_tie = std::numeric_limits<double>::infinity();
  for (int a = 0; a < env::kNumActions; ++a) {
    const Vec2 p = env::moveUabs(env.uabsPosition(), a, params.uabs.speed_mps, params.step_s, params.uabs.diagonal,
                                 params.area);
    const double score = expectedCovered(env, p);
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& v : vehicles) nearest = std::min(nearest, (p - v.position).squaredNorm());
    const bool better = score > best_score + 1e-12;
    const bool tie = std::abs(score - best_score) <= 1e-12 && nearest < best_tie - 1e-12;
    if (better || tie) {
      best = a;
      best_score = score;
      best_tie = nearest;
    }
  }
  return {best, 1.0};
}

}  // namespace uabs::learn
