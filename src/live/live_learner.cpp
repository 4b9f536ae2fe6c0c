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
  c_.methods->start(c_.learned, c_.logs, &abandon_);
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

std::unique_ptr<DeployedPolicy> LiveLearner::handover(int& version) {
  std::lock_guard lock(mutex_);
  if (!handover_ || handover_version_ <= version) return nullptr;
  version = handover_version_;
  return std::move(handover_);
}

int LiveLearner::queued() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(queue_.size());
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

void LiveLearner::learn(WindowTask& w) {
  const auto begin = Clock::now();
  const int i = learned_.load();
  int flew_version = 0;
  const tasks::TaskInstance task =
      w.taskInstance(i, c_.params, runner::penetrationRate(*c_.config, runner::Command::Live));
  const auto methods = c_.methods->learn(w, task, flew_version);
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
    exchange = c_.methods->exchange(*c_.exchange, w.window);
    (*exchange)["seconds"] = std::round(seconds(sent, Clock::now()) * 1e6) / 1e6;  // the call's wall time, to 1 us
  }
  if (exchange) {
    std::lock_guard lock(mutex_);
    exchanges_[w.window] = *exchange;
  }
  HandedOver handed = c_.methods->handOver(i, w, c_.state);
  const service::CheckpointInfo info = handed.checkpoint;
  {
    std::lock_guard lock(mutex_);
    handover_ = std::move(handed.policy);
    handover_version_ = i + 1;
  }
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
