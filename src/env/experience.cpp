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
  EpisodeStepper stepper(env, encoder, actor, seeds, observer);
  while (!stepper.done()) stepper.step();
  return stepper.finish();
}

EpisodeStepper::EpisodeStepper(UabsEnv& env, const StateEncoder& encoder, Actor& actor, const EpisodeSeeds& seeds,
                               StepObserver* observer)
    : env_(env), encoder_(encoder), actor_(actor), observer_(observer), rng_(seeds.actor), x_(encoder.dim()) {
  const int T = env.params().horizon_steps;
  e_.states.resize(T, encoder.dim());
  e_.actions.resize(static_cast<std::size_t>(T));
  e_.rewards.resize(T);
  e_.behaviour.resize(T);
  e_.trajectory.reserve(static_cast<std::size_t>(T) + 1);
  env.reset(seeds.env, seeds.traffic);
  if (observer != nullptr) observer->onReset(env);
  e_.trajectory.push_back(env.uabsPosition());
}

int EpisodeStepper::step() {
  const int t = t_;
  encoder_.encode(env_.observation(), x_);
  // Round to float so that an experience stored as float32 is bit-exact on reload: the
  // importance ratios of CoMPS then see exactly the states the behaviour policy saw.
  x_ = x_.cast<float>().cast<double>();
  const ActionChoice choice = actor_.act(x_, env_, rng_);
  const int r = env_.step(choice.action);
  e_.states.row(t) = x_.transpose();
  e_.actions[static_cast<std::size_t>(t)] = choice.action;
  e_.rewards[t] = r;
  e_.behaviour[t] = choice.probability;
  e_.trajectory.push_back(env_.uabsPosition());
  const auto& p = env_.packets();
  for (std::size_t g = 0; g < p.made.size(); ++g) e_.packets_made += p.made[g];
  e_.packets_deliverable += p.deliverable;
  e_.vehicle_steps += static_cast<std::int64_t>(env_.links().size());
  for (const auto& l : env_.links()) e_.covered_steps += l.covered ? 1 : 0;
  ++t_;
  if (observer_ != nullptr) observer_->onStep(env_, t, choice.action, r);
  return r;
}

Experience EpisodeStepper::finish() {
  if (t_ < static_cast<int>(e_.actions.size())) {
    e_.states.conservativeResize(t_, e_.states.cols());
    e_.actions.resize(static_cast<std::size_t>(t_));
    e_.rewards.conservativeResize(t_);
    e_.behaviour.conservativeResize(t_);
  }
  return std::move(e_);
}

}  // namespace uabs::env
