#pragma once
/// \file experience.hpp
/// One episode's experience e = [s[0], a[0], r[0], ..., s[T-1], a[T-1], r[T-1]] (eq. (11))
/// with the behaviour probabilities pi_{theta_{i,n}}(a[t] | s[t]) (eq. (12)) that CoMPS's
/// importance weights need, and the episode runner that produces it.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "uabs/core/rng.hpp"
#include "uabs/env/state_encoder.hpp"
#include "uabs/env/uabs_env.hpp"

namespace uabs::env {

struct Experience {
  Eigen::MatrixXd states;        ///< row t: encoded s[t] (T x encoder dim), float-representable
  std::vector<int> actions;      ///< a[t]
  Eigen::VectorXd rewards;       ///< r[t], packets received after a[t]
  Eigen::VectorXd behaviour;     ///< pi_{theta_{i,n}}(a[t] | s[t]) of the policy that acted
  std::vector<Vec2> trajectory;  ///< p_u[0..T]
  std::int64_t packets_made = 0;         ///< packets made by the GUEs over the episode
  std::int64_t packets_deliverable = 0;  ///< made and covered (before the C_max cap)
  std::int64_t vehicle_steps = 0;        ///< sum over t of the active GUEs
  std::int64_t covered_steps = 0;        ///< sum over t of the covered GUEs
  /// Fleets (fleet_episode.hpp): sum over t of the GUEs this UABS serves (association;
  /// each GUE has at most one server, so the fleet's is the sum over its UABS), and the
  /// steps whose move became hover to keep fleet.min_separation. runEpisode leaves both 0.
  std::int64_t served_steps = 0;
  std::int64_t held_steps = 0;

  int steps() const noexcept { return static_cast<int>(actions.size()); }
  /// sum_t r[t]: the packets collected (the quantity of the paper's figures).
  double packets() const { return rewards.sum(); }
  /// Fraction of active GUE-steps that were covered.
  double coverageRatio() const noexcept {
    return vehicle_steps > 0 ? static_cast<double>(covered_steps) / static_cast<double>(vehicle_steps) : 0.0;
  }
  /// Fraction of active GUE-steps this UABS served (fleets; 0 from runEpisode).
  double servedRatio() const noexcept {
    return vehicle_steps > 0 ? static_cast<double>(served_steps) / static_cast<double>(vehicle_steps) : 0.0;
  }
};

/// G[t] = sum_{t'=t}^{T} gamma^{t'-t} r[t'] for every t (eq. (8)), computed backwards in
/// one pass: G[t] = r[t] + gamma G[t+1]. The one home of the return recursion.
Eigen::VectorXd discountedReturns(const Eigen::VectorXd& rewards, double gamma);

/// G[0] = sum_{t} gamma^t r[t]: the discounted return of eq. (4) for one episode.
double discountedReturn(const Eigen::VectorXd& rewards, double gamma);

/// A way of choosing actions: a policy network, or a reference policy.
struct ActionChoice {
  int action = 0;
  double probability = 1.0;  ///< probability with which `action` was chosen
};

class Actor {
 public:
  virtual ~Actor() = default;
  /// Chooses a[t] given the encoded state and the environment (reference policies may
  /// look at positions directly; learners use only `features`).
  virtual ActionChoice act(const Eigen::VectorXd& features, const UabsEnv& env, Rng& rng) = 0;
};

/// Sees every step as it happens (step logs, live view).
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  /// Called after reset() with the initial state.
  virtual void onReset(const UabsEnv& /*env*/) {}
  /// Called after step t: env holds s[t+1], its links and packets.
  virtual void onStep(const UabsEnv& env, int t, int action, int reward) = 0;
};

/// Runs one episode of T steps and returns its experience.
Experience runEpisode(UabsEnv& env, const StateEncoder& encoder, Actor& actor, const EpisodeSeeds& seeds,
                      StepObserver* observer = nullptr);

/// The same episode one step at a time (runEpisode is this for T steps): the live mode
/// stops a window early when the traffic changes, and replaying the recorded window with
/// the same seeds and actor reproduces it exactly.
class EpisodeStepper {
 public:
  /// Resets `env` (reset(seeds.env, seeds.traffic)) and tells the observer.
  EpisodeStepper(UabsEnv& env, const StateEncoder& encoder, Actor& actor, const EpisodeSeeds& seeds,
                 StepObserver* observer = nullptr);
  /// Step t = steps(): a[t] by the actor, r[t] from the env; returns r[t]. At most T steps.
  int step();
  int steps() const noexcept { return t_; }
  bool done() const noexcept { return t_ >= static_cast<int>(e_.actions.size()); }
  /// The experience of the steps taken (trimmed when stopped before T).
  Experience finish();

 private:
  UabsEnv& env_;
  const StateEncoder& encoder_;
  Actor& actor_;
  StepObserver* observer_;
  Rng rng_;
  Experience e_;
  Eigen::VectorXd x_;
  int t_ = 0;
};

}  // namespace uabs::env
