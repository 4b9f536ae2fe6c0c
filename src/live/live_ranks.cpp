// `uabs live` over K ranks: MPI or K virtual ranks in threads (live_ranks.hpp).
#include "uabs/live/live_ranks.hpp"

#include <algorithm>
#include <iostream>
#include <mutex>
#include <spdlog/spdlog.h>
#include <streambuf>
#include <thread>

#include "rank_exchange.hpp"
#include "uabs/core/error.hpp"
#include "uabs/dist/group.hpp"

namespace uabs::live {

namespace {

std::mutex g_output;

/// Whole lines to `out` with a "[rank r] " prefix, one at a time over every rank of the
/// process (serial mode: K ranks print progress on one stderr).
class PrefixedLines final : public std::streambuf {
 public:
  PrefixedLines(std::ostream& out, int rank) : out_(out), prefix_("[rank " + std::to_string(rank) + "] ") {}
  ~PrefixedLines() override {
    if (!line_.empty()) flushLine();
  }

 protected:
  int_type overflow(int_type c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    line_ += static_cast<char>(c);
    if (c == '\n') flushLine();
    return c;
  }

 private:
  void flushLine() {
    std::lock_guard lock(g_output);
    out_ << prefix_ << line_ << std::flush;
    line_.clear();
  }
  std::ostream& out_;
  std::string prefix_;
  std::string line_;
};

/// One rank's run with its exchange: the group is left however the run ends, so the other
/// ranks never wait for it.
int runWithExchange(LiveOptions o, std::unique_ptr<dist::Group> group) {
  RankExchange exchange(std::move(group));
  o.exchange = &exchange;
  const int rank = exchange.rank();
  PrefixedLines lines(std::cerr, rank);
  std::ostream progress(&lines);
  if (o.progress != nullptr) o.progress = &progress;
  int status = 1;
  try {
    const LiveResult r = runLive(o);
    std::lock_guard lock(g_output);
    std::cout << "live: rank " << rank << " of " << exchange.ranks() << ": " << r.windows_flown << " windows flown, "
              << r.windows_learned << " learned, " << r.windows_skipped << " skipped this run; " << r.learned_total
              << " in the checkpoint; ended: " << r.end << "; state " << o.state.string() << "\n"
              << std::flush;
    status = liveExitStatus(r);
  } catch (const std::exception& e) {
    spdlog::error("live: rank {} of {} ({}): {}", rank, exchange.ranks(), o.state.string(), e.what());
  }
  exchange.leave();  // the others go on without this rank
  return status;
}

}  // namespace

int liveExitStatus(const LiveResult& r) {
  const bool fault = r.end == "sumo_failed" || r.end == "learner_failed" || r.end == "peer_protocol_error" ||
                     r.end == "other_scenario";
  return fault ? 2 : 0;
}

std::vector<std::string> sumocfgList(const std::string& text) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (from <= text.size() && !text.empty()) {
    const std::size_t comma = text.find(',', from);
    const std::string item = text.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
    if (item.empty()) throw ConfigError("--sumocfg", "", "an empty entry in \"" + text + "\" (a.sumocfg,b.sumocfg)");
    out.push_back(item);
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  return out;
}

LiveOptions rankOptions(const LiveOptions& base, int rank, int ranks, const std::string& mode) {
  const auto cfgs = sumocfgList(base.sumocfg);
  if (cfgs.size() > 1 && static_cast<int>(cfgs.size()) != ranks)
    throw ConfigError("--sumocfg", "", std::to_string(cfgs.size()) + " simulations for " + std::to_string(ranks) +
                                           " rank(s): give one for every rank, or one for all (then each rank runs "
                                           "it with seed --seed + rank)");
  LiveOptions o = base;
  if (ranks == 1) return o;
  if (!base.connect.empty())
    throw ConfigError("--connect", "", "uabs live over " + std::to_string(ranks) +
                                           " ranks launches one simulation per rank (--sumocfg); joining servers is "
                                           "for one rank");
  o.state = base.state / ("rank_" + std::to_string(rank));
  o.sumocfg = cfgs.empty() ? std::string() : cfgs[cfgs.size() == 1 ? 0 : static_cast<std::size_t>(rank)];
  o.seed = base.seed + static_cast<std::uint64_t>(rank);
  o.rank = RankInfo{rank, ranks, base.seed, mode};
  return o;
}

int runLiveRank(const LiveOptions& base, int rank, int ranks) {
  std::unique_ptr<dist::Group> group = dist::worldFromEnvironment();
  if (group->size() == 1) return liveExitStatus(runLive(rankOptions(base, 0, 1, "mpi")));
  if ((rank >= 0 && group->rank() != rank) || (ranks > 0 && group->size() != ranks))
    throw Error("live: the launcher says rank " + std::to_string(rank) + " of " + std::to_string(ranks) +
                ", MPI says " + group->describe());
  const LiveOptions o = rankOptions(base, group->rank(), group->size(), "mpi");
  spdlog::info("live: {}: state {}, simulation {}, seed {}", group->describe(), o.state.string(),
               o.sumocfg.empty() ? "(the configuration's)" : o.sumocfg, o.seed);
  return runWithExchange(o, std::move(group));
}

int runLiveSerialRanks(const LiveOptions& base, int ranks) {
  if (base.backend == "embedded")
    throw ConfigError("--backend", "", "--ranks " + std::to_string(ranks) +
                                           " runs its simulations in one process, and libsumo (embedded) runs one per "
                                           "process: use --backend traci (the default with --ranks)");
  if (base.gui) throw ConfigError("--gui", "", "one sumo-gui per rank: run the ranks under mpirun instead");
  std::vector<LiveOptions> options;
  for (int r = 0; r < ranks; ++r) {
    options.push_back(rankOptions(base, r, ranks, "serial"));
    options.back().backend = "traci";
  }
  auto groups = dist::SerialGroup::virtualRanks(ranks);
  std::vector<int> status(static_cast<std::size_t>(ranks), 1);
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r) {
    const auto k = static_cast<std::size_t>(r);
    threads.emplace_back([&, k] { status[k] = runWithExchange(options[k], std::move(groups[k])); });
  }
  for (auto& t : threads) t.join();
  int worst = 0;
  for (int s : status) worst = std::max(worst, s);
  return worst;
}

}  // namespace uabs::live
