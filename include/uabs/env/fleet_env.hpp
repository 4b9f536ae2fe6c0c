#pragma once
/// \file fleet_env.hpp
/// The UABS task for a fleet of U = fleet.size UABS over one traffic source: the
/// world step of world.hpp behind an environment's interface, one Observation per UABS.
/// UabsEnv (uabs_env.hpp) is this for U = 1.
///
/// Step convention (as UabsEnv's): reset() puts every UABS at its start and the traffic
/// at t = 0; step(a[t]) takes one action per UABS, advances the world to t + 1 and leaves
/// r_u[t] in agent(u).packets.received_count. An episode has T world steps.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "uabs/env/observation.hpp"
#include "uabs/env/task.hpp"
#include "uabs/env/world.hpp"
#include "uabs/radio/channel_model.hpp"
#include "uabs/radio/packets.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::env {

class FleetEnv {
 public:
  /// `traffic` must outlive the environment. The channel model is task.radio.model's; the
  /// fleet is params.fleet, whose `starts` must hold UABS 1..U-1's (tasks::placeFleet draws
  /// them per task), at least fleet.min_separation apart and from task.uabs.start.
  FleetEnv(const TaskParams& params, traffic::TrafficSource& traffic);
  FleetEnv(const FleetEnv&) = delete;  // the observations point into the env
  FleetEnv& operator=(const FleetEnv&) = delete;

  /// Starts an episode. `env_seed` drives packets and LoS draws; `traffic_seed` is given
  /// to the traffic source.
  void reset(std::uint64_t env_seed, std::uint64_t traffic_seed);

  /// Applies a_u[t] = actions[u] for every UABS u (actions.size() == agents()).
  void step(std::span<const int> actions);

  int agents() const noexcept { return static_cast<int>(world_.agents.size()); }
  bool done() const noexcept { return world_.t >= params_.horizon_steps; }
  int time() const noexcept { return world_.t; }

  /// s_u[t] as UABS u sees it (its position, the others', the GUEs).
  const Observation& observation(int u) const { return obs_[static_cast<std::size_t>(u)]; }
  /// UABS u's position, links, association and packets at the current step.
  const AgentState& agent(int u) const { return world_.agents[static_cast<std::size_t>(u)]; }
  /// r_u[t-1]: what UABS u received at the last step.
  int reward(int u) const { return agent(u).packets.received_count; }
  /// sum_u r_u[t-1]: the fleet's packets at the last step.
  int fleetReward() const noexcept { return fleetPackets(world_); }
  /// Moves of the last step that became hover to keep fleet.min_separation.
  int separationHovers() const noexcept { return world_.separation_hovers; }
  const WorldState& state() const noexcept { return world_; }

  const TaskParams& params() const noexcept { return params_; }
  const radio::ChannelModel& channel() const noexcept { return *channel_; }
  traffic::TrafficSource& traffic() noexcept { return traffic_; }
  const traffic::TrafficSource& traffic() const noexcept { return traffic_; }

 private:
  void refreshObservations();

  TaskParams params_;
  traffic::TrafficSource& traffic_;
  std::unique_ptr<const radio::ChannelModel> channel_;
  radio::PacketScheduler scheduler_;
  AssociateFn associate_ = associateBestSnr;
  std::vector<Vec2> starts_;
  std::vector<int> c_max_;
  WorldState world_;
  std::vector<Observation> obs_;
};

}  // namespace uabs::env
