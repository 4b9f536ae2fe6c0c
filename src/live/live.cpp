// `uabs live`: the live loop (live.hpp). One continuous simulation, cut into windows that
// the learner thread (live_learner.hpp) turns into tasks.
#include "uabs/live/live.hpp"

#include <chrono>
#include <spdlog/spdlog.h>

#include "learner_set.hpp"
#include "live_learner.hpp"
#include "live_lines.hpp"
#include "live_settings.hpp"
#include "locked_traffic.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/runner/live_view_observer.hpp"
#include "uabs/runner/pacer.hpp"
#include "uabs/runner/run_logs.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/service/checkpoint.hpp"
#include "uabs/service/state_lock.hpp"
#include "uabs/traffic/sumo_task_stream.hpp"
#include "uabs/traffic/sumo_traffic.hpp"
#include "uabs/traffic/window_recorder.hpp"
#include "window_cut.hpp"
#include "window_flyer.hpp"
#include "window_stats.hpp"

namespace uabs::live {

namespace fs = std::filesystem;
using config::Json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::uint64_t kLiveEpisodeStream = 0x11FE;
constexpr double kConnectWaitS = 2.0;  ///< connect: how long a refused server is tried by default

/// The live episode's seeds of window w: packets and LoS draws, and the actor's samples.
env::EpisodeSeeds liveSeeds(std::uint64_t seed, int w, std::uint64_t sumo_seed) {
  const std::uint64_t base = deriveSeed(deriveSeed(seed, kLiveEpisodeStream), static_cast<std::uint64_t>(w));
  return {deriveSeed(base, 1), sumo_seed, deriveSeed(base, 2)};
}

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// <state>/live: its two logs of the loop (and methods.json).
struct RunFiles {
  fs::path logs;
  JsonlWriter run;
  JsonlWriter windows;
};

RunFiles openRunFiles(const fs::path& state, const runner::LiveConfig& live) {
  RunFiles f;
  f.logs = state / "live";
  makeDirectories(f.logs);
  f.run = JsonlWriter(f.logs / "run.jsonl");
  f.windows = JsonlWriter(f.logs / "windows.jsonl");
  runner::writeMethodsFile(f.logs / "methods.json", liveMethods(live));
  return f;
}

/// The learners as the last committed window left them, the windows flown but not
/// learned, and where the stream resumes.
struct Learners {
  std::unique_ptr<env::StateEncoder> encoder;
  std::unique_ptr<WindowMethods> methods;  ///< one UABS's, or a fleet's (fleet.size > 1)
  int learned = 0;        ///< windows in the checkpoint
  int last_learned = -1;  ///< the checkpoint's last window
  std::vector<WindowTask> pending;
  ResumePoint resume;
};

/// The windows live/tasks.jsonl records as learned (a skipped window has no learner state).
int learnedInLog(const fs::path& state) {
  int unparsable = 0, n = 0;
  for (const auto& j : readJsonLines(state / "live" / "tasks.jsonl", unparsable))
    if (j.contains("window") && !j.value("skipped", false)) ++n;
  return n;
}

Learners restoreLearners(const LiveSettings& s, const fs::path& state) {
  Learners l;
  const auto checkpoint = service::currentCheckpoint(state);
  // Learned windows without their learner state (checkpoint.json removed, e.g. to save
  // disk): going on would start the learners over under the same stream name.
  if (const int learned = checkpoint ? 0 : learnedInLog(state); learned > 0)
    throw ConfigError((state / "checkpoint.json").string(), "",
                      "missing, but live/tasks.jsonl records " + std::to_string(learned) +
                          " learned windows: the learners' state is gone, and going on would start them "
                          "over; begin a new state folder");
  service::restoreStore(state, checkpoint);
  l.encoder = runner::makeConfiguredEncoder(s.config);
  l.methods = s.config.fleet.size > 1 ? fleetMethods(s.config, s.seed, *l.encoder, state / "store")
                                      : oneUabsMethods(s.config, s.seed, *l.encoder, state / "store");
  if (checkpoint) service::loadCheckpoint(*checkpoint, l.methods->state());
  l.learned = checkpoint ? checkpoint->tasks_done : 0;
  l.last_learned = checkpoint ? checkpoint->last_seq : -1;
  l.pending = pendingWindows(state / "windows", l.last_learned);
  l.resume = resumePoint(state, l.last_learned, l.pending);
  return l;
}

/// The simulation: the injected one, else SUMO as the options ask (launch mode
/// fast-forwards a restarted stream to where it stopped: `warmup_s`).
std::unique_ptr<traffic::LiveTraffic> makeSource(const LiveSettings& s, const LiveOptions& o, double warmup_s) {
  if (o.traffic) return o.traffic(warmup_s);
  traffic::SumoTrafficConfig t = liveTraffic(s, o, warmup_s);
  // Joining a server: a refused connection is tried again for 2 s (a server started with
  // uabs listens within that), longer only when asked to; a closed port fails fast.
  if (s.connect) t.sumo.connect_timeout_s = o.connect_timeout_s.value_or(kConnectWaitS);
  if (!s.connect && o.connect_timeout_s) t.sumo.connect_timeout_s = *o.connect_timeout_s;
  if (o.step_timeout_s) t.sumo.step_timeout_s = *o.step_timeout_s;
  if (o.rank && o.rank->mode == "serial") {  // K simulations over TraCI in one process: one call at a time
    std::lock_guard lock(simulationMutex());
    return std::make_unique<LockedTraffic>(std::make_unique<traffic::SumoTraffic>(std::move(t)));
  }
  return std::make_unique<traffic::SumoTraffic>(std::move(t));
}

/// A failure's kind: SUMO's error, or a TraCI connection that ended (closed, cut for the
/// server's silence or for its bytes).
Failure failureKind(const SimulationError& e) {
  const auto* traci = dynamic_cast<const traffic::TraciError*>(&e);
  if (traci == nullptr) return Failure::Simulation;
  switch (traci->fault()) {
    case traffic::TraciFault::Protocol: return Failure::Protocol;
    case traffic::TraciFault::NoAnswer: return Failure::NoAnswer;
    case traffic::TraciFault::Lost: return Failure::Closed;
  }
  return Failure::Closed;
}

/// The loop over windows once the simulation runs: fly a window, log it, hand it to the
/// learner, until an ending.
class LiveLoop {
 public:
  LiveLoop(const LiveOptions& o, const LiveSettings& s, RunFiles& files, Learners& l, traffic::LiveTraffic& source,
           const traffic::LiveFacts& facts, std::optional<double> end_time);
  LiveResult run();

 private:
  std::optional<Ending> beforeWindow();
  Flight fly(int w);
  void step(WindowFlyer& flyer, CutState& state, WindowStats& stats);
  void readAfterStep(CutState& state, const WindowFlyer& flyer);
  WindowTask windowTask(int w, const env::TaskParams& p, const env::EpisodeSeeds& seeds, double sim_begin) const;
  void commit(Flight& f);
  LiveResult end(const Ending& ending);

  const LiveOptions& o_;
  const LiveSettings& s_;
  const runner::LiveConfig& live_;
  RunFiles& files_;
  Learners& l_;
  traffic::LiveTraffic& source_;
  const traffic::LiveFacts facts_;
  const Area area_;
  env::TaskParams params_;
  std::unique_ptr<DeployedPolicy> deployed_;  ///< what flies the next window
  int version_;
  std::atomic<bool> never_{false};
  std::unique_ptr<LiveLearner> learner_;
  traffic::WindowRecorder recorder_;
  std::unique_ptr<runner::StepLog> steps_;
  runner::LiveViewObserver view_;
  runner::FleetLiveViewObserver fleet_view_;
  std::vector<Vec2> positions_;  ///< where UABS 0..U-1 are
  double elapsed_;
  const std::optional<double> end_time_;
  Clock::time_point run_start_;
  std::optional<runner::Pacer> pacer_;
  long long paced_steps_ = 0;
  WindowStats run_stats_;  ///< every step of this run: latency over the whole run
  int reloads_seen_;
  LiveResult result_;
};

Area operatingArea(const traffic::LiveTraffic& source, const runner::LiveConfig& live) {
  return traffic::centredArea(source.area(), live.area_size);
}

/// Where UABS 0..U-1 begin the run: where the resumed stream left them, else UABS 0 at the
/// area's centre (or where it was, when only it is known) and the others as fleet.starts
/// says or drawn.
std::vector<Vec2> startPositions(const ResumePoint& resume, const Area& area, const LiveSettings& s) {
  const auto& p = resume.positions;
  const Vec2 first = !p.empty() && area.contains(p.front()) ? p.front()
                                                            : Vec2(0.5 * (area.x_min + area.x_max), 0.5 * (area.y_min + area.y_max));
  return fleetPositions(s.config.fleet, area, first, p, s.seed);
}

LiveLoop::LiveLoop(const LiveOptions& o, const LiveSettings& s, RunFiles& files, Learners& l,
                   traffic::LiveTraffic& source, const traffic::LiveFacts& facts, std::optional<double> end_time)
    : o_(o), s_(s), live_(s.config.live), files_(files), l_(l), source_(source), facts_(facts),
      area_(operatingArea(source, s.config.live)), params_(runner::taskParams(s.config, runner::Command::Live)),
      version_(l.learned),
      recorder_(source, area_), positions_(startPositions(l.resume, area_, s)), elapsed_(l.resume.elapsed_s),
      end_time_(end_time), reloads_seen_(source.reloads()) {
  params_.area = area_;
  // The deployed policy at the start, then the learner thread.
  deployed_ = l.methods->loadedPolicy();
  LearnerContext lc{&s.config, l.methods.get(), params_, o.state, files.logs, l.learned, l.last_learned,
                    o.stop != nullptr ? o.stop : &never_, o.exchange};
  learner_ = std::make_unique<LiveLearner>(lc);
  for (auto& w : l.pending) {
    w.restored = true;
    learner_->push(std::move(w));
  }
  l.pending.clear();
  if (s.config.log.steps)
    steps_ = std::make_unique<runner::StepLog>(files.logs / "steps.jsonl", runner::LineContext{live_.deployed, s.seed, ""});
  run_start_ = Clock::now();
  if (o.realtime > 0 && !o.gui) {
    pacer_.emplace(o.realtime, params_.step_s);
    pacer_->start(run_start_);
  }
}

LiveResult LiveLoop::run() {
  for (int flown = 0, w = l_.resume.next_window;; ++flown, ++w) {
    if (live_.windows > 0 && flown >= live_.windows)
      return end({"windows", "flew live.windows = " + std::to_string(live_.windows) + " windows", true});
    if (auto ending = beforeWindow()) return end(*ending);
    Flight f = fly(w);
    // Stopped before its first step, the window flew nothing: it is not recorded, so its
    // index (and the seeds derived from it) stays for the restart, which flies on as if
    // no stop had come between the windows.
    if (f.steps == 0 && f.cut.name == "stopped") return end(*f.cut.ending);
    commit(f);
    if (f.cut.ending) return end(*f.cut.ending);
  }
}

/// A failed learner ends the run; else the policy handed over since the last window flies.
std::optional<Ending> LiveLoop::beforeWindow() {
  if (const auto f = learner_->failure()) return Ending{"learner_failed", *f, false};
  if (auto policy = learner_->handover(version_)) deployed_ = std::move(policy);
  return std::nullopt;
}

/// One window's flight: the deployed policy steps the recorder until the window's cut.
Flight LiveLoop::fly(int w) {
  env::TaskParams p = params_;
  p.setFleetStarts(positions_);  // where the UABS are now
  const auto seeds = liveSeeds(s_.seed, w, facts_.seed);
  runner::ObserverList observers;  // one UABS's
  runner::FleetObserverList fleet_observers;
  if (steps_) {
    steps_->beginTask(WindowTask::identity(w, w));  // what a step line names: the window
    observers.add(steps_.get());
    fleet_observers.add(steps_.get());
  }
  if (o_.gui) {
    observers.add(&view_);
    fleet_observers.add(&fleet_view_);
  }
  Flight f;
  f.task = windowTask(w, p, seeds, source_.simulationTime());
  const auto window_start = Clock::now();
  const FlyerObservers to{observers.empty() ? nullptr : &observers,
                          fleet_observers.empty() ? nullptr : &fleet_observers};
  const auto stepper = deployed_->flyer(p, recorder_, *l_.encoder, seeds, to);
  const CutRules rules{live_.min_window_steps, live_.abrupt_factor, live_.abrupt_min_users};
  CutState state;
  state.connect = s_.connect;
  state.step_s = params_.step_s;
  state.end_s = end_time_;
  state.filling = result_.windows_flown == 0 && recorder_.vehicles().empty();
  for (;;) {
    state.done = stepper->done();
    state.stop = o_.stop != nullptr && o_.stop->load();
    if (auto cut = windowCut(state, rules, f.stats)) {
      f.cut = std::move(*cut);
      break;
    }
    step(*stepper, state, f.stats);
  }
  run_stats_.add(f.stats);
  f.steps = stepper->steps();
  positions_ = stepper->finish(f);
  f.task.cut = f.cut.name;
  f.task.live_packets = f.packets;
  f.task.sim_end_s = source_.simulationTime();
  f.task.elapsed_end_s = elapsed_;
  f.learnable = f.steps >= live_.min_window_steps;
  f.wall_s = since(window_start);
  return f;
}

/// One live step: its latency and ground users, its pacing, then what the cut reads.
void LiveLoop::step(WindowFlyer& stepper, CutState& state, WindowStats& stats) {
  state.stepped = true;
  const auto t0 = Clock::now();
  try {
    stepper.step();
  } catch (const SimulationError& e) {
    state.failure = e.what();
    state.failure_kind = failureKind(e);
    return;
  }
  stats.step(since(t0), static_cast<int>(recorder_.vehicles().size()));
  elapsed_ += params_.step_s;
  if (pacer_)
    if (const auto late = pacer_->wait(++paced_steps_)) stats.late(*late);
  readAfterStep(state, stepper);
}

void LiveLoop::readAfterStep(CutState& state, const WindowFlyer& stepper) {
  state.reloaded = source_.reloads() != reloads_seen_;
  reloads_seen_ = source_.reloads();
  state.steps = stepper.steps();
  state.sim_time_s = source_.simulationTime();
  state.expected_vehicles = source_.expectedVehicles();
}

/// A window's facts known when it begins.
WindowTask LiveLoop::windowTask(int w, const env::TaskParams& p, const env::EpisodeSeeds& seeds, double sim_begin) const {
  WindowTask task;
  task.window = w;
  task.start = Vec2(p.uabs.start[0], p.uabs.start[1]);
  for (std::size_t u = 1; u < positions_.size(); ++u) task.others.push_back(positions_[u]);
  task.seeds = seeds;
  task.policy_version = version_;
  task.sim_begin_s = sim_begin;
  task.sumo_seed = facts_.seed;
  return task;
}

/// The window's line; a learnable window's trace saved and queued; progress.
void LiveLoop::commit(Flight& f) {
  Json line = windowLine(f, live_, facts_.warmup_s);
  if (f.learnable) {
    f.task.trace = std::make_shared<const traffic::Trace>(recorder_.takeTrace(facts_.trace_key, f.task.sumo_seed));
    saveWindow(o_.state / "windows", f.task);
  }
  line["lag"] = lagJson(*learner_, f);
  const bool shared = o_.exchange != nullptr;  // over ranks: the line waits for the window's round
  if (!shared) files_.windows.write(line);
  if (f.learnable) result_.windows_skipped += learner_->push(f.task);  // a copy: the progress line reads it
  if (live_.synchronous && f.cut.name != "stopped") learner_->waitIdle();
  if (shared) {
    if (auto x = learner_->takeExchange(f.task.window)) line["exchange"] = std::move(*x);
    files_.windows.write(line);
  }
  ++result_.windows_flown;
  if (o_.progress != nullptr) progressLine(*o_.progress, f, live_.deployed, *learner_);
}

/// The run's end: the simulation closed, the learner finished (drained or abandoned).
LiveResult LiveLoop::end(const Ending& ending) {
  RunTotals totals;
  totals.loop_s = since(run_start_);
  source_.close();  // connect mode: the other clients go on without us
  learner_->finish(ending.drain);
  result_.windows_learned = learner_->learnedThisRun();
  result_.windows_skipped = learner_->skipped();
  result_.learned_total = learner_->learned();
  result_.end = ending.cause;
  totals.simulated_s = elapsed_ - l_.resume.elapsed_s;
  totals.wall_s = since(run_start_);
  totals.steps = &run_stats_;
  totals.learner_failure = learner_->failure();
  files_.run.write(endLine(ending, result_, totals));
  if (ending.cause == "sumo_failed" || ending.cause == "peer_protocol_error" || ending.cause == "learner_failed")
    spdlog::error("live: {}", ending.message);
  else if (ending.cause == "server_closed")
    spdlog::info("live: {}", ending.message);
  return result_;
}

/// Launch with other TraCI clients: the server goes on with them once uabs has closed its
/// connection, and uabs exits when it ends; a stop (before or meanwhile) ends it.
void awaitOtherClients(traffic::LiveTraffic& source, const LiveOptions& o) {
  auto* sumo = dynamic_cast<traffic::SumoTraffic*>(&source);
  if (sumo == nullptr || sumo->serverLeftRunning() == 0) return;
  auto stopped = [&o] { return o.stop != nullptr && o.stop->load(); };
  if (!stopped())
    spdlog::info("live: the sumo server (pid {}) goes on with its other TraCI clients; uabs exits when it ends "
                 "(SIGINT / SIGTERM: end it now)",
                 sumo->serverLeftRunning());
  if (!sumo->awaitServer(stopped)) spdlog::info("live: stopped: the sumo server was ended");
}

}  // namespace

LiveResult runLive(const LiveOptions& o) {
  const service::StateLock lock(o.state);  // first: live.json is read and written under it
  const LiveSettings s = resolveLiveSettings(o);
  if (o.exchange != nullptr && !s.config.live.synchronous)
    throw ConfigError("uabs live over " + std::to_string(o.rank ? o.rank->ranks : 0) + " ranks", "live.synchronous",
                      "must be true (--set live.synchronous=true): the ranks share theta^0 at every window boundary, "
                      "so each rank's learner must finish its window before the next one flies");
  RunFiles files = openRunFiles(o.state, s.config.live);
  Learners l = restoreLearners(s, o.state);
  const auto source = makeSource(s, o, s.config.live.warmup_s + l.resume.elapsed_s);
  Json start = startLine(s, l.learned, l.last_learned, l.resume, l.pending.size());
  auto failed = [&](const std::string& message, const std::string& cause) {
    start["error"] = message;
    files.run.write(start);
    files.run.write(startFailedLine(message, cause));
    spdlog::error("live: {}", message);
    LiveResult result;
    result.end = cause;
    result.learned_total = l.learned;
    return result;
  };
  std::optional<double> end_time;
  try {
    source->reset(0);
    end_time = source->endTime();  // asks the simulation: a failure is the start's
  } catch (const SimulationError& e) {
    return failed(e.what(), failureKind(e) == Failure::Protocol ? "peer_protocol_error" : "sumo_failed");
  }
  const traffic::LiveFacts facts = source->facts();
  start["sumo"] = simulationJson(facts, source->describe(), source->simulationTime());
  start["area"] = areaJson(operatingArea(*source, s.config.live));
  start["backend"] = facts.backend;
  try {
    recordLiveSettings(o.state, s, start["area"]);
  } catch (const ConfigError& e) {
    return failed(e.what(), "other_scenario");
  }
  files.run.write(start);
  LiveLoop loop(o, s, files, l, *source, facts, end_time);
  const LiveResult result = loop.run();
  awaitOtherClients(*source, o);
  return result;
}

}  // namespace uabs::live
