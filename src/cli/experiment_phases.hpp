#pragma once
// The phases of `uabs experiment` as separate invocations (a cluster's job array,
// docs/cluster.md): --prepare, --pair I, --shard I/N, --summarize, and the queries
// --count-pairs and --list-pairs.

#include <CLI/CLI.hpp>
#include <string>

#include "uabs/runner/experiment_config.hpp"

namespace uabs::cli {

struct PhaseOptions {
  bool prepare = false;
  bool summarize = false;
  bool count_pairs = false;
  bool list_pairs = false;
  int pair = -1;
  std::string shard;
  /// True when one of the options above was given (else a plain run: all phases).
  bool requested() const { return prepare || summarize || count_pairs || list_pairs || pair >= 0 || !shard.empty(); }
};

void addPhaseOptions(CLI::App* cmd, PhaseOptions& o);

/// Runs the requested phase on `out` (empty: not given). Exit codes: 0 done; 75 stopped by
/// a signal (run again to resume); 3 --summarize wrote a summary with pairs missing (named
/// on stderr); errors throw (uabs exits 1).
int runPhase(const PhaseOptions& o, const runner::ExperimentConfig& config, const std::string& out);

}  // namespace uabs::cli
