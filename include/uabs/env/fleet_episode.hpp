#pragma once
/// \file fleet_episode.hpp
/// Episodes of a fleet: every UABS chooses a_u[t] from its own observation s_u[t], then
/// one world step applies them all. Each UABS gets its own Experience (eq. (11)-(12)):
/// its states, actions, behaviour probabilities, rewards r_u[t] and trajectory.
///
/// Per-UABS counts: packets_made counts every GUE's packets (the same for every UABS),
/// packets_deliverable those of the GUEs the UABS serves, covered_steps the GUEs its links
/// cover (eq. (1)), served or not. For U = 1 the experience is runEpisode's (tested).

#include <Eigen/Core>
#include <span>
#include <vector>

#include "uabs/core/rng.hpp"
#include "uabs/env/experience.hpp"
#include "uabs/env/fleet_env.hpp"
#include "uabs/env/state_encoder.hpp"

namespace uabs::env {

/// Chooses the action of one UABS of a fleet.
class FleetActor {
 public:
  virtual ~FleetActor() = default;
  /// a_u[t] of UABS `agent`, given its encoded state; `rng` is the episode's actor stream,
  /// which the UABS draw from in index order at each step.
  virtual ActionChoice act(const Eigen::VectorXd& features, const FleetEnv& env, int agent, Rng& rng) = 0;
};

/// Watches a fleet's episode (the sumo-gui view): after reset() and after every step.
class FleetObserver {
 public:
  virtual ~FleetObserver() = default;
  virtual void onReset(const FleetEnv& env) = 0;
  /// After step t (the world is at t + 1); actions[u] = a_u[t].
  virtual void onStep(const FleetEnv& env, int t, std::span<const int> actions) = 0;
};

/// One fleet episode step by step (the live mode flies a window so, cutting it where it
/// must): the constructor resets `env` (reset(seeds.env, seeds.traffic)) and tells the
/// observer; step() is world step t = steps(); finish() gives one Experience per UABS,
/// trimmed to the steps taken. runFleetEpisode is this stepper run for T steps.
class FleetEpisodeStepper {
 public:
  FleetEpisodeStepper(FleetEnv& env, const StateEncoder& encoder, FleetActor& actor, const EpisodeSeeds& seeds,
                      FleetObserver* observer = nullptr);
  /// a_u[t] for every UABS (drawn in index order), one world step; returns sum_u r_u[t].
  int step();
  int steps() const noexcept { return t_; }
  bool done() const noexcept { return t_ >= horizon_; }
  std::vector<Experience> finish();

 private:
  FleetEnv& env_;
  const StateEncoder& encoder_;
  FleetActor& actor_;
  FleetObserver* observer_;
  Rng rng_;
  std::vector<Experience> out_;
  Eigen::VectorXd x_;
  std::vector<int> actions_;
  int horizon_;
  int t_ = 0;
};

/// A fleet episode's served fraction: the GUE-steps some UABS served / the active GUE-steps
/// (each GUE has at most one server, and every UABS links to every active GUE, so it is the
/// sum of the UABS's served steps over any one's active steps): a fleet's "coverage".
double fleetServedRatio(const std::vector<Experience>& fleet) noexcept;

/// Runs one episode of T world steps; returns one Experience per UABS, in index order.
/// `observer`, when given, sees the reset and every step.
std::vector<Experience> runFleetEpisode(FleetEnv& env, const StateEncoder& encoder, FleetActor& actor,
                                        const EpisodeSeeds& seeds, FleetObserver* observer = nullptr);

}  // namespace uabs::env
