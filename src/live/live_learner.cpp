// The live mode's learner thread (live_learner.hpp).
#include "live_learner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <spdlog/spdlog.h>

#include "uabs/core/error.hpp"
#include "uabs/runner/run_logs.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/service/checkpoint.hpp"

namespace uabs::live {

namespace fs = std::filesystem;
using config::Json;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

}  // namespace

LiveLearner::LiveLearner(LearnerContext context) : c_(std::move(context)), tasks_log_(c_.logs / "tasks.jsonl") {
  learned_ = c_.learned;
  last_window_ = c_.last_window;
  handover_version_ = c_.learned;
  if (c_.fleet != nullptr) {
    FleetFlying f = c_.fleet->loaded();
    f.version = c_.learned;
    fleet_history_[c_.learned] = std::move(f);
    for (std::size_t k = 0; k < c_.fleet->size(); ++k) {
      if (!c_.fleet->learns(k)) {
        fleet_runners_.push_back(nullptr);
        continue;
      }
      auto& m = c_.fleet->at(k);
      runner::TaskRunnerOptions o =
          runner::taskRunnerOptions(*c_.config, runner::Command::Live, c_.logs, {m.method(), c_.seed, ""});
      o.stop = &abandon_;
      fleet_runners_.push_back(std::make_unique<runner::FleetTaskRunner>(o, c_.config->reinforce.discount));
    }
    thread_ = std::thread([this] { loop(); });
    return;
  }
  Flying f = c_.set->loaded();  // what the checkpoint flew (the set saves the same until a window is learned)
  f.version = c_.learned;
  history_[c_.learned] = std::move(f);
  for (std::size_t k = 0; k < c_.set->size(); ++k) {
    if (!c_.set->learns(k)) {
      runners_.push_back(nullptr);
      continue;
    }
    runner::TaskRunnerOptions o =
        runner::taskRunnerOptions(*c_.config, runner::Command::Live, c_.logs, {c_.set->at(k).name(), c_.seed, ""});
    o.stop = &abandon_;
    runners_.push_back(std::make_unique<runner::TaskRunner>(o));
  }
  thread_ = std::thread([this] { loop(); });
}

LiveLearner::~LiveLearner() { finish(false); }

int LiveLearner::push(WindowTask window) {
  window.queued_at = Clock::now();
  std::vector<WindowTask> dropped;
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(window));
    // Beyond the backlog the oldest waiting window goes, but not one a restart found
    // pending: those are learned first (docs/live.md, "Faults and restarts").
    while (static_cast<int>(queue_.size()) > c_.config->live.max_backlog + (busy_with_.load() < 0 ? 1 : 0)) {
      const auto oldest = std::find_if(queue_.begin(), queue_.end(), [](const WindowTask& q) { return !q.restored; });
      if (oldest == queue_.end()) break;
      dropped.push_back(std::move(*oldest));
      queue_.erase(oldest);
    }
  }
  wake_.notify_all();
  for (const auto& w : dropped) {
    ++skipped_;
    tasks_log_.write(Json{{"window", w.window},
                          {"skipped", true},
                          {"reason", "learner backlog: more than live.max_backlog = " +
                                         std::to_string(c_.config->live.max_backlog) + " windows were waiting"},
                          {"learning_window", busy_with_.load()}});
    if (!c_.config->live.keep_traces) removeWindow(c_.state / "windows", w.window);
  }
  return static_cast<int>(dropped.size());
}

std::unique_ptr<env::Actor> LiveLearner::handover(int& version) {
  std::lock_guard lock(mutex_);
  if (!handover_ || handover_version_ <= version) return nullptr;
  version = handover_version_;
  return std::move(handover_);
}

int LiveLearner::queued() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(queue_.size());
}

std::unique_ptr<env::FleetActor> LiveLearner::fleetHandover(int& version) {
  std::lock_guard lock(mutex_);
  if (!fleet_handover_ || handover_version_ <= version) return nullptr;
  version = handover_version_;
  return std::move(fleet_handover_);
}

std::optional<config::Json> LiveLearner::takeExchange(int window) {
  std::lock_guard lock(mutex_);
  const auto it = exchanges_.find(window);
  if (it == exchanges_.end()) return std::nullopt;
  Json j = std::move(it->second);
  exchanges_.erase(it);
  return j;
}

std::optional<std::string> LiveLearner::failure() const {
  std::lock_guard lock(mutex_);
  return failure_;
}

void LiveLearner::waitIdle() {
  std::unique_lock lock(mutex_);
  while (!idle_.wait_for(lock, std::chrono::milliseconds(100),
                         [&] { return (queue_.empty() && busy_with_.load() < 0) || failure_ || stopped_; })) {
    if (c_.stop != nullptr && c_.stop->load()) {  // a signal: abandon the window being learned
      abandon_ = true;
      return;
    }
  }
}

void LiveLearner::finish(bool drain) {
  {
    std::lock_guard lock(mutex_);
    finishing_ = true;
    drain_ = drain;
    if (!drain) abandon_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void LiveLearner::loop() {
  for (;;) {
    WindowTask w;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return !queue_.empty() || finishing_; });
      if (queue_.empty() || (finishing_ && !drain_)) {
        stopped_ = true;
        idle_.notify_all();
        return;
      }
      w = std::move(queue_.front());
      queue_.pop_front();
      busy_with_ = w.window;
    }
    try {
      learn(w);
    } catch (const std::exception& e) {
      spdlog::error("live learner: window {}: {}", w.window, e.what());
      std::lock_guard lock(mutex_);
      failure_ = "window " + std::to_string(w.window) + ": " + e.what();
      busy_with_ = -1;
      stopped_ = true;
      idle_.notify_all();
      return;
    }
    {
      std::lock_guard lock(mutex_);
      busy_with_ = -1;
      if (abandon_) stopped_ = true;
    }
    idle_.notify_all();
    if (abandon_) return;
  }
}

const Flying& LiveLearner::flyingFor(int version) const {
  auto it = history_.lower_bound(version);
  if (it == history_.end()) it = std::prev(history_.end());
  return it->second;
}

config::Json LiveLearner::replayAll(const Flying& flying, const WindowTask& w, const env::TaskParams& params) const {
  traffic::TraceReplay traffic(w.trace);  // one replay for every method: its frames are prepared once
  env::UabsEnv env(params, traffic);
  Json methods = Json::object();
  for (std::size_t k = 0; k < c_.set->size(); ++k) {
    const auto actor = c_.set->actor(k, flying, c_.config->live.argmax);
    const env::Experience e = env::runEpisode(env, *c_.encoder, *actor, w.seeds);
    methods[c_.set->at(k).name()] = Json{{"packets", e.packets()}, {"coverage", runner::round3(e.coverageRatio())}};
  }
  return methods;
}

std::optional<Json> LiveLearner::learnWindow(const WindowTask& w, const tasks::TaskInstance& task, int& flew_version) {
  flew_version = flyingFor(w.policy_version).version;
  Json methods = replayAll(flyingFor(w.policy_version), w, task.params);
  for (std::size_t k = 0; k < c_.set->size(); ++k) {
    if (!runners_[k]) continue;
    auto& m = c_.set->at(k);
    const auto out = runners_[k]->run(m, task, *c_.encoder, c_.seed, m.name() + " window " + std::to_string(w.window));
    if (out.aborted) return std::nullopt;
    auto& line = methods[m.name()];
    line["learned"] = Json{{"mean_packets", runner::round3(out.meanPackets())},
                           {"last_packets", out.packets.empty() ? 0.0 : out.packets.back()},
                           {"seconds", runner::round3(out.seconds)}};
    for (const auto& [key, value] : out.extras.items()) line[key] = runner::roundedJson(value);
  }
  return methods;
}

service::CheckpointInfo LiveLearner::handOver(int i, const WindowTask& w) {
  Flying next = c_.set->flying(i + 1, c_.config->live.handover);
  c_.set->setFlying(next);
  const service::CheckpointInfo info =
      service::commitCheckpoint(c_.state, *c_.set, i + 1, i + 1, w.window, "window-" + std::to_string(w.window));
  history_[i + 1] = next;
  while (history_.size() > 1 && history_.begin()->first < w.policy_version) history_.erase(history_.begin());
  auto actor = c_.set->actor(0, next, c_.config->live.argmax);
  std::lock_guard lock(mutex_);
  handover_ = std::move(actor);
  handover_version_ = i + 1;
  return info;
}

void LiveLearner::learn(WindowTask& w) {
  const auto begin = Clock::now();
  const int i = learned_.load();
  int flew_version = 0;
  const tasks::TaskInstance task =
      w.taskInstance(i, c_.params, runner::penetrationRate(*c_.config, runner::Command::Live));
  const auto methods = c_.fleet != nullptr ? learnFleetWindow(w, task, flew_version) : learnWindow(w, task, flew_version);
  if (!methods) return;  // stopping: the window stays pending
  if (c_.config->live.learner_delay_s > 0) {
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(c_.config->live.learner_delay_s));
    while (Clock::now() < until && !abandon_) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (abandon_) return;
  }
  std::optional<Json> exchange;  // over ranks: every method's theta^0 replaced by the ranks' average
  if (c_.exchange != nullptr) {
    const auto sent = Clock::now();
    exchange = c_.fleet != nullptr ? c_.exchange->exchange(w.window, *c_.fleet) : c_.exchange->exchange(w.window, *c_.set);
    (*exchange)["seconds"] = std::round(seconds(sent, Clock::now()) * 1e6) / 1e6;  // the call's wall time, to 1 us
  }
  if (exchange) {
    std::lock_guard lock(mutex_);
    exchanges_[w.window] = *exchange;
  }
  const service::CheckpointInfo info = c_.fleet != nullptr ? handOverFleet(i, w) : handOver(i, w);
  learned_ = i + 1;
  last_window_ = w.window;
  if (!c_.config->live.keep_traces) removeWindow(c_.state / "windows", w.window);
  const auto end = Clock::now();
  Json line{{"window", w.window},
            {"task", i},
            {"cut", w.cut},
            {"steps", w.trace->steps()},
            {"sim_begin_s", w.sim_begin_s},
            {"sim_end_s", w.sim_end_s},
            {"deployed", c_.config->live.deployed},
            {"live_packets", w.live_packets},
            {"policy_version", w.policy_version},
            {"policy_version_replayed", flew_version},
            {"methods", *methods},
            {"checkpoint", info.version},
            {"handover", {{"version", i + 1}, {"kind", config::enumName(c_.config->live.handover)}}},
            {"learner_s", runner::round3(seconds(begin, end))},
            {"waited_s", runner::round3(seconds(w.queued_at, begin))}};
  if (exchange) line["exchange"] = *exchange;
  tasks_log_.write(line);
}

}  // namespace uabs::live
