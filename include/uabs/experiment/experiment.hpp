#pragma once
/// \file experiment.hpp
/// `uabs experiment`: K tasks x N episodes x seeds x methods, with independent (seed,
/// method) pairs in parallel on the available cores.
///
/// Run folder:
///   config.json                      the fully resolved configuration (seeds included)
///   tasks.json                       the task stream (id, G, UABS start, traffic seed, ...)
///   <method>/seed_<s>/episodes.jsonl per episode
///   <method>/seed_<s>/tasks.jsonl    per task
///   <method>/seed_<s>/steps.jsonl    per step (log.steps)
///   <method>/seed_<s>/init/task_<i>.vec  theta_i^0 (learners)
///   <method>/seed_<s>/done.json      written last: the pair is complete
///   summary.json, summary.md         tables over seeds (summary.hpp)
/// Resumable: re-running on a folder with the same configuration skips the pairs that
/// have done.json and runs the others from their start. The phases (prepare, selected
/// pairs, summarize) can also run as separate processes: experiment_pairs.hpp.

#include <atomic>
#include <filesystem>
#include <iosfwd>
#include <memory>

#include "uabs/experiment/experiment_pairs.hpp"
#include "uabs/runner/experiment_config.hpp"
#include "uabs/runner/setup.hpp"

namespace uabs::experiment {

struct ExperimentOptions {
  std::ostream* progress = nullptr;          ///< progress lines (stderr); null = quiet
  const std::atomic<bool>* stop = nullptr;   ///< stop after the current episodes
  double progress_interval_s = 2.0;
  ExperimentPhase phase = ExperimentPhase::All;  ///< all three phases, or one of them
  PairFilter pairs;                              ///< the pairs a Pairs phase runs
};

struct ExperimentResult {
  int pairs_total = 0;  ///< of the run (All, Prepare, Summarize) or selected (Pairs)
  int pairs_run = 0;
  int pairs_skipped = 0;  ///< already done (resume); Summarize: the finished pairs
  bool stopped = false;
  double seconds = 0.0;
};

ExperimentResult runExperiment(const runner::ExperimentConfig& config, const std::filesystem::path& out,
                               const ExperimentOptions& options);

/// The folder of one (seed, method) pair.
std::filesystem::path pairFolder(const std::filesystem::path& out, const std::string& method, std::uint64_t seed);

}  // namespace uabs::experiment
