#include "uabs/env/fleet_episode.hpp"

namespace uabs::env {

namespace {

void recordStep(Experience& e, const AgentState& a, int t) {
  e.rewards[t] = a.packets.received_count;
  e.trajectory.push_back(a.position);
  for (const auto m : a.packets.made) e.packets_made += m;
  e.packets_deliverable += a.packets.deliverable;
  e.vehicle_steps += static_cast<std::int64_t>(a.links.size());
  for (const auto& l : a.links) e.covered_steps += l.covered ? 1 : 0;
  for (const auto s : a.served) e.served_steps += s != 0 ? 1 : 0;
  e.held_steps += a.held ? 1 : 0;
}

}  // namespace

FleetEpisodeStepper::FleetEpisodeStepper(FleetEnv& env, const StateEncoder& encoder, FleetActor& actor,
                                         const EpisodeSeeds& seeds, FleetObserver* observer)
    : env_(env), encoder_(encoder), actor_(actor), observer_(observer), rng_(seeds.actor),
      out_(static_cast<std::size_t>(env.agents())), x_(encoder.dim()), actions_(static_cast<std::size_t>(env.agents())),
      horizon_(env.params().horizon_steps) {
  for (auto& e : out_) {
    e.states.resize(horizon_, encoder.dim());
    e.actions.resize(static_cast<std::size_t>(horizon_));
    e.rewards.resize(horizon_);
    e.behaviour.resize(horizon_);
    e.trajectory.reserve(static_cast<std::size_t>(horizon_) + 1);
  }
  env.reset(seeds.env, seeds.traffic);
  for (int u = 0; u < env.agents(); ++u) out_[static_cast<std::size_t>(u)].trajectory.push_back(env.agent(u).position);
  if (observer != nullptr) observer->onReset(env);
}

int FleetEpisodeStepper::step() {
  const int t = t_;
  const int U = env_.agents();
  for (int u = 0; u < U; ++u) {
    Experience& e = out_[static_cast<std::size_t>(u)];
    encoder_.encode(env_.observation(u), x_);
    x_ = x_.cast<float>().cast<double>();  // as EpisodeStepper: float-representable states
    const ActionChoice c = actor_.act(x_, env_, u, rng_);
    e.states.row(t) = x_.transpose();
    e.actions[static_cast<std::size_t>(t)] = c.action;
    e.behaviour[t] = c.probability;
    actions_[static_cast<std::size_t>(u)] = c.action;
  }
  env_.step(actions_);
  for (int u = 0; u < U; ++u) recordStep(out_[static_cast<std::size_t>(u)], env_.agent(u), t);
  ++t_;
  if (observer_ != nullptr) observer_->onStep(env_, t, actions_);
  return env_.fleetReward();
}

std::vector<Experience> FleetEpisodeStepper::finish() {
  if (t_ < horizon_)
    for (auto& e : out_) {
      e.states.conservativeResize(t_, e.states.cols());
      e.actions.resize(static_cast<std::size_t>(t_));
      e.rewards.conservativeResize(t_);
      e.behaviour.conservativeResize(t_);
    }
  return std::move(out_);
}

double fleetServedRatio(const std::vector<Experience>& fleet) noexcept {
  std::int64_t served = 0;
  for (const auto& e : fleet) served += e.served_steps;
  const std::int64_t active = fleet.empty() ? 0 : fleet.front().vehicle_steps;
  return active > 0 ? static_cast<double>(served) / static_cast<double>(active) : 0.0;
}

std::vector<Experience> runFleetEpisode(FleetEnv& env, const StateEncoder& encoder, FleetActor& actor,
                                        const EpisodeSeeds& seeds, FleetObserver* observer) {
  FleetEpisodeStepper stepper(env, encoder, actor, seeds, observer);
  while (!stepper.done()) stepper.step();
  return stepper.finish();
}

}  // namespace uabs::env
