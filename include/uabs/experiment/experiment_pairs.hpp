#pragma once
/// \file experiment_pairs.hpp
/// The (seed, method) pairs of an experiment as numbered, independent units of work, so
/// that the phases of `uabs experiment` can run as separate processes (a cluster's job
/// array, docs/cluster.md):
///
///   prepare     resolve the configuration, write config.json and tasks.json, record every
///               SUMO trace of the run; prints the number of pairs P
///   pairs       run the selected pairs (--pair I, --shard I/N) into the same run folder
///   summarize   merge the finished pairs into summary.json / summary.md
///
/// A plain run does all three in one process. Pair index (stable, documented):
///
///   index = (position of the method in experiment.methods) * S + (position of the seed in experiment.seeds)
///
/// with S = |experiment.seeds|, i.e. methods-major in the order the configuration lists
/// them, 0-based; P = |methods| * S. It does not depend on the order in which a plain run
/// schedules the pairs (learners first).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/learn/method.hpp"
#include "uabs/runner/experiment_config.hpp"

namespace uabs::experiment {

enum class ExperimentPhase {
  All,        ///< prepare, run every pair, summarize (a plain `uabs experiment`)
  Prepare,    ///< config.json, tasks.json, traces; no pair is run
  Pairs,      ///< run the pairs the filter selects; no summary
  Summarize,  ///< merge the finished pairs; nothing is run
};

/// Which pairs a Pairs phase runs: index % shards == shard (--pair I is shard I of P).
struct PairFilter {
  int shard = 0;
  int shards = 1;
  bool selects(int index) const noexcept { return shards <= 1 || index % shards == shard; }
};

/// "I/N" with 0 <= I < N; throws Error naming the text otherwise.
PairFilter parseShard(const std::string& text);

struct ExperimentPair {
  int index = 0;
  std::string method = "conventional";
  std::uint64_t seed = 0;
};

/// Every pair of a configuration, by index.
std::vector<ExperimentPair> experimentPairs(const runner::ExperimentConfig& config);

/// The pairs of a run folder (from its config.json) without done.json, by index, as
/// [{"pair": I, "method": "...", "seed": s}, ...]; empty when the run is complete.
config::Json missingPairs(const std::filesystem::path& out);

/// "comps s1 (pair 5)" for a missingPairs() entry.
std::string pairLabel(const config::Json& pair);

}  // namespace uabs::experiment
