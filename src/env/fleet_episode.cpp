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

std::vector<Experience> runFleetEpisode(FleetEnv& env, const StateEncoder& encoder, FleetActor& actor,
                                        const EpisodeSeeds& seeds, FleetObserver* observer) {
  const int T = env.params().horizon_steps;
  const int U = env.agents();
  std::vector<Experience> out(static_cast<std::size_t>(U));
  for (auto& e : out) {
    e.states.resize(T, encoder.dim());
    e.actions.resize(static_cast<std::size_t>(T));
    e.rewards.resize(T);
    e.behaviour.resize(T);
    e.trajectory.reserve(static_cast<std::size_t>(T) + 1);
  }
  Rng rng(seeds.actor);
  env.reset(seeds.env, seeds.traffic);
  for (int u = 0; u < U; ++u) out[static_cast<std::size_t>(u)].trajectory.push_back(env.agent(u).position);
  if (observer != nullptr) observer->onReset(env);
  Eigen::VectorXd x(encoder.dim());
  std::vector<int> actions(static_cast<std::size_t>(U));
  for (int t = 0; t < T; ++t) {
    for (int u = 0; u < U; ++u) {
      Experience& e = out[static_cast<std::size_t>(u)];
      encoder.encode(env.observation(u), x);
      x = x.cast<float>().cast<double>();  // as EpisodeStepper: float-representable states
      const ActionChoice c = actor.act(x, env, u, rng);
      e.states.row(t) = x.transpose();
      e.actions[static_cast<std::size_t>(t)] = c.action;
      e.behaviour[t] = c.probability;
      actions[static_cast<std::size_t>(u)] = c.action;
    }
    env.step(actions);
    for (int u = 0; u < U; ++u) recordStep(out[static_cast<std::size_t>(u)], env.agent(u), t);
    if (observer != nullptr) observer->onStep(env, t);
  }
  return out;
}

}  // namespace uabs::env
