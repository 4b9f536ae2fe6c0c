#pragma once
/// \file uabs_env.hpp
/// The UABS task as an environment (Section II-A): the MDP with state s[t] = (p_u[t], p[t]),
/// transition eq. (2) and reward eq. (3).
///
/// Step convention. reset() puts the UABS at p_u[0] and the traffic at t = 0. step(a[t])
/// moves the UABS by eq. (2), advances the traffic to t + 1, then the GUEs active at t + 1
/// make packets, the channel decides who is covered (eq. (1), (5)-(7)) and the UABS
/// receives at most C_max of the packets (eq. (3)); that count is r[t], the reward of
/// a[t]. An episode has T steps, t = 0..T-1, so packets are made at t = 1..T.
/// The step itself is env::stepWorld (world.hpp) with one UABS.

#include <cstdint>
#include <vector>

#include "uabs/core/rng.hpp"
#include "uabs/env/fleet_env.hpp"
#include "uabs/env/observation.hpp"
#include "uabs/env/task.hpp"
#include "uabs/radio/channel.hpp"
#include "uabs/radio/packets.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::env {

/// The seeds of one episode: packets and LoS draws, the traffic (SUMO --seed), the actor.
struct EpisodeSeeds {
  std::uint64_t env = 0;
  std::uint64_t traffic = 0;
  std::uint64_t actor = 0;
};

/// The one-UABS environment (fleet.size = 1): a FleetEnv of one UABS. Its steps,
/// draws and numbers are those of the paper's MDP as this class always computed them.
class UabsEnv {
 public:
  /// `traffic` must outlive the environment. Throws unless fleet.size is 1.
  UabsEnv(const TaskParams& params, traffic::TrafficSource& traffic);

  /// Starts an episode. `env_seed` drives packets and LoS draws; `traffic_seed` is given
  /// to the traffic source.
  void reset(std::uint64_t env_seed, std::uint64_t traffic_seed) { fleet_.reset(env_seed, traffic_seed); }

  /// Applies a[t] and returns r[t] (see the step convention above).
  int step(int action);

  bool done() const noexcept { return fleet_.done(); }
  int time() const noexcept { return fleet_.time(); }
  const Observation& observation() const noexcept { return fleet_.observation(0); }
  Vec2 uabsPosition() const noexcept { return fleet_.agent(0).position; }

  /// Links of the active GUEs at the current step (aligned with traffic().vehicles()),
  /// and their packets; empty right after reset().
  const std::vector<radio::LinkSample>& links() const noexcept { return fleet_.agent(0).links; }
  const radio::PacketStep& packets() const noexcept { return fleet_.agent(0).packets; }

  const TaskParams& params() const noexcept { return fleet_.params(); }
  const radio::ChannelModel& channel() const noexcept { return fleet_.channel(); }
  traffic::TrafficSource& traffic() noexcept { return fleet_.traffic(); }
  const traffic::TrafficSource& traffic() const noexcept { return fleet_.traffic(); }
  /// The world step underneath (one UABS).
  const FleetEnv& fleet() const noexcept { return fleet_; }

 private:
  FleetEnv fleet_;
};

}  // namespace uabs::env
