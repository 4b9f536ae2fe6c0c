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

#include <cstdint>
#include <vector>

#include "uabs/core/rng.hpp"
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

class UabsEnv {
 public:
  /// `traffic` must outlive the environment.
  UabsEnv(const TaskParams& params, traffic::TrafficSource& traffic);

  /// Starts an episode. `env_seed` drives packets and LoS draws; `traffic_seed` is given
  /// to the traffic source.
  void reset(std::uint64_t env_seed, std::uint64_t traffic_seed);

  /// Applies a[t] and returns r[t] (see the step convention above).
  int step(int action);

  bool done() const noexcept { return t_ >= params_.horizon_steps; }
  int time() const noexcept { return t_; }
  const Observation& observation() const noexcept { return obs_; }
  Vec2 uabsPosition() const noexcept { return uabs_; }

  /// Links of the active GUEs at the current step (aligned with traffic().vehicles()),
  /// and their packets; empty right after reset().
  const std::vector<radio::LinkSample>& links() const noexcept { return links_; }
  const radio::PacketStep& packets() const noexcept { return packets_; }

  const TaskParams& params() const noexcept { return params_; }
  const radio::Channel& channel() const noexcept { return channel_; }
  traffic::TrafficSource& traffic() noexcept { return traffic_; }
  const traffic::TrafficSource& traffic() const noexcept { return traffic_; }

 private:
  void refreshObservation();

  TaskParams params_;
  traffic::TrafficSource& traffic_;
  radio::Channel channel_;
  radio::PacketScheduler scheduler_;
  Rng channel_rng_;
  Rng packet_rng_;
  int t_ = 0;
  Vec2 uabs_ = Vec2::Zero();
  Observation obs_;
  std::vector<radio::LinkSample> links_;
  std::vector<std::uint8_t> covered_;
  radio::PacketStep packets_;
};

}  // namespace uabs::env
