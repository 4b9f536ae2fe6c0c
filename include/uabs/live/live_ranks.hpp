#pragma once
/// \file live_ranks.hpp
/// `uabs live` over K ranks (docs/cluster.md, "uabs live over ranks"; issue 22): every rank
/// runs its own live simulation with its own UABS and learners, in its own state folder
/// <state>/rank_<r>, and at every window boundary (synchronous by window index) the ranks'
/// learners replace every learning method's next initialisation theta^0 by the average over
/// the ranks (dist::averageInRankOrder of an allGather), so every rank holds bit-identical
/// theta^0. Two ways to run the same code:
///   mpirun -np K uabs live ...   (or srun): one rank per process, an MpiGroup
///   uabs live --ranks K ...      K virtual ranks in one process, one thread each, a
///                                SerialGroup::virtualRanks(K); SUMO over TraCI (a sumo
///                                server per rank: libsumo runs one simulation per process)
/// Rank r runs --sumocfg's r-th entry ("a.sumocfg,b.sumocfg": one per rank) or its only
/// one, with seed --seed + r (recorded in its live.json "ranks").

#include <string>
#include <vector>

#include "uabs/live/live.hpp"

namespace uabs::live {

/// A run's exit status: 0, or 2 for a fault of the simulation or the learner.
int liveExitStatus(const LiveResult& result);

/// --sumocfg as a list: "a.sumocfg,b.sumocfg" gives both, "" none.
std::vector<std::string> sumocfgList(const std::string& text);

/// Rank r of K: `base` with state <state>/rank_<r>, the r-th (or the only) .sumocfg of
/// base.sumocfg's list, seed base.seed + r, and its RankInfo. ConfigError naming --sumocfg
/// when the list has neither one nor K entries.
LiveOptions rankOptions(const LiveOptions& base, int rank, int ranks, const std::string& mode);

/// One rank of a launch by mpirun / srun with `ranks` ranks (0: the launcher does not say)
/// and this process's `rank`: joins MPI_COMM_WORLD, runs the rank's simulation, shares
/// theta^0 each window, leaves the group when its run ends (or fails). Returns the exit
/// status (1 for an error, which is logged with the rank).
int runLiveRank(const LiveOptions& base, int rank, int ranks);

/// K virtual ranks in this process (serial mode), one thread each: the same rounds over
/// SerialGroup::virtualRanks(K). Returns the worst exit status of the ranks.
int runLiveSerialRanks(const LiveOptions& base, int ranks);

}  // namespace uabs::live
