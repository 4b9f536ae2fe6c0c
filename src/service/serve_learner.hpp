#pragma once
// Internal to `uabs serve`: the service's learner, one UABS or a fleet (fleet.size = U > 1),
// and how a task's N episodes run through it: one UABS through runner::TaskRunner and the
// method, a fleet through runner::FleetTaskRunner and learn::FleetLearner (checkpointed as
// one learn::FleetMethod), as `uabs experiment` runs a task.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "service_settings.hpp"
#include "uabs/learn/fleet_method.hpp"
#include "uabs/runner/fleet_task_runner.hpp"

namespace uabs::service {

/// What a task's N episodes gave, one UABS's or a fleet's.
struct ServedTask {
  bool is_fleet = false;
  learn::TaskOutcome one;          ///< one UABS
  runner::FleetTaskResult fleet;   ///< a fleet

  bool aborted() const { return is_fleet ? fleet.outcome.aborted : one.aborted; }
  /// [n]: the UABS's packets, or the fleet's (the sum over its UABS).
  const std::vector<double>& packets() const { return is_fleet ? fleet.outcome.fleet_packets : one.packets; }
  /// n* = argmax_n packets() (the first on ties).
  int bestEpisode() const;
  double meanPackets() const;
  /// The tasks.jsonl line: runner::taskLine, or runner::fleetTaskLine (the one-UABS keys
  /// with the fleet's totals, and uabs[u]).
  config::Json line(const runner::LineContext& context, const tasks::TaskInstance& task) const;
  /// theta_i^0 (a fleet: theta_{u,i}^0 of every UABS) under log.save_initialisations.
  void saveInitialisations(const runner::LogConfig& log, const std::filesystem::path& folder, int index) const;
};

class ServeLearner {
 public:
  ServeLearner(const Settings& settings, const ServeOptions& options, std::filesystem::path state);

  /// (Re)builds the learner on the state's current checkpoint: the store restored to its
  /// files (what an unfinished attempt changed is dropped).
  void rebuild();
  /// What a checkpoint saves: the one-UABS method, or the fleet's learn::FleetMethod.
  const learn::Method& method() const { return *method_; }
  /// Runs a loaded task's N episodes (logs/episodes.jsonl, progress, --realtime, --gui).
  ServedTask run(const tasks::TaskInstance& task, const runner::LineContext& context, const std::string& label);

 private:
  const Settings& settings_;
  const ServeOptions& o_;
  std::filesystem::path state_;
  std::unique_ptr<env::StateEncoder> encoder_;
  std::unique_ptr<learn::Method> method_;
  learn::FleetMethod* fleet_ = nullptr;  ///< method_ when it is a fleet's
};

}  // namespace uabs::service
