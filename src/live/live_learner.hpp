#pragma once
// Internal to `uabs live`: the learner thread. It takes flown windows from a queue and,
// for each: replays every method's flying policy on the window (shadow evaluation, with
// the live episode's seeds), adapts the learners for N episodes on the replayed window
// (CoMPS also meta-updates), commits one checkpoint for all of them, then hands the
// deployed method's new policy to the live loop; what it does with a window, for one UABS
// or a fleet, is WindowMethods' (window_methods.hpp). It never touches SUMO.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "rank_exchange.hpp"
#include "uabs/core/files.hpp"
#include "window_methods.hpp"
#include "window_task.hpp"

namespace uabs::live {

struct LearnerContext {
  const runner::ExperimentConfig* config = nullptr;
  WindowMethods* methods = nullptr;      ///< every method, for one UABS or a fleet
  env::TaskParams params;                ///< every window's task parameters (start and T set per window)
  std::filesystem::path state;
  std::filesystem::path logs;            ///< <state>/live
  int learned = 0;                       ///< windows in the checkpoint
  int last_window = -1;                  ///< the checkpoint's last window
  const std::atomic<bool>* stop = nullptr;
  RankExchange* exchange = nullptr;      ///< over ranks: theta^0 averaged after each learned window
};

class LiveLearner {
 public:
  explicit LiveLearner(LearnerContext context);
  ~LiveLearner();
  LiveLearner(const LiveLearner&) = delete;
  LiveLearner& operator=(const LiveLearner&) = delete;

  /// Queues a flown window (its files are in <state>/windows already). When more than
  /// live.max_backlog windows wait, the oldest waiting one is skipped (logged); returns
  /// how many were skipped by this call.
  int push(WindowTask window);
  /// The deployed policy handed over since `version` (null if none newer); sets `version`.
  std::unique_ptr<DeployedPolicy> handover(int& version);
  /// Waits until the queue is empty and nothing is being learned (or the learner stopped).
  void waitIdle();
  /// Ends the thread: `drain` learns what is queued first; otherwise the window being
  /// learned is abandoned (not committed: it is learned after a restart).
  void finish(bool drain);

  int learned() const { return learned_.load(); }       ///< windows in the checkpoint
  int learnedThisRun() const { return learned_.load() - c_.learned; }
  int skipped() const { return skipped_.load(); }
  int queued() const;
  int busyWith() const { return busy_with_.load(); }    ///< window being learned, -1 if idle
  int lastWindow() const { return last_window_.load(); }  ///< the last window learned (-1: none)
  /// Over ranks: the round's record of window `window` once learned (taken: a second call
  /// gives none).
  std::optional<config::Json> takeExchange(int window);
  /// The failure that stopped the learner thread, if any (it stops on an error).
  std::optional<std::string> failure() const;

 private:
  void loop();
  void learn(WindowTask& w);

  LearnerContext c_;
  JsonlWriter tasks_log_;
  std::map<int, config::Json> exchanges_;  ///< over ranks: the rounds' records not yet logged by the loop
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::deque<WindowTask> queue_;
  bool finishing_ = false;
  bool drain_ = false;
  bool stopped_ = false;  ///< the thread has returned (or is about to)
  std::unique_ptr<DeployedPolicy> handover_;
  int handover_version_ = 0;
  std::atomic<int> learned_{0}, skipped_{0}, busy_with_{-1}, last_window_{-1};
  std::atomic<bool> abandon_{false};
  std::optional<std::string> failure_;
  std::thread thread_;
};

}  // namespace uabs::live
