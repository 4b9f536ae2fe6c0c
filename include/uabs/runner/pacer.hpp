#pragma once
/// \file pacer.hpp
/// Real-time pacing (--realtime F): step n is due n x step_s / F seconds of wall clock
/// after the start. The one pacer of the task runner (an episode's steps, from its reset)
/// and of the live loop (a run's steps, from the run's start, measuring lateness); a
/// fleet's episode is paced the same (as a fleet observer).

#include <chrono>
#include <optional>

#include "uabs/env/experience.hpp"
#include "uabs/env/fleet_episode.hpp"

namespace uabs::runner {

class Pacer final : public env::StepObserver, public env::FleetObserver {
 public:
  using Clock = std::chrono::steady_clock;

  /// `factor` > 0: simulated seconds per wall second; `step_s`: simulated seconds per step.
  Pacer(double factor, double step_s);

  /// The wall time of step 0.
  void start(Clock::time_point at = Clock::now()) { start_ = at; }
  /// Sleeps until step n (1, 2, ...) is due. Returns how late it was [s] when it was due
  /// already (none: on time, after sleeping).
  std::optional<double> wait(long long n);

  // As a step observer: the clock starts at each episode's reset; step t is step n = t + 1.
  void onReset(const env::UabsEnv&) override { start(); }
  void onStep(const env::UabsEnv&, int t, int, int) override { (void)wait(t + 1); }
  // The same for a fleet's episode.
  void onReset(const env::FleetEnv&) override { start(); }
  void onStep(const env::FleetEnv&, int t, std::span<const int>) override { (void)wait(t + 1); }

 private:
  double period_;  ///< wall seconds per step
  Clock::time_point start_ = Clock::now();
};

}  // namespace uabs::runner
