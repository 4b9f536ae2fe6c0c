#include "uabs/experiment/experiment.hpp"

#include <chrono>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>

#include "uabs/core/build_info.hpp"
#include "uabs/core/cpu_time.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/progress.hpp"
#include "uabs/learn/fleet_method.hpp"
#include "uabs/runner/fleet_task_runner.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/runner/task_runner.hpp"
#include "uabs/runner/run_logs.hpp"
#include "uabs/experiment/heldout.hpp"
#include "uabs/experiment/summary.hpp"

namespace uabs::experiment {

using namespace uabs::runner;  // the runner layer (one namespace down)

namespace fs = std::filesystem;

fs::path pairFolder(const fs::path& out, const std::string& method, std::uint64_t seed) {
  return out / method / ("seed_" + std::to_string(seed));
}

namespace {

struct Pair {
  std::string method;
  std::uint64_t seed;
};

/// What every pair does around its tasks: a fresh folder (an unfinished earlier attempt
/// starts over), its wall and thread-CPU clocks, and done.json last. A pair runs on one
/// thread (traffic was prepared before), so that thread's CPU time is the pair's cost.
class PairRecord {
 public:
  explicit PairRecord(fs::path folder) : folder_(std::move(folder)) {
    std::error_code ec;
    fs::remove_all(folder_, ec);
    makeDirectories(folder_);
  }
  /// done.json: method, seed, seconds, cpu_seconds (less `excluded_cpu`), then `extra`'s keys.
  void finish(const ExperimentConfig& config, const Pair& pair, double excluded_cpu, const config::Json& extra) const {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double cpu = threadCpuSeconds() - cpu_start_ - excluded_cpu;
    std::error_code ec;
    if (!config.log.keep_experience) fs::remove_all(folder_ / "store", ec);
    config::Json done{{"method", pair.method}, {"seed", pair.seed}, {"seconds", round3(seconds)}, {"cpu_seconds", round3(cpu)}};
    for (const auto& [key, value] : extra.items()) done[key] = value;
    writeFileAtomic(folder_ / "done.json", done.dump(2));
  }

 private:
  fs::path folder_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double cpu_start_ = threadCpuSeconds();
};

/// The task runner's options of a pair: its logs in `folder`, the live view, progress, stop.
TaskRunnerOptions pairOptions(const ExperimentConfig& config, const Pair& pair, const fs::path& folder,
                              Progress* progress, const std::atomic<bool>* stop) {
  TaskRunnerOptions o = taskRunnerOptions(config, Command::Experiment, folder, LineContext{pair.method, pair.seed, {}});
  o.live_view = config.scenario.sumo && config.scenario.sumo->traffic.sumo.gui.enabled;
  o.progress = progress;
  o.stop = stop;
  return o;
}

/// "comps s3 task 12/50": the progress label of task i of a pair.
std::string taskLabel(const Pair& pair, int i, int tasks) {
  return pair.method + " s" + std::to_string(pair.seed) + " task " + std::to_string(i + 1) + "/" + std::to_string(tasks);
}

/// Runs all K tasks of one (seed, method) pair into its folder.
bool runPair(const ExperimentConfig& config, const tasks::TaskStream& stream, const HeldoutEvaluation* heldout,
             const Pair& pair, const fs::path& folder, Progress* progress, const std::atomic<bool>* stop) {
  const PairRecord record(folder);
  double heldout_cpu = 0.0;
  const auto encoder = makeConfiguredEncoder(config);
  auto method = learn::makeMethod(methodSetup(config, pair.method, pair.seed, encoder->dim(), folder / "store"));
  const TaskRunnerOptions o = pairOptions(config, pair, folder, progress, stop);
  TaskRunner runner(o);
  JsonlWriter tasks(folder / "tasks.jsonl");
  JsonlWriter heldout_log;
  if (heldout != nullptr) heldout_log = JsonlWriter(folder / "heldout.jsonl");
  for (int i = 0; i < stream.size(); ++i) {
    const tasks::TaskInstance task = stream.task(i);
    const learn::TaskOutcome outcome = runner.run(*method, task, *encoder, pair.seed, taskLabel(pair, i, stream.size()));
    if (outcome.aborted) return false;
    saveInitialisation(config.log, folder, i, outcome);
    tasks.write(taskLine(o.context, task, outcome));
    if (heldout != nullptr) {
      const double before = threadCpuSeconds();
      heldout->afterTask(i, *method, pair.seed, *encoder, heldout_log);  // touches no learner state
      heldout_cpu += threadCpuSeconds() - before;
    }
  }
  config::Json extra = config::Json::object();
  if (heldout != nullptr) extra["heldout_cpu_seconds"] = round3(heldout_cpu);
  record.finish(config, pair, heldout_cpu, extra);
  return true;
}

/// runPair for a fleet (fleet.size > 1): every method through learn::FleetLearner (the
/// learners as fleet.learning says, the references in their fleet forms) on the same tasks.
bool runFleetPair(const ExperimentConfig& config, const tasks::TaskStream& stream, const HeldoutEvaluation* heldout,
                  const Pair& pair, const fs::path& folder, Progress* progress, const std::atomic<bool>* stop) {
  const PairRecord record(folder);
  double heldout_cpu = 0.0;
  const auto encoder = makeConfiguredEncoder(config);
  const learn::MethodSetup setup = methodSetup(config, pair.method, pair.seed, encoder->dim(), folder / "store");
  learn::FleetLearner method(setup, config.fleet.learning, config.fleet.size);
  const TaskRunnerOptions o = pairOptions(config, pair, folder, progress, stop);
  FleetTaskRunner runner(o, setup.discount);
  JsonlWriter tasks(folder / "tasks.jsonl");
  JsonlWriter heldout_log;
  if (heldout != nullptr) heldout_log = JsonlWriter(folder / "heldout.jsonl");
  for (int i = 0; i < stream.size(); ++i) {
    const tasks::TaskInstance task = stream.task(i);
    const FleetTaskResult result = runner.run(method, task, *encoder, pair.seed, taskLabel(pair, i, stream.size()));
    if (result.outcome.aborted) return false;
    saveFleetInitialisations(config.log, folder, i, result.outcome);
    tasks.write(fleetTaskLine(o.context, task, result));
    if (heldout != nullptr) {
      const double before = threadCpuSeconds();
      heldout->afterFleetTask(i, method, setup, pair.seed, *encoder, heldout_log);  // touches no learner state
      heldout_cpu += threadCpuSeconds() - before;
    }
  }
  config::Json extra{{"fleet_size", config.fleet.size}};
  if (heldout != nullptr) extra["heldout_cpu_seconds"] = round3(heldout_cpu);
  record.finish(config, pair, heldout_cpu, extra);
  return true;
}

/// What a fleet experiment cannot do yet, refused before anything runs.
void checkFleetSupport(const ExperimentConfig& config) {
  if (config.fleet.size <= 1) return;
  const std::string origin = "experiment (fleet.size = " + std::to_string(config.fleet.size) + ")";
  for (const auto& m : config.experiment.methods) learn::requireFleetForm(m, config.fleet.size, origin, "experiment.methods");
}

/// What of a resolved configuration decides a run folder's numbers: an earlier invocation's
/// and this one's must agree on it.
config::Json comparable(config::Json j) {
  j["experiment"].erase("workers");  // how many pairs run at once
  j.erase("live");                   // uabs live only
  // Keys that change nothing where they do not apply.
  if (j.contains("encoder") && j["encoder"].value("kind", "") != "positions") j["encoder"].erase("max_users");
  if (!j.contains("heldout") || j["heldout"].value("tasks", 0) == 0) j.erase("heldout");
  if (!j.contains("fleet") || j["fleet"] == config::toJson(FleetSettings{})) {  // one UABS
    j.erase("fleet");
    if (j.contains("encoder")) j["encoder"].erase("other_uabs");
  }
  return j;
}

/// An earlier invocation's config.json as this build reads it (storedConfigJson), so that
/// keys added since then stand at their defaults; the keys one UABS had before the fleet
/// section (task.uabs.count = 1, other_starts = []) are dropped first.
config::Json previousConfig(config::Json j, const fs::path& file) {
  if (j.contains("task") && j["task"].contains("uabs")) {
    config::Json& u = j["task"]["uabs"];
    if (u.value("count", 1) == 1) u.erase("count");
    if (u.contains("other_starts") && u["other_starts"].empty()) u.erase("other_starts");
  }
  return storedConfigJson(j, file.string(), "");
}

/// One line per invocation: when, on what, built how, how long, what it did (and, for a
/// single phase, which).
void recordInvocation(const fs::path& out, const std::string& started, const ExperimentResult& result, int workers,
                      const ExperimentOptions& options) {
  config::Json line{{"started", started},
                    {"finished", nowIso8601()},
                    {"wall_seconds", round3(result.seconds)},
                    {"workers", workers},
                    {"pairs_run", result.pairs_run},
                    {"pairs_skipped", result.pairs_skipped},
                    {"stopped", result.stopped},
                    {"build", buildInfo()},
                    {"machine", machineInfo()}};
  if (options.phase != ExperimentPhase::All) {
    static const char* const names[] = {"all", "prepare", "pairs", "summarize"};
    line["phase"] = names[static_cast<int>(options.phase)];
    if (options.phase == ExperimentPhase::Pairs)
      line["shard"] = std::to_string(options.pairs.shard) + "/" + std::to_string(options.pairs.shards);
  }
  JsonlWriter(out / "invocations.jsonl").write(line);
}

/// config.json: written by the first invocation, checked by every later one (a folder
/// holds one experiment).
void checkConfigFile(const fs::path& out, const ExperimentConfig& config, ExperimentPhase phase) {
  const config::Json resolved = resolvedJson(config);
  const fs::path config_file = out / "config.json";
  if (fs::exists(config_file)) {
    const config::Json previous = previousConfig(config::loadJsonFile(config_file.string()), config_file);
    if (comparable(previous) != comparable(resolved))
      throw ConfigError(config_file.string(), "",
                        "this folder holds an experiment with a different configuration; choose another --out");
  } else if (phase == ExperimentPhase::Summarize) {
    throw IoError(config_file.string() + ": no experiment in this folder to summarize (run --prepare and the pairs first)");
  } else {
    writeFileAtomic(config_file, resolved.dump(2) + "\n");
  }
}

/// The expensive traffic work of every task, in this thread (libsumo runs one simulation
/// per process), before any pair runs.
void prepareTraffic(const ExperimentConfig& config, const tasks::TaskStream& stream, int episodes,
                    const ExperimentOptions& options) {
  for (int i = 0; i < stream.size(); ++i) {
    if (options.stop != nullptr && options.stop->load()) break;
    if (options.progress != nullptr && config.scenario.kind == "sumo")
      *options.progress << "[" << config.name << "] preparing traffic of task " << i + 1 << "/" << stream.size() << "\n";
    stream.prepare(i, episodes);
  }
}

/// The pairs this invocation runs: those it selects without done.json (counted in
/// `result`), the slow learners first so that the cores stay busy to the end.
std::vector<Pair> pairsToRun(const ExperimentConfig& config, const fs::path& out, const ExperimentOptions& options,
                             ExperimentResult& result) {
  std::vector<Pair> todo;
  for (const ExperimentPair& p : experimentPairs(config)) {  // methods-major, as the pair index
    if (options.phase == ExperimentPhase::Pairs && !options.pairs.selects(p.index)) continue;
    ++result.pairs_total;
    if (fs::exists(pairFolder(out, p.method, p.seed) / "done.json"))
      ++result.pairs_skipped;
    else
      todo.push_back({p.method, p.seed});
  }
  std::stable_sort(todo.begin(), todo.end(), [](const Pair& a, const Pair& b) {
    return learn::isLearner(a.method) && !learn::isLearner(b.method);
  });
  return todo;
}

/// The progress line of the pairs (null when quiet), and what is to do.
std::unique_ptr<Progress> pairsProgress(const ExperimentConfig& config, const std::vector<Pair>& todo, int tasks,
                                        int episodes, const ExperimentResult& result, const fs::path& out,
                                        const ExperimentOptions& options) {
  if (options.progress == nullptr) return nullptr;
  const std::uint64_t total = static_cast<std::uint64_t>(todo.size()) * static_cast<std::uint64_t>(tasks) *
                              static_cast<std::uint64_t>(episodes);
  auto progress = std::make_unique<Progress>(config.name, total, *options.progress, options.progress_interval_s);
  for (const auto& p : todo) progress->expect(p.method, tasks, episodes, learn::isLearner(p.method));
  *options.progress << "[" << config.name << "] " << todo.size() << " (seed, method) pairs to run, "
                    << result.pairs_skipped << " already done; " << tasks << " tasks x " << episodes
                    << " episodes each; output " << out.string() << "\n";
  return progress;
}

/// experiment.workers (0: the cores), one for live SUMO traffic, at most one per pair.
int workerCount(const ExperimentConfig& config, std::size_t pairs, std::ostream* progress) {
  int workers = config.experiment.workers > 0 ? config.experiment.workers
                                              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (config.scenario.kind == "sumo" &&
      (config.scenario.sumo->traffic.mode == traffic::TrafficMode::Live || config.scenario.sumo->traffic.sumo.gui.enabled)) {
    if (workers > 1 && progress != nullptr)
      *progress << "[" << config.name << "] live SUMO traffic: one (seed, method) pair at a time\n";
    workers = 1;  // one live simulation per process (libsumo) and a libtraci used from one thread
  }
  return std::max(1, std::min<int>(workers, static_cast<int>(pairs)));
}

/// Runs `todo` on `workers` threads (result.pairs_run counts the finished ones); true
/// when a pair was stopped. The first failure is rethrown once every thread has ended.
bool runPairs(const ExperimentConfig& config, const tasks::TaskStream& stream, const HeldoutEvaluation* heldout,
              const std::vector<Pair>& todo, int workers, const fs::path& out, Progress* progress,
              const std::atomic<bool>* stop, ExperimentResult& result) {
  std::mutex mutex;
  std::size_t next = 0;
  std::exception_ptr failure;
  bool stopped = false;
  auto worker = [&]() {
    for (;;) {
      Pair pair{};
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (next >= todo.size() || failure) return;
        pair = todo[next++];
      }
      try {
        const fs::path folder = pairFolder(out, pair.method, pair.seed);
        const bool done = config.fleet.size > 1 ? runFleetPair(config, stream, heldout, pair, folder, progress, stop)
                                                : runPair(config, stream, heldout, pair, folder, progress, stop);
        std::lock_guard<std::mutex> lock(mutex);
        if (done)
          ++result.pairs_run;
        else
          stopped = true;
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
      }
      if (stop != nullptr && stop->load()) return;
    }
  };
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return stopped;
}

}  // namespace

ExperimentResult runExperiment(const ExperimentConfig& given, const fs::path& out, const ExperimentOptions& options) {
  const ExperimentConfig config = withRunFolder(given, out.string());
  checkFleetSupport(config);
  const auto start = std::chrono::steady_clock::now();
  const std::string started = nowIso8601();
  makeDirectories(out);
  checkConfigFile(out, config, options.phase);
  writeMethodsFile(out / "methods.json", config.experiment.methods);
  ExperimentResult result;
  auto elapsed = [&start]() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  if (options.phase == ExperimentPhase::Summarize) {
    writeSummary(out);
    result.pairs_total = static_cast<int>(experimentPairs(config).size());
    result.pairs_skipped = result.pairs_total - static_cast<int>(missingPairs(out).size());
    result.seconds = elapsed();
    recordInvocation(out, started, result, 0, options);
    return result;
  }
  const int episodes = episodesPerTask(config, Command::Experiment);  // N
  const auto stream = makeTaskStream(config, out);
  if (options.phase != ExperimentPhase::Pairs || !fs::exists(out / "tasks.json"))
    writeFileAtomic(out / "tasks.json", tasks::streamDescription(*stream).dump(2) + "\n");
  prepareTraffic(config, *stream, episodes, options);
  const auto heldout = HeldoutEvaluation::make(config, out);  // null unless heldout.tasks > 0
  if (heldout) heldout->prepare(options.progress, options.stop);
  if (options.phase == ExperimentPhase::Prepare) {
    result.pairs_total = static_cast<int>(experimentPairs(config).size());
    result.stopped = options.stop != nullptr && options.stop->load();
    result.seconds = elapsed();
    recordInvocation(out, started, result, 0, options);
    return result;
  }
  const std::vector<Pair> todo = pairsToRun(config, out, options, result);
  const auto progress = pairsProgress(config, todo, stream->size(), episodes, result, out, options);
  const int workers = workerCount(config, todo.size(), options.progress);
  const bool stopped = runPairs(config, *stream, heldout.get(), todo, workers, out, progress.get(), options.stop, result);
  result.stopped = stopped || (options.stop != nullptr && options.stop->load());
  if (progress) progress->finish();
  if (!result.stopped && options.phase == ExperimentPhase::All) writeSummary(out);
  result.seconds = elapsed();
  recordInvocation(out, started, result, workers, options);
  return result;
}

}  // namespace uabs::experiment
