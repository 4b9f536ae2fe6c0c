// `uabs live`: the live loop (live.hpp). One continuous simulation, cut into windows that
// the learner thread (live_learner.hpp) turns into tasks.
#include "uabs/live/live.hpp"

#include <algorithm>
#include <chrono>
#include <ostream>
#include <spdlog/spdlog.h>
#include <thread>

#include "learner_set.hpp"
#include "live_learner.hpp"
#include "live_settings.hpp"
#include "uabs/core/build_info.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/progress.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/runner/live_view_observer.hpp"
#include "uabs/runner/run_logs.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/service/checkpoint.hpp"
#include "uabs/service/state_lock.hpp"
#include "uabs/traffic/sumo_traffic.hpp"
#include "uabs/traffic/window_recorder.hpp"
#include "window_stats.hpp"

namespace uabs::live {

namespace fs = std::filesystem;
using config::Json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::uint64_t kLiveEpisodeStream = 0x11FE;

/// The live episode's seeds of window w: packets and LoS draws, and the actor's samples.
env::EpisodeSeeds liveSeeds(std::uint64_t seed, int w, std::uint64_t sumo_seed) {
  const std::uint64_t base = deriveSeed(deriveSeed(seed, kLiveEpisodeStream), static_cast<std::uint64_t>(w));
  return {deriveSeed(base, 1), sumo_seed, deriveSeed(base, 2)};
}

/// The end of a run: why, and whether the learner may finish what is queued.
struct Ending {
  std::string cause;    ///< windows, simulation_end, server_closed, stopped, sumo_failed, learner_failed
  std::string message;
  bool drain = true;
};

}  // namespace

LiveResult runLive(const LiveOptions& o) {
  const LiveSettings s = resolveLiveSettings(o);
  const service::StateLock lock(o.state);
  const auto& cfg = s.config;
  const auto& live = cfg.live;
  const fs::path logs = o.state / "live";
  makeDirectories(logs);
  JsonlWriter run_log(logs / "run.jsonl");
  JsonlWriter windows_log(logs / "windows.jsonl");
  service::writeMethodsFile(logs / "methods.json", liveMethods(live));

  // The learners, as the last committed window left them.
  const auto checkpoint = service::currentCheckpoint(o.state);
  service::restoreStore(o.state, checkpoint);
  const auto encoder = service::makeConfiguredEncoder(cfg);
  LearnerSet set(cfg, s.seed, encoder->dim(), o.state / "store");
  if (checkpoint) service::loadCheckpoint(*checkpoint, set);
  const int learned = checkpoint ? checkpoint->tasks_done : 0;
  const int last_learned = checkpoint ? checkpoint->last_seq : -1;
  auto pending = pendingWindows(o.state / "windows", last_learned);
  const ResumePoint resume = resumePoint(o.state, last_learned, pending);

  // The simulation: launch mode fast-forwards a restarted stream to where it stopped.
  const double warmup = live.warmup_s + resume.elapsed_s;
  const traffic::SumoTrafficConfig tc = liveTraffic(s, o, warmup);
  LiveResult result;
  Json start{{"event", "start"},
             {"time", nowIso8601()},
             {"mode", s.connect ? "connect" : "launch"},
             {"sumocfg", s.sumocfg},
             {"connect", s.connect ? Json(s.host + ":" + std::to_string(s.port)) : Json(nullptr)},
             {"seed", s.seed},
             {"resumed", {{"learned", learned}, {"last_learned_window", last_learned}, {"next_window", resume.next_window},
                          {"elapsed_s", resume.elapsed_s}, {"pending_windows", pending.size()}}}};
  traffic::SumoTraffic source(tc);
  try {
    source.reset(0);
  } catch (const SimulationError& e) {
    start["error"] = e.what();
    run_log.write(start);
    run_log.write(Json{{"event", "end"}, {"time", nowIso8601()}, {"cause", "sumo_failed"}, {"message", e.what()}});
    result.end = "sumo_failed";
    result.learned_total = learned;
    spdlog::error("live: {}", e.what());
    return result;
  }
  const Area area = traffic::centredArea(source.area(), live.area_size);
  start["sumo"] = Json{{"seed", source.sumoSeed()}, {"warmup_s", tc.sumo.warmup_s}, {"arguments", source.arguments()},
                       {"describe", source.describe()}, {"begin_s", source.simulationTime()},
                       {"port", source.port() > 0 ? Json(source.port()) : Json(nullptr)},
                       {"server_pid", source.serverPid() > 0 ? Json(source.serverPid()) : Json(nullptr)}};
  start["area"] = Json{{"x_min", area.x_min}, {"y_min", area.y_min}, {"x_max", area.x_max}, {"y_max", area.y_max}};
  run_log.write(start);

  env::TaskParams params = service::taskParams(cfg, service::Command::Live);
  params.area = area;

  // The deployed policy at the start, then the learner thread.
  auto actor = set.actor(0, set.loaded(), live.argmax);
  int version = learned;
  std::atomic<bool> never{false};
  LearnerContext lc{&cfg, &set, encoder.get(), params, o.state, logs, s.seed, learned, last_learned,
                    o.stop != nullptr ? o.stop : &never};
  LiveLearner learner(lc);
  for (auto& w : pending) learner.push(std::move(w));
  pending.clear();

  traffic::WindowRecorder recorder(source, area);
  std::unique_ptr<service::StepLog> steps;
  if (o.log_steps) steps = std::make_unique<service::StepLog>(logs / "steps.jsonl", service::LineContext{live.deployed, s.seed, ""});
  service::LiveViewObserver view;
  Vec2 position = resume.position && area.contains(*resume.position) ? *resume.position
                                                                      : Vec2(0.5 * (area.x_min + area.x_max), 0.5 * (area.y_min + area.y_max));
  double elapsed = resume.elapsed_s;
  const double end_time = source.endTime();
  const double step_s = params.step_s;
  const auto run_start = Clock::now();
  long long paced_steps = 0;
  Ending ending;
  WindowStats run_stats;  // every step of this run: latency over the whole run
  int w = resume.next_window;
  int reloads_seen = source.reloads();
  for (int flown = 0;; ++flown, ++w) {
    if (live.windows > 0 && flown >= live.windows) {
      ending = {"windows", "flew live.windows = " + std::to_string(live.windows) + " windows", true};
      break;
    }
    if (const auto f = learner.failure()) {
      ending = {"learner_failed", *f, false};
      break;
    }
    if (auto a = learner.handover(version)) actor = std::move(a);
    env::TaskParams p = params;
    p.uabs.start = {position.x(), position.y()};
    env::UabsEnv env(p, recorder);
    const auto seeds = liveSeeds(s.seed, w, source.sumoSeed());
    service::ObserverList observers;
    if (steps) {
      tasks::TaskInstance window;  // what a step line names: the window
      window.index = w;
      window.id = "window-" + std::to_string(w);
      window.kind = "live";
      steps->beginTask(window);
      observers.add(steps.get());
    }
    if (o.gui) observers.add(&view);
    const double sim_begin = source.simulationTime();
    WindowStats stats;
    const auto window_start = Clock::now();
    env::EpisodeStepper stepper(env, *encoder, *actor, seeds, observers.empty() ? nullptr : &observers);
    std::string cut = "length";
    while (!stepper.done()) {
      if (o.stop != nullptr && o.stop->load()) {
        cut = "stopped";
        break;
      }
      const auto t0 = Clock::now();
      try {
        stepper.step();
      } catch (const SimulationError& e) {
        cut = s.connect ? "server_closed" : "sumo_failed";
        ending = {cut, e.what(), true};
        break;
      }
      const double latency = std::chrono::duration<double>(Clock::now() - t0).count();
      stats.step(latency, static_cast<int>(recorder.vehicles().size()));
      elapsed += step_s;
      if (o.realtime > 0 && !o.gui) {
        ++paced_steps;
        const auto due = run_start + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(static_cast<double>(paced_steps) * step_s / o.realtime));
        const auto now = Clock::now();
        if (now < due)
          std::this_thread::sleep_until(due);
        else
          stats.late(std::chrono::duration<double>(now - due).count());
      }
      if (source.reloads() != reloads_seen) {
        reloads_seen = source.reloads();
        cut = "reloaded";
        break;
      }
      if (source.expectedVehicles() == 0 || (end_time >= 0 && source.simulationTime() + 0.5 * step_s >= end_time)) {
        cut = "end";
        ending = {"simulation_end", source.expectedVehicles() == 0 ? "no vehicle is left or expected" : "SUMO's end time", true};
        break;
      }
      if (stepper.steps() >= live.min_window_steps && stats.abrupt(live.abrupt_factor, live.abrupt_min_users)) {
        cut = "abrupt";
        break;
      }
    }
    run_stats.add(stats);
    const env::Experience e = stepper.finish();
    position = env.uabsPosition();
    WindowTask task;
    task.window = w;
    task.start = Vec2(p.uabs.start[0], p.uabs.start[1]);
    task.seeds = seeds;
    task.policy_version = version;
    task.live_packets = e.packets();
    task.sim_begin_s = sim_begin;
    task.sim_end_s = source.simulationTime();
    task.elapsed_end_s = elapsed;
    task.cut = cut;
    task.sumo_seed = source.sumoSeed();
    const bool learnable = e.steps() >= live.min_window_steps;
    Json line{{"window", w},
              {"steps", e.steps()},
              {"cut", cut},
              {"sim_begin_s", sim_begin},
              {"sim_end_s", task.sim_end_s},
              {"elapsed_end_s", elapsed},
              {"method", live.deployed},
              {"policy", {{"version", version}, {"handover", config::enumName(live.handover)}, {"argmax", live.argmax}}},
              {"packets", e.packets()},
              {"coverage", service::round3(e.coverageRatio())},
              {"ground_users", stats.usersJson()},
              {"start", service::pointJson(task.start)},
              {"end_position", service::pointJson(position)},
              {"sumo", {{"seed", task.sumo_seed}, {"warmup_s", tc.sumo.warmup_s}}},
              {"seeds", {{"env", seeds.env}, {"actor", seeds.actor}}},
              {"step_latency_ms", stats.latencyJson()},
              {"wall_s", service::round3(std::chrono::duration<double>(Clock::now() - window_start).count())},
              {"task", learnable ? Json("queued") : Json("too_short")}};
    if (learnable) {
      task.trace = std::make_shared<const traffic::Trace>(recorder.takeTrace(tc.name, task.sumo_seed));
      saveWindow(o.state / "windows", task);
    }
    line["lag"] = Json{{"learned", learner.learned()},
                       {"learning_window", learner.busyWith()},
                       {"queued", learner.queued() + (learnable ? 1 : 0)},
                       {"last_learned_window", learner.lastWindow()},
                       {"windows_behind", w - learner.lastWindow()},
                       {"skipped_total", learner.skipped()},
                       {"late_steps", stats.lateSteps()},
                       {"max_late_s", service::round3(stats.maxLate())}};
    windows_log.write(line);
    if (learnable) result.windows_skipped += learner.push(std::move(task));
    if (live.synchronous && cut != "stopped") learner.waitIdle();
    ++result.windows_flown;
    if (o.progress != nullptr)
      *o.progress << "live: window " << w << " (" << e.steps() << " steps, " << cut << ", sim " << task.sim_end_s
                  << " s): " << live.deployed << " " << e.packets() << " packets, G " << stats.usersJson()["mean"]
                  << "; learner: " << learner.learned() << " learned, " << learner.queued() << " queued, "
                  << learner.skipped() << " skipped" << std::endl;
    if (cut == "stopped") {
      ending = {"stopped", "stopped by a signal", false};
      break;
    }
    if (cut == "end" || cut == "sumo_failed" || cut == "server_closed") break;
  }
  const double loop_s = std::chrono::duration<double>(Clock::now() - run_start).count();
  source.close();  // connect mode: the other clients go on without us
  learner.finish(ending.drain);
  result.windows_learned = learner.learnedThisRun();
  result.windows_skipped = learner.skipped();
  result.learned_total = learner.learned();
  result.end = ending.cause;
  run_log.write(Json{{"event", "end"},
                     {"time", nowIso8601()},
                     {"cause", ending.cause},
                     {"message", ending.message},
                     {"windows_flown", result.windows_flown},
                     {"windows_learned", result.windows_learned},
                     {"windows_skipped", result.windows_skipped},
                     {"learned_total", result.learned_total},
                     {"simulated_s", elapsed - resume.elapsed_s},
                     {"loop_s", service::round3(loop_s)},
                     {"wall_s", service::round3(std::chrono::duration<double>(Clock::now() - run_start).count())},
                     {"step_latency_ms", run_stats.latencyJson()},
                     {"ground_users", run_stats.usersJson()},
                     {"learner_failure", learner.failure() ? Json(*learner.failure()) : Json(nullptr)}});
  return result;
}

}  // namespace uabs::live
