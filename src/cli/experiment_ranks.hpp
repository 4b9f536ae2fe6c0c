#pragma once
// `uabs experiment` under mpirun / srun (docs/cluster.md "MPI"): the ranks share the
// (seed, method) pairs as `--shard rank/K` would.

#include <filesystem>

#include "uabs/dist/group.hpp"
#include "uabs/runner/experiment_config.hpp"

namespace uabs::cli {

/// Rank 0 prepares (config.json, tasks.json, every SUMO trace); after a barrier every rank
/// runs the pairs with index % K == rank into `out`; after another, rank 0 writes the
/// summary. Each barrier is an allGather of the ranks' status, so a rank that failed or was
/// stopped still reaches it and every rank returns the same code: 0, 75 (stopped: run the
/// same command again to resume), 1 (an error on some rank, logged by that rank).
int runExperimentOverRanks(dist::Group& group, runner::ExperimentConfig config, const std::filesystem::path& out);

}  // namespace uabs::cli
