#pragma once
/// \file serve.hpp
/// `uabs serve`: a long-running learner. Tasks arrive from a generator on the configured
/// scenario (K tasks or endless) and from a spool folder; each is adapted to for N
/// episodes from the current initialisation, logged, meta-updated and checkpointed
/// before the next one starts. docs/service.md describes the state folder, the spool
/// protocol and the crash-safety guarantees; docs/logs.md the logs.
///
/// State folder:
///   lock                  flock of the running service (state_lock.hpp)
///   service.json          the service's settings (configuration, method, seed, generator)
///   journal.jsonl         task transitions (journal.hpp)
///   checkpoint.json, checkpoints/<v>/, store/   learner state (checkpoint.hpp)
///   logs/tasks.jsonl, logs/episodes.jsonl, logs/steps.jsonl   results (docs/logs.md)
///   logs/service.log      the service's log lines (crash_guard.hpp: quoted after a crash)
///   tasks/<seq>-<name>    task files of finished tasks
///   failed/<seq>-<name>, failed/<seq>-<name>.reason.json      rejected tasks and why
///   work/<seq>/           derived files of a task (nets made by netconvert, ...)
///   init/task_<i>.vec     theta_i^0 of every task (log.save_initialisations)
/// A fleet (fleet.size = U > 1) flies every task with U UABS through learn::FleetLearner
/// (docs/service.md, "A fleet"): its stores are store/uabs_<u>/ (pooled: store/fleet/),
/// its initialisations init/uabs_<u>/task_<i>.vec.
/// Spool protocol: write a file under a name starting with "." (or ending in .tmp or
/// .part) in the spool folder, then rename it to its final name. Files are taken in
/// arrival order (the time of that rename, then the name); a taken file is renamed to
/// ".uabs-taken-<seq>-<name>" in the spool (so paths relative to it keep working) until
/// its task is done (moved to tasks/) or failed (moved to failed/).

#include <atomic>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "uabs/learn/method.hpp"
#include "uabs/runner/experiment_config.hpp"

namespace uabs::service {

struct ServeOptions {
  std::filesystem::path state;
  std::filesystem::path spool;               ///< empty = <state>/spool
  std::string config_source;                 ///< preset or JSON file; empty = the state's, else "urban"
  std::vector<std::string> overrides;        ///< --set key=value
  std::string scenario;                      ///< generator scenario (.sumocfg or net; SUMO builds)
  std::optional<long long> generate;         ///< generator tasks: -1 endless, 0 none; null = default
  std::optional<std::string> method;        ///< a learner; default comps
  std::optional<std::uint64_t> seed;         ///< default 0
  int episodes = 0;                          ///< N (0 = the configuration's experiment.episodes)
  bool log_steps = false;
  double realtime = 0.0;                     ///< pace steps at F x wall clock (0 = unpaced)
  bool gui = false;                          ///< sumo-gui live view (SUMO tasks)
  double poll_s = 0.5;                       ///< spool scan interval when idle
  double settle_s = 1.0;                     ///< leave files younger than this (mtime) for later
  bool exit_when_idle = false;               ///< exit when no task is pending
  int max_tasks = 0;                         ///< exit after this many tasks finished (0 = no limit)
  int retries = 1;                           ///< re-runs after a simulation failure before failing
  std::ostream* progress = nullptr;          ///< progress lines (stderr)
  const std::atomic<bool>* stop = nullptr;   ///< SIGINT / SIGTERM
};

struct ServeResult {
  int done = 0;     ///< tasks completed by this run
  int failed = 0;   ///< tasks failed by this run
  int retried = 0;  ///< attempts aborted and re-queued by this run
  bool stopped = false;  ///< by a signal
  int tasks_done_total = 0;
};

/// Runs the service until stopped, idle (exit_when_idle), max_tasks or the generator is
/// exhausted with no spool (exit_when_idle). Throws Error when the state folder is locked
/// or its settings differ from the options.
ServeResult runService(const ServeOptions& options);

/// The service settings stored in <state>/service.json, if any.
std::optional<config::Json> serviceSettings(const std::filesystem::path& state);

/// The ExperimentConfig, method kind and seed of a state folder (from service.json).
struct StoredService {
  runner::ExperimentConfig config;
  std::string method = "comps";
  std::uint64_t seed = 0;
};
StoredService loadStoredService(const std::filesystem::path& state);

/// Builds the learner of a state folder on its current checkpoint (restores the store).
/// For `inspect --check` and tests: the checkpoint loads.
std::unique_ptr<learn::Method> loadServiceMethod(const std::filesystem::path& state);

}  // namespace uabs::service
