#pragma once
/// \file heldout.hpp
/// The held-out evaluation of `uabs experiment` (`heldout.*` keys, off unless
/// heldout.tasks = M > 0): how fast each learner's initialisation adapts to tasks it has
/// never seen.
///
/// Held-out tasks: M tasks of the stream's distribution made by the stream's own task kind
/// (task_kinds.hpp) with a context of their own, so the stream is unchanged:
///  - sumo: the scenario's task stream with seed heldout.seed instead of scenario.sumo.seed
///    and k = M, its task file and traces in <out>/heldout/ (never the stream's files);
///  - toy: the toy stream of M tasks, both directions alternating (the toy distribution has
///    only these two tasks, so they are not new to the learner, only the adaptation is).
/// After stream position i (one of heldout.after, once the pair finished task i), the
/// learner's next initialisation (Method::nextInitialisation(); conventional RL: the fresh
/// theta it would draw for task i + 1) adapts on each held-out task h with plain REINFORCE,
/// a policy and optimiser of its own (learn/adaptation.hpp), and is scored after n updates
/// for each n of heldout.episodes by one sampled episode. The learner, its experience store
/// and the stream's logs are never touched. The episode seeds depend on (seed, h, n) only,
/// the same for every method and every i, so methods compare paired.
/// Lines in <pair>/heldout.jsonl: {method, seed, after_task, heldout_task, heldout_id,
/// episodes_n, packets} (a fleet's also "uabs": [packets of UABS u], whose sum is packets).

#include <atomic>
#include <filesystem>
#include <iosfwd>
#include <memory>

#include "uabs/core/files.hpp"
#include "uabs/env/state_encoder.hpp"
#include "uabs/learn/fleet_learner.hpp"
#include "uabs/learn/method.hpp"
#include "uabs/runner/experiment_config.hpp"
#include "uabs/tasks/task.hpp"

namespace uabs::experiment {

class HeldoutEvaluation {
 public:
  /// Null when the configuration has no held-out evaluation. `config` has its run folder
  /// filled in (withRunFolder); derived files go to <out>/heldout/.
  static std::unique_ptr<HeldoutEvaluation> make(const runner::ExperimentConfig& config, const std::filesystem::path& out);

  /// Writes <out>/heldout/tasks.json (what each held-out task is) and does the held-out
  /// tasks' expensive traffic work (single-threaded, before the pairs run).
  void prepare(std::ostream* progress, const std::atomic<bool>* stop) const;

  /// After the pair finished stream task i: when i is one of heldout.after and the method
  /// learns, evaluates its next initialisation on every held-out task into `log`.
  void afterTask(int i, const learn::Method& method, std::uint64_t seed, const env::StateEncoder& encoder,
                 JsonlWriter& log) const;
  /// The same for a fleet (fleet.size > 1): every UABS u from the fleet learner's
  /// theta_{u,i+1}^0 (FleetLearner::deployable(false)), adapting on its own experience
  /// (learn::adaptFleetAndEvaluate) on the held-out tasks, which have fleet starts of their
  /// own; a line's packets are the fleet's, and "uabs" has each UABS's.
  void afterFleetTask(int i, const learn::FleetLearner& fleet, const learn::MethodSetup& setup, std::uint64_t seed,
                      const env::StateEncoder& encoder, JsonlWriter& log) const;

  const tasks::TaskStream& tasks() const noexcept { return *stream_; }

 private:
  HeldoutEvaluation(runner::HeldoutConfig config, std::string name, std::filesystem::path folder,
                    std::unique_ptr<tasks::TaskStream> stream);
  /// One line of heldout.jsonl: after stream task i, held-out task h, checkpoint k.
  config::Json line(const std::string& method, std::uint64_t seed, int i, int h, const std::string& id, std::size_t k,
                    double packets) const;
  runner::HeldoutConfig config_;
  std::string name_;
  std::filesystem::path folder_;
  std::unique_ptr<tasks::TaskStream> stream_;
};

}  // namespace uabs::experiment
