#pragma once
/// \file fleet_task_runner.hpp
/// The task runner of a fleet (fleet.size = U > 1): N episodes of one task by one method
/// on env::FleetEnv (learn::FleetLearner runs learners and the references' fleet forms),
/// with the fleet's episode lines and progress. Its lines are the one-UABS lines with the
/// fleet's totals in the same keys (packets = sum over the UABS) plus per-UABS columns
/// under "uabs" (docs/logs.md, "Fleet columns"), so that the summaries and plots read a
/// fleet's run as they read a single UABS's. It paces the steps (`realtime`) and drives
/// the live view as TaskRunner does; it writes no step log.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "uabs/learn/fleet_learner.hpp"
#include "uabs/runner/task_runner.hpp"

namespace uabs::runner {

/// What the runner measured of a fleet task, per episode n, besides the learner's outcome.
struct FleetTaskResult {
  learn::FleetTaskOutcome outcome;
  std::vector<double> returns;                 ///< [n]: sum over u of UABS u's discounted return (eq. (4))
  std::vector<double> served;                  ///< [n]: GUE-steps served by some UABS / active GUE-steps
  std::vector<std::int64_t> held;              ///< [n]: moves that became hover (fleet.min_separation)
  std::vector<std::vector<double>> coverage;   ///< [u][n]: UABS u's covered GUE-steps / active GUE-steps
  std::vector<std::vector<double>> served_by;  ///< [u][n]: GUE-steps UABS u served / active GUE-steps
};

class FleetTaskRunner {
 public:
  /// `discount` is gamma of the logged returns (reinforce.discount).
  FleetTaskRunner(TaskRunnerOptions options, double discount);

  /// Runs `task` for N episodes with every UABS of the fleet. Aborted, with no episode,
  /// when the stop flag was set before the first episode.
  FleetTaskResult run(learn::FleetLearner& method, const tasks::TaskInstance& task, const env::StateEncoder& encoder,
                      std::uint64_t seed, const std::string& label);

 private:
  void logEpisode(int episode, const std::vector<env::Experience>& e, const env::EpisodeSeeds& seeds,
                  FleetTaskResult& result);

  TaskRunnerOptions o_;
  double discount_;
  JsonlWriter episodes_;
  struct NoSink final : learn::EpisodeSink {
    void onEpisode(const learn::EpisodeRecord&) override {}
  } no_sink_;  ///< ProgressSink's inner sink: the fleet's lines are written here
  ProgressSink progress_;
  FleetLiveViewObserver live_view_;
  std::unique_ptr<StepLog> steps_;  ///< log.steps
  int task_ = 0;
  std::string task_id_;
  config::Json sumo_;
};

/// The tasks.jsonl line of a finished fleet task.
config::Json fleetTaskLine(const LineContext& context, const tasks::TaskInstance& task, const FleetTaskResult& result);

/// theta_{u,i}^0 of every UABS u as <folder>/init/uabs_<u>/task_<i>.vec, when
/// log.save_initialisations and the method learns.
void saveFleetInitialisations(const LogConfig& log, const std::filesystem::path& folder, int task,
                              const learn::FleetTaskOutcome& outcome);

}  // namespace uabs::runner
