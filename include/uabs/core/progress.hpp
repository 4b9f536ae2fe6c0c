#pragma once
/// \file progress.hpp
/// Progress of long work on stderr: what is running (task i of K, episode, packets), the
/// rate and the time left. Thread-safe; prints at most once per interval.

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <ostream>
#include <string>

namespace uabs {

class Progress {
 public:
  /// `total` counts the units of work (e.g. episodes over all tasks, seeds and methods).
  Progress(std::string label, std::uint64_t total, std::ostream& out, double interval_s = 2.0);

  /// Adds `units` done and, if the interval has passed, prints `detail` with rate and ETA.
  void advance(std::uint64_t units, const std::string& detail);

  // Honest ETA. Work is not only episodes: after each task a learner meta-updates (CoMPS:
  // I_meta iterations over its store), which can take longer than the task's episodes.
  // With expect() and timed advances, the time left is the episodes left times the
  // measured time per episode plus the task ends left times the measured time per task
  // end, per method (`key`); until a task end of a kind has been measured, the ETA is
  // printed as a lower bound ("ETA >2m").

  /// Work to come for `key` (e.g. a method): `tasks` tasks of `episodes_per_task` episodes;
  /// `task_end_work`: each task ends with work that is not an episode (a learner's
  /// meta-update); false: task ends cost what they are measured to (or nothing).
  void expect(const std::string& key, std::uint64_t tasks, std::uint64_t episodes_per_task,
              bool task_end_work = true);
  /// advance() for one episode of `key`: `gap_s` is the worker time since that worker's
  /// previous episode (< 0: unknown); `first_of_task` when the gap spans a task end (the
  /// previous task's meta-update and this task's set-up, and this episode).
  void advance(const std::string& detail, const std::string& key, double gap_s, bool first_of_task);
  /// Seconds left after `elapsed_s` of wall time; `lower_bound` is set when work whose
  /// duration has not been measured yet is left.
  double secondsLeft(double elapsed_s, bool* lower_bound = nullptr) const;
  /// Prints the final line (total time, mean rate).
  void finish(const std::string& detail = {});

  std::uint64_t done() const;
  double elapsedSeconds() const;

  /// "1h02m", "3m05s", "12s".
  static std::string formatDuration(double seconds);

 private:
  void print(const std::string& detail, bool final);

  std::string label_;
  std::uint64_t total_;
  std::uint64_t done_ = 0;
  std::ostream& out_;
  double interval_s_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  mutable std::mutex mutex_;

  struct Kind {
    std::uint64_t units_total = 0, tasks_total = 0, episodes_per_task = 0, units_done = 0;
    bool task_end_work = true;
    double episode_s = 0, task_end_s = 0;
    std::uint64_t episodes_timed = 0, task_ends_timed = 0;
  };
  std::map<std::string, Kind> kinds_;
};

}  // namespace uabs
