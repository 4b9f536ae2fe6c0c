#pragma once
/// \file run_logs.hpp
/// The JSON Lines a run writes (schema with examples in docs/logs.md):
///   episodes.jsonl  one line per episode: packets, discounted return, coverage, trajectory
///   tasks.jsonl     one line per task: packets per episode, best episode, initial rollout
///   steps.jsonl     optional, one line per step: UABS position and every vehicle's link
/// Every line is written with one write(2) and flushed at once (JsonlWriter), so a
/// killed process leaves only whole lines.

#include <filesystem>
#include <string>

#include "uabs/core/config_fields.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/progress.hpp"
#include "uabs/env/experience.hpp"
#include "uabs/env/fleet_episode.hpp"
#include "uabs/tasks/task.hpp"
#include "uabs/learn/method.hpp"
#include "uabs/runner/experiment_config.hpp"

namespace uabs::runner {

/// Rounds for logs (positions to mm, dB to 1/1000 dB): shorter lines, nothing lost that matters.
double round3(double x);
config::Json pointJson(const Vec2& p);
/// A method's extras (TaskOutcome::extras) as the logs write them: every floating-point
/// number rounded by round3, the rest as is.
config::Json roundedJson(const config::Json& j);
config::Json trajectoryJson(const std::vector<Vec2>& trajectory);

/// SUMO tasks: what `sumo` needs to re-make an episode's traffic (scenario, warm-up;
/// docs/logs.md), null for other tasks.
config::Json sumoReplayDetails(const tasks::TaskInstance& task);
/// Whether episode n of N carries its trajectory under log.trajectories.
bool logsTrajectory(TrajectoryLog rule, int episode, int episodes);
/// Fields that identify a line: method, seed, task index and id, plus `extra`.
struct LineContext {
  std::string method;
  std::uint64_t seed = 0;
  std::string attempt;  ///< service: the attempt id of a task run (empty in experiments)
};

/// Writes method, seed and attempt (when set) of `context` into a line.
void putContext(config::Json& line, const LineContext& context);

/// episodes.jsonl.
class EpisodeLog final : public learn::EpisodeSink {
 public:
  EpisodeLog(const std::filesystem::path& file, LineContext context, TrajectoryLog trajectories, int episodes);
  void beginTask(const tasks::TaskInstance& task);
  void onEpisode(const learn::EpisodeRecord& record) override;
  JsonlWriter& writer() noexcept { return out_; }

 private:
  JsonlWriter out_;
  LineContext context_;
  TrajectoryLog trajectories_;
  int episodes_;
  int task_ = 0;
  std::string task_id_;
  config::Json sumo_;  ///< SUMO tasks: scenario and warm-up (null otherwise)
};

/// Passes every episode on to `inner` and reports it on the progress line as
/// "<label> episode n/N packets P" (label e.g. "comps s3 task 12/50"), timed under `key`
/// (the method, as in Progress::expect) for the ETA.
class ProgressSink final : public learn::EpisodeSink {
 public:
  ProgressSink(learn::EpisodeSink& inner, Progress* progress, std::string key, int episodes)
      : inner_(inner), progress_(progress), episodes_(episodes), key_(std::move(key)) {}
  void setLabel(std::string label) { label_ = std::move(label); }
  void onEpisode(const learn::EpisodeRecord& record) override;
  /// The progress part of onEpisode alone (fleets, whose episodes are no one Experience).
  void report(int episode, double packets);

 private:
  learn::EpisodeSink& inner_;
  Progress* progress_;
  std::string label_;
  int episodes_;
  std::string key_;  ///< the method
  std::chrono::steady_clock::time_point last_{};
  bool timed_ = false;
};

/// steps.jsonl, a line per step (docs/logs.md): one UABS's action, position and reward and
/// every vehicle's link to it; for a fleet (fleet.size > 1) the same per UABS under "uabs",
/// and every vehicle's server and its link to each UABS.
class StepLog final : public env::StepObserver, public env::FleetObserver {
 public:
  StepLog(const std::filesystem::path& file, LineContext context);
  void beginTask(const tasks::TaskInstance& task);
  void onReset(const env::UabsEnv& env) override;
  void onStep(const env::UabsEnv& env, int t, int action, int reward) override;
  void onReset(const env::FleetEnv& env) override;
  void onStep(const env::FleetEnv& env, int t, std::span<const int> actions) override;

 private:
  JsonlWriter out_;
  LineContext context_;
  int task_ = 0;
  int episode_ = -1;
};

/// A fleet's observers as one (step log and live view or pacer together).
class FleetObserverList final : public env::FleetObserver {
 public:
  void add(env::FleetObserver* o) {
    if (o != nullptr) list_.push_back(o);
  }
  bool empty() const noexcept { return list_.empty(); }
  void onReset(const env::FleetEnv& env) override {
    for (auto* o : list_) o->onReset(env);
  }
  void onStep(const env::FleetEnv& env, int t, std::span<const int> actions) override {
    for (auto* o : list_) o->onStep(env, t, actions);
  }

 private:
  std::vector<env::FleetObserver*> list_;
};

/// Several observers as one (step log and live view together).
class ObserverList final : public env::StepObserver {
 public:
  void add(env::StepObserver* o) {
    if (o != nullptr) list_.push_back(o);
  }
  bool empty() const noexcept { return list_.empty(); }
  void onReset(const env::UabsEnv& env) override {
    for (auto* o : list_) o->onReset(env);
  }
  void onStep(const env::UabsEnv& env, int t, int action, int reward) override {
    for (auto* o : list_) o->onStep(env, t, action, reward);
  }

 private:
  std::vector<env::StepObserver*> list_;
};

/// methods.json: what the plot scripts need to know about a run's methods (name, label,
/// colour, whether it learns), from the method registry.
void writeMethodsFile(const std::filesystem::path& file, const std::vector<std::string>& methods);

/// theta^0 of task i as <dir>/task_<i>.vec (i in 6 digits): the one writer of the
/// initialisation files.
void writeInitialisation(const std::filesystem::path& dir, int task, const Eigen::VectorXd& theta0);

/// theta_i^0 of task i as <folder>/init/task_<i>.vec (i in 6 digits, as the experience
/// store's task files), when log.save_initialisations and the method had one (learners).
void saveInitialisation(const LogConfig& log, const std::filesystem::path& folder, int task,
                        const learn::TaskOutcome& outcome);

/// The tasks.jsonl line of a finished task.
config::Json taskLine(const LineContext& context, const tasks::TaskInstance& task, const learn::TaskOutcome& outcome);

}  // namespace uabs::runner
