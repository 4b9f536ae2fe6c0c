#include "uabs/service/serve.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <ostream>
#include <set>
#include <thread>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/utf8.hpp"
#include "uabs/service/checkpoint.hpp"
#include "serve_learner.hpp"
#include "uabs/service/crash_guard.hpp"
#include "uabs/tasks/task_notes.hpp"
#include "uabs/service/journal.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/runner/run_logs.hpp"
#include "uabs/service/spool.hpp"
#include "uabs/service/spool_guard.hpp"
#include "uabs/service/state_lock.hpp"
#include "uabs/tasks/task_kinds.hpp"

namespace uabs::service {

using namespace uabs::runner;  // the runner layer (one namespace down)

namespace fs = std::filesystem;
using config::Json;
using Clock = std::chrono::steady_clock;

namespace {

/// episodes_to_90pct: the first episode reaching 90 % of the task's best packets.
int episodesToFraction(const std::vector<double>& packets, double fraction) {
  double best = 0.0;
  for (double p : packets) best = std::max(best, p);
  for (std::size_t n = 0; n < packets.size(); ++n)
    if (packets[n] >= fraction * best) return static_cast<int>(n);
  return static_cast<int>(packets.size());
}

enum class Phase { Prepare, Run, Commit };

/// The service's scenario settings as SUMO file tasks and the generator start from them:
/// recorded traffic goes to the state's trace folder unless the operator named one.
tasks::ScenarioConfig taskScenario(tasks::ScenarioConfig s, const fs::path& state) {
  if (s.sumo && s.sumo->traffic.mode == traffic::TrafficMode::Replay && s.sumo->traffic.trace_dir.empty())
    s.sumo->traffic.trace_dir = (state / "traces").string();
  return s;
}

/// G of a task for the logs: null when the task does not fix it (penetration rate).
Json groundUsersJson(const tasks::TaskInstance& t) { return t.ground_users ? Json(*t.ground_users) : Json(); }

class Service {
 public:
  explicit Service(const ServeOptions& o)
      : o_(o),
        state_(fs::absolute(o.state)),
        spool_(fs::absolute(o.spool.empty() ? o.state / "spool" : o.spool)),
        lock_(state_),
        log_(state_),
        settings_(resolveSettings(o)),
        task_params_(taskParams(settings_.config, Command::Serve)),
        task_scenario_(taskScenario(settings_.config.scenario, state_)),
        journal_(state_ / "journal.jsonl"),
        kinds_(tasks::TaskKinds::standard()),
        learner_(settings_, o_, state_) {
    for (const char* d : {"logs", "tasks", "failed", "work", "checkpoints", "store"}) makeDirectories(state_ / d);
    makeDirectories(spool_);
    if (!serviceSettings(state_)) writeFileAtomic(state_ / "service.json", settings_.json().dump(2) + "\n");
    if (!settings_.scenario.empty() && settings_.generate != 0) {
      generator_ = tasks::makeScenarioGenerator(task_params_, &task_scenario_, settings_.scenario,
                                                settings_.generate, settings_.seed, state_ / "work" / "generator", o.gui,
                                                o.realtime);
    } else if (settings_.generate != 0) {
      ExperimentConfig c = settings_.config;
      c.experiment.tasks = settings_.generate > 0 ? static_cast<int>(std::min<long long>(settings_.generate, 1000000))
                                                  : 1000000;
      generator_ = makeTaskStream(c, state_ / "work");
    }
  }

  ServeResult run() {
    journal_.note({{"event", "service"},
                   {"action", "start"},
                   {"pid", ::getpid()},
                   {"method", settings_.method},
                   {"spool", spool_.string()}});
    recover();
    spdlog::info("serve: state {} spool {} method {}{} N={} | {} done, {} failed so far, checkpoint v{}", state_.string(),
                 spool_.string(), settings_.method, fleetNote(), episodesPerTask(settings_.config, Command::Serve),
                 journal_.doneCount(), journal_.failedCount(), ckpt_.version);
    tasks_log_ = JsonlWriter(state_ / "logs" / "tasks.jsonl");
    const auto started = Clock::now();
    bool idle_logged = false;
    while (!stopRequested()) {
      if (o_.max_tasks > 0 && result_.done + result_.failed >= o_.max_tasks) break;
      queueSpoolFiles();
      std::optional<int> next = nextPending();
      if (!next && generator_ && generatorLeft()) next = queueGeneratorTask();
      if (!next) {
        if (o_.exit_when_idle && !spoolSettling()) break;  // else wait for it
        if (!idle_logged) spdlog::info("serve: idle, waiting for task files in {}", spool_.string());
        idle_logged = true;
        std::this_thread::sleep_for(std::chrono::duration<double>(o_.poll_s));
        continue;
      }
      idle_logged = false;
      runTask(*next);
    }
    result_.stopped = stopRequested();
    result_.tasks_done_total = journal_.doneCount();
    const double minutes = std::chrono::duration<double>(Clock::now() - started).count() / 60.0;
    journal_.note({{"event", "service"},
                   {"action", "stop"},
                   {"pid", ::getpid()},
                   {"reason", result_.stopped ? "signal" : "idle or limit"},
                   {"done", result_.done},
                   {"failed", result_.failed}});
    spdlog::info("serve: stopping ({}); this run: {} done, {} failed, {} retried ({:.1f} tasks/min); checkpoint v{} "
                 "has {} tasks",
                 result_.stopped ? "signal" : "idle or limit", result_.done, result_.failed, result_.retried,
                 minutes > 0 ? (result_.done + result_.failed) / minutes : 0.0, ckpt_.version, ckpt_.tasks_done);
    return result_;
  }

 private:
  bool stopRequested() const { return o_.stop != nullptr && o_.stop->load(); }
  bool spoolSettling() const {
    bool settling = false;
    scanSpool(spool_, o_.settle_s, &settling);
    return settling;
  }

  // ---- start-up -------------------------------------------------------------------------
  void recover() {
    removeStaleTemporaries(state_);
    const auto current = currentCheckpoint(state_);
    if (current) {
      ckpt_ = *current;
      // The checkpoint is the commit point of a task: finish its journal transition.
      if (ckpt_.last_seq >= 0) {
        const TaskRecord* r = journal_.find(ckpt_.last_seq);
        if (r != nullptr && r->status != TaskStatus::Done) {
          spdlog::info("serve: task {} completed before the last stop (attempt {}), recording it", ckpt_.last_seq,
                       ckpt_.last_attempt);
          journal_.done(ckpt_.last_seq, ckpt_.last_attempt, ckpt_.tasks_done - 1, {{"recovered", true}});
        }
      }
      if (journal_.doneCount() != ckpt_.tasks_done)
        throw Error(state_.string() + ": journal has " + std::to_string(journal_.doneCount()) +
                    " done tasks but the checkpoint " + std::to_string(ckpt_.tasks_done));
    }
    for (const auto& [seq, r] : journal_.tasks()) {
      if (r.status == TaskStatus::Running) {
        spdlog::warn("serve: attempt {} of task {} ({}) was interrupted (the service ended during it)", r.attempt, seq,
                     r.name);
        journal_.aborted(seq, "interrupted: the service ended during this attempt (crash, kill or power loss)", "crash");
      }
    }
    result_.failed += failCrashLoops(journal_, state_, spool_, o_.retries, &log_);
    // A failure whose reason was written but not journaled (stopped in between): finish it.
    for (const auto& [seq, r] : journal_.tasks()) {
      const fs::path reason = state_ / "failed" / (seqName(seq, r.name) + ".reason.json");
      if (r.status == TaskStatus::Done || r.status == TaskStatus::Failed || !fs::exists(reason)) continue;
      if (!r.file.empty() && entryExists(r.file)) moveFile(r.file, state_ / "failed" / seqName(seq, r.name));
      journal_.failed(seq, config::loadJsonFile(reason.string()));
    }
    // Files of finished tasks still in the spool (stopped between the journal line and the move).
    for (const auto& [seq, r] : journal_.tasks()) {
      if (r.file.empty() || !entryExists(r.file)) continue;
      if (r.status == TaskStatus::Done) moveFile(r.file, state_ / "tasks" / seqName(seq, r.name));
      if (r.status == TaskStatus::Failed) moveFile(r.file, state_ / "failed" / seqName(seq, r.name));
    }
    // A file taken but not yet journaled (stopped between the rename and the journal
    // line): only the next sequence number can be one. Other unjournaled taken names are
    // a user's files (dot files are never task files): left alone, the numbers go on.
    const int next_seq = journal_.nextSeq();
    for (const auto& e : fs::directory_iterator(spool_)) {
      const auto t = parseTakenName(e.path().filename().string());
      if (!t) continue;
      const TaskRecord* known = journal_.find(t->seq);
      if (known != nullptr && known->file == e.path().string()) continue;
      if (known == nullptr && t->seq == next_seq) {
        journal_.reserveSeq(t->seq);
        queueFile(t->seq, t->name, e.path());
      } else {
        spdlog::warn("serve: {} in the spool was not taken by this service (not in the journal): ignored",
                     escapedName(e.path().filename().string()));
      }
    }
    learner_.rebuild();
    if (!current) {
      ckpt_ = CheckpointInfo{};
      writeCheckpoint(state_, learner_.method(), ckpt_);
    }
    pruneCheckpoints(state_, ckpt_.version);
  }

  /// ", a fleet of U UABS (learning)" for the start line; nothing for one UABS.
  std::string fleetNote() const {
    const auto& f = settings_.config.fleet;
    return f.size > 1 ? ", a fleet of " + std::to_string(f.size) + " UABS (" + config::enumName(f.learning) + ")" : "";
  }

  // ---- queue ----------------------------------------------------------------------------
  void queueFile(int seq, const std::string& name, const fs::path& taken, const config::Json& note = {}) {
    TaskRecord r;
    r.note = note;
    r.seq = seq;
    r.source = "spool";
    r.name = name;
    r.file = taken.string();
    r.kind = kinds_.kindOfFile(name).value_or("unknown");
    journal_.queued(r);
    spdlog::info("serve: queued task {} from {} (kind {})", seq, name, r.kind);
  }

  void queueSpoolFiles() {
    for (const auto& f : scanSpool(spool_, o_.settle_s)) {
      if (!kinds_.kindOfFile(f.name) && tasks::TaskKinds::isScenarioData(f.name)) {
        if (ignored_.insert(f.name).second)
          spdlog::info("serve: {} is scenario data, not a task file: left in the spool", f.name);
        continue;
      }
      const int seq = journal_.nextSeq();
      config::Json note;
      const std::string name = storedSpoolName(f.name, &note);  // valid UTF-8, fits NAME_MAX
      const fs::path taken = spool_ / takenName(seq, name);
      std::error_code ec;
      fs::rename(f.path, taken, ec);
      if (ec) {  // gone meanwhile, or cannot be renamed
        if (ec != std::errc::no_such_file_or_directory && ignored_.insert(f.name).second)
          spdlog::error("serve: cannot take {}: {}", escapedName(f.name), ec.message());
        continue;
      }
      syncPath(spool_);
      journal_.reserveSeq(seq);
      if (note.is_object()) spdlog::warn("serve: {} is kept as {}", escapedName(f.name), name);
      queueFile(seq, name, taken, note);
    }
  }

  std::optional<int> nextPending() const {
    for (const auto& [seq, r] : journal_.tasks())
      if (r.status == TaskStatus::Queued) return seq;
    return std::nullopt;
  }

  bool generatorLeft() const {
    return settings_.generate < 0 || journal_.generatorCount() < std::min<long long>(settings_.generate, generator_->size());
  }

  int queueGeneratorTask() {
    TaskRecord r;
    r.seq = journal_.nextSeq();
    r.source = "generator";
    r.generator_index = journal_.generatorCount();
    r.name = "generator-" + std::to_string(r.generator_index);
    r.kind = settings_.scenario.empty() ? settings_.config.scenario.kind : std::string("sumo");
    journal_.queued(r);
    return r.seq;
  }

  // ---- one task -------------------------------------------------------------------------
  tasks::TaskInstance loadTask(const TaskRecord& r) {
    if (r.source == "generator") {
      tasks::TaskInstance t = generator_->task(r.generator_index);
      t.details["generator_index"] = r.generator_index;
      return t;
    }
    tasks::TaskFileContext c;
    c.task = &task_params_;
    c.scenario = &task_scenario_;
    c.file = r.file;
    c.name = r.name;
    c.folder = spool_;
    c.work = state_ / "work" / seqName(r.seq, "").substr(0, 6);
    c.seq = r.seq;
    c.progress = o_.progress;
    c.stop = o_.stop;
    c.gui = o_.gui;
    c.realtime = o_.realtime;
    std::error_code ec;
    fs::remove_all(c.work, ec);
    requireRegularTaskFile(r.file, r.name);
    if (!fs::exists(r.file)) throw ConfigError(r.name, "", "the task file is gone from the spool (" + r.file + ")");
    return kinds_.load(c);
  }

  /// A task stopped by a signal: journaled as aborted, it runs again from its start.
  void journalStopped(int seq, const std::string& label, const ServedTask& outcome) {
    if (outcome.packets().empty()) {
      journal_.aborted(seq, "stopped by a signal before the first episode", "signal");
      return;
    }
    journal_.aborted(seq, "stopped by a signal after episode " + std::to_string(outcome.packets().size()) +
                              "; the task runs again from its start",
                     "signal");
    spdlog::warn("serve: {} stopped after {} of {} episodes; it runs again on restart", label, outcome.packets().size(),
                 episodesPerTask(settings_.config, Command::Serve));
  }

  /// A finished task: its initialisation and tasks.jsonl line, the checkpoint (the commit
  /// point), the journal line, its file moved to tasks/.
  void commitTask(const TaskRecord& rec, int index, const std::string& attempt, const tasks::TaskInstance& task,
                  const LineContext& context, const ServedTask& outcome, double wall, const std::string& label) {
    const int seq = rec.seq;
    const std::vector<double>& packets = outcome.packets();  // a fleet's: the sums over its UABS
    outcome.saveInitialisations(settings_.config.log, state_, index);
    Json line = outcome.line(context, task);
    line["seq"] = seq;
    line["source"] = rec.source;
    line["file"] = rec.source == "spool" ? (spool_ / rec.name).string() : std::string();
    line["G"] = groundUsersJson(task);
    line["uabs_start"] = task.params.uabs.start;
    line["first_episode_packets"] = packets.empty() ? 0.0 : packets.front();
    line["episodes_to_90pct"] = episodesToFraction(packets, 0.9);
    line["wall_seconds"] = round3(wall);
    tasks_log_.write(line);
    tasks_log_.sync();

    ckpt_ = commitCheckpoint(state_, learner_.method(), ckpt_.version + 1, index + 1, seq, attempt);
    const int best = outcome.bestEpisode();
    journal_.done(seq, attempt, index,
                  {{"mean_packets", round3(outcome.meanPackets())},
                   {"best_episode", best},
                   {"wall_seconds", round3(wall)},
                   {"checkpoint", ckpt_.version}});
    if (!rec.file.empty() && fs::exists(rec.file)) moveFile(rec.file, state_ / "tasks" / seqName(seq, rec.name));
    ++result_.done;
    spdlog::info("serve: {} done: mean packets {:.1f}, best episode {} ({:.0f}), {:.1f} s; checkpoint v{}", label,
                 outcome.meanPackets(), best, packets.empty() ? 0.0 : packets[static_cast<std::size_t>(best)], wall,
                 ckpt_.version);
  }

  void runTask(int seq) {
    const TaskRecord rec = *journal_.find(seq);
    const int index = journal_.doneCount();
    const std::string attempt = journal_.started(seq, index);
    abortIfTestCrashTask(rec.name);
    const auto t0 = Clock::now();
    Phase phase = Phase::Prepare;
    try {
      tasks::TaskInstance task = loadTask(rec);
      task.index = index;
      if (task.id.empty()) task.id = rec.name;
      phase = Phase::Run;
      const LineContext context{settings_.method, settings_.seed, attempt};
      const std::string label = "task " + std::to_string(index) + " (" + rec.name + ", attempt " + attempt + ")";
      spdlog::info("serve: {} starts: {} G={} from {}", label, task.id, groundUsersJson(task).dump(), rec.source);
      const ServedTask outcome = learner_.run(task, context, label);
      if (outcome.aborted()) {
        journalStopped(seq, label, outcome);
        return;
      }
      phase = Phase::Commit;
      const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
      commitTask(rec, index, attempt, task, context, outcome, wall, label);
    } catch (const ConfigError& e) {
      if (phase == Phase::Commit) throw;
      failTask(seq, reasonOf(rec, "config", e.what(), e.key()));
    } catch (const SimulationError& e) {
      if (phase == Phase::Commit) throw;
      const TaskRecord* r = journal_.find(seq);
      if (r->simulation_failures < o_.retries) {
        journal_.aborted(seq, std::string("simulation failed, will retry: ") + e.what(), "simulation");
        spdlog::warn("serve: task {} ({}): simulation failed ({}); retrying with a fresh simulation", seq, rec.name,
                     e.what());
        ++result_.retried;
        learner_.rebuild();
      } else {
        failTask(seq, reasonOf(rec, "simulation", e.what(), ""));
      }
    } catch (const std::exception& e) {
      if (phase == Phase::Commit) throw;
      failTask(seq, reasonOf(rec, "error", e.what(), ""));
    }
  }

  Json reasonOf(const TaskRecord& r, const std::string& type, const std::string& message, const std::string& field) {
    Json j{{"seq", r.seq}, {"source", r.source}, {"name", r.name}};
    j["file"] = r.source == "spool" ? (spool_ / r.name).string() : std::string();
    if (r.generator_index >= 0) j["generator_index"] = r.generator_index;
    j["kind"] = r.kind;
    j["error"] = type;
    j["field"] = field;
    j["message"] = sanitizeUtf8(message);
    tasks::addTaskNotes(j, state_ / "work" / seqName(r.seq, "").substr(0, 6));
    return j;
  }

  void failTask(int seq, Json reason) {
    const TaskRecord rec = *journal_.find(seq);
    reason["attempts"] = rec.attempts;
    reason["time"] = utcNow();
    const std::string base = seqName(seq, rec.name);
    if (!rec.file.empty()) reason["kept_as"] = (state_ / "failed" / base).string();
    writeFileAtomic(state_ / "failed" / (base + ".reason.json"), safeDump(reason, 2) + "\n");
    if (!rec.file.empty() && entryExists(rec.file)) moveFile(rec.file, state_ / "failed" / base);
    journal_.failed(seq, reason);
    ++result_.failed;
    spdlog::error("serve: task {} ({}) failed: {}", seq, rec.name, reason.value("message", ""));
    learner_.rebuild();  // whatever the attempt changed in memory is dropped
  }

  const ServeOptions& o_;
  fs::path state_;
  fs::path spool_;
  StateLock lock_;
  ServiceLog log_;  ///< <state>/logs/service.log: the lines before a crash survive it
  Settings settings_;
  env::TaskParams task_params_;          ///< what every task starts from (taskParams)
  tasks::ScenarioConfig task_scenario_;  ///< what SUMO file tasks start from (taskScenario)
  Journal journal_;
  const tasks::TaskKinds& kinds_;
  std::unique_ptr<tasks::TaskStream> generator_;
  ServeLearner learner_;  ///< one UABS's method or a fleet's (serve_learner.hpp)
  CheckpointInfo ckpt_;
  JsonlWriter tasks_log_;
  std::set<std::string> ignored_;
  ServeResult result_;
};

}  // namespace

ServeResult runService(const ServeOptions& options) {
  Service service(options);
  return service.run();
}

}  // namespace uabs::service
