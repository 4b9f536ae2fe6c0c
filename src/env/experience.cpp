#include "uabs/env/experience.hpp"

#include <cmath>

namespace uabs::env {

// eq. (8): G[t] = sum_{t'=t}^{T} gamma^{t'-t} r[t']
Eigen::VectorXd discountedReturns(const Eigen::VectorXd& rewards, double gamma) {
  Eigen::VectorXd g(rewards.size());
  double acc = 0.0;
  for (Eigen::Index t = rewards.size() - 1; t >= 0; --t) {
    acc = rewards[t] + gamma * acc;
    g[t] = acc;
  }
  return g;
}

double discountedReturn(const Eigen::VectorXd& rewards, double gamma) {
  return rewards.size() > 0 ? discountedReturns(rewards, gamma)[0] : 0.0;
}

Experience runEpisode(UabsEnv& env, const StateEncoder& encoder, Actor& actor, const EpisodeSeeds& seeds,
                      StepObserver* observer) {
  const int T = env.params().horizon_steps;
  Experience e;
  e.states.resize(T, encoder.dim());
  e.actions.resize(static_cast<std::size_t>(T));
  e.rewards.resize(T);
  e.behaviour.resize(T);
  e.trajectory.reserve(static_cast<std::size_t>(T) + 1);

  Rng rng(seeds.actor);
  env.reset(seeds.env, seeds.traffic);
  if (observer != nullptr) observer->onReset(env);
  e.trajectory.push_back(env.uabsPosition());
  Eigen::VectorXd x(encoder.dim());
  for (int t = 0; t < T; ++t) {
    encoder.encode(env.observation(), x);
    // Round to float so that an experience stored as float32 is bit-exact on reload: the
    // importance ratios of CoMPS then see exactly the states the behaviour policy saw.
    x = x.cast<float>().cast<double>();
    const ActionChoice choice = actor.act(x, env, rng);
    const int r = env.step(choice.action);
    e.states.row(t) = x.transpose();
    e.actions[static_cast<std::size_t>(t)] = choice.action;
    e.rewards[t] = r;
    e.behaviour[t] = choice.probability;
    e.trajectory.push_back(env.uabsPosition());
    const auto& p = env.packets();
    for (std::size_t g = 0; g < p.made.size(); ++g) e.packets_made += p.made[g];
    e.packets_deliverable += p.deliverable;
    e.vehicle_steps += static_cast<std::int64_t>(env.links().size());
    for (const auto& l : env.links()) e.covered_steps += l.covered ? 1 : 0;
    if (observer != nullptr) observer->onStep(env, t, choice.action, r);
  }
  return e;
}

}  // namespace uabs::env
