#pragma once
/// \file task_runner.hpp
/// The one task runner: N episodes of one task by one method, with the episode and step
/// logs, the live view, real-time pacing, progress and the stop flag. `uabs experiment`
/// runs every task of a (seed, method) pair through one TaskRunner, `uabs serve` every
/// task it takes; anything else that runs tasks (the live mode) uses it too.

#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "uabs/core/progress.hpp"
#include "uabs/env/state_encoder.hpp"
#include "uabs/learn/method.hpp"
#include "uabs/runner/live_view_observer.hpp"
#include "uabs/runner/run_logs.hpp"
#include "uabs/tasks/task.hpp"

namespace uabs::runner {

struct TaskRunnerOptions {
  std::filesystem::path episodes_file;              ///< episodes.jsonl (appended)
  std::optional<std::filesystem::path> steps_file;  ///< steps.jsonl, when asked for
  LineContext context;                              ///< method, seed, attempt of every line
  TrajectoryLog trajectories = TrajectoryLog::All;
  int episodes = 50;                                ///< N
  bool initial_rollout = false;                     ///< learners: also roll out argmax theta_i^0
  bool live_view = false;                           ///< drive the traffic's live view (sumo-gui)
  double realtime = 0.0;                            ///< pace steps at F x wall clock (0 = unpaced)
  Progress* progress = nullptr;                     ///< may be null
  const std::atomic<bool>* stop = nullptr;          ///< checked before the task and after each episode
};

class TaskRunner {
 public:
  explicit TaskRunner(TaskRunnerOptions options);

  /// Runs `task` (its index is the learner's i) for N episodes. The outcome is aborted,
  /// with no episode, when the stop flag was set before the first episode.
  learn::TaskOutcome run(learn::Method& method, const tasks::TaskInstance& task, const env::StateEncoder& encoder,
                         std::uint64_t seed, const std::string& label);

 private:
  TaskRunnerOptions o_;
  EpisodeLog episodes_;
  std::unique_ptr<StepLog> steps_;
  ProgressSink sink_;
  LiveViewObserver live_view_;
};

}  // namespace uabs::runner
