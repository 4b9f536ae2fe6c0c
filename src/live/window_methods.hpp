#pragma once
// Internal to `uabs live`: every method of a live run as the learner thread sees it, for
// one UABS (LearnerSet, one_uabs_methods.cpp) or a fleet (FleetSet, fleet.size = U > 1,
// fleet_methods.cpp): the learner state one checkpoint holds, every method's policy
// replayed on a flown window and every learner adapted on it, the next policies
// checkpointed and the deployed one handed over. LiveLearner (live_learner.hpp) owns the
// thread, the queue and the tasks log; the live loop flies the handed-over policy.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <iterator>
#include <map>
#include <memory>
#include <optional>

#include "rank_exchange.hpp"
#include "uabs/core/config_fields.hpp"
#include "uabs/env/state_encoder.hpp"
#include "uabs/runner/experiment_config.hpp"
#include "uabs/service/checkpoint.hpp"
#include "uabs/tasks/task.hpp"
#include "window_flyer.hpp"
#include "window_task.hpp"

namespace uabs::live {

/// What every method flew after each learned window, back to the window the oldest one
/// still to be learned flew with (F: Flying or FleetFlying).
template <class F>
class FlyingHistory {
 public:
  /// What flew after `version` learned windows (the newest kept, if none is that old).
  const F& at(int version) const {
    auto it = flown_.lower_bound(version);
    if (it == flown_.end()) it = std::prev(flown_.end());
    return it->second;
  }
  /// `f` flies from `version` on; what flew before `oldest_needed` goes (one always stays).
  void add(int version, F f, int oldest_needed) {
    flown_[version] = std::move(f);
    while (flown_.size() > 1 && flown_.begin()->first < oldest_needed) flown_.erase(flown_.begin());
  }

 private:
  std::map<int, F> flown_;
};

/// After a learned window: the checkpoint committed, the deployed method's next policy.
struct HandedOver {
  service::CheckpointInfo checkpoint;
  std::unique_ptr<DeployedPolicy> policy;
};

class WindowMethods {
 public:
  virtual ~WindowMethods() = default;
  /// The learner state of every method, as one checkpoint loads and commits it.
  virtual learn::Method& state() = 0;
  /// The deployed method's policy as the last checkpoint left it.
  virtual std::unique_ptr<DeployedPolicy> loadedPolicy() const = 0;
  /// Before the first window: `learned` windows are in the checkpoint; the learners' runs
  /// log into `logs` and stop on `abandon`.
  virtual void start(int learned, const std::filesystem::path& logs, const std::atomic<bool>* abandon) = 0;
  /// Every method's policy that flew window w replayed on it, then every learner adapted
  /// on it: the tasks line's "methods"; none when stopping (the window stays pending).
  /// `flew_version` is the version replayed.
  virtual std::optional<config::Json> learn(const WindowTask& w, const tasks::TaskInstance& task,
                                            int& flew_version) = 0;
  /// Over ranks: every method's theta^0 replaced by the ranks' average; the round's record.
  virtual config::Json exchange(RankExchange& exchange, int window) = 0;
  /// After window w (task i): what every method flies next, the checkpoint in `state`
  /// (the commit point), the deployed method's policy to hand over.
  virtual HandedOver handOver(int i, const WindowTask& w, const std::filesystem::path& state) = 0;
};

/// One UABS: the deployed method and its shadows as a LearnerSet over `store_folder`.
std::unique_ptr<WindowMethods> oneUabsMethods(const runner::ExperimentConfig& config, std::uint64_t seed,
                                              const env::StateEncoder& encoder,
                                              const std::filesystem::path& store_folder);
/// A fleet (fleet.size > 1): the same as a FleetSet.
std::unique_ptr<WindowMethods> fleetMethods(const runner::ExperimentConfig& config, std::uint64_t seed,
                                            const env::StateEncoder& encoder,
                                            const std::filesystem::path& store_folder);

}  // namespace uabs::live
