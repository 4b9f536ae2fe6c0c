#include "experiment_ranks.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <functional>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "uabs/core/error.hpp"
#include "uabs/experiment/experiment.hpp"

namespace uabs::cli {

namespace {

constexpr int kStopped = 75;  // as runPhase: stopped by a signal, run again to resume

/// Runs `phase` and returns 0, kStopped or 1 (an error, logged with the rank).
int guarded(const dist::Group& group, const char* what, const std::function<int()>& phase) {
  try {
    return phase();
  } catch (const std::exception& e) {
    spdlog::error("rank {} of {}, {}: {}", group.rank(), group.size(), what, e.what());
    return 1;
  }
}

/// Every rank's status (an allGather, so also a barrier); the worst of them: 1 before 75 before 0.
int agree(dist::Group& group, int mine, const char* what) {
  const auto all = group.allGather(Eigen::VectorXd::Constant(1, static_cast<double>(mine)));
  int worst = 0;
  for (int r = 0; r < group.size(); ++r) {
    const int s = static_cast<int>(all[static_cast<std::size_t>(r)][0]);
    if (s == 0) continue;
    if (group.rank() == 0)
      spdlog::warn("{}: rank {} {}", what, r, s == kStopped ? "was stopped (run again to resume)" : "failed");
    worst = (s == 1 || worst == 1) ? 1 : s;
  }
  return worst;
}

}  // namespace

int runExperimentOverRanks(dist::Group& group, runner::ExperimentConfig config, const std::filesystem::path& out) {
  if (config.experiment.workers == 0) {  // the cores of this machine, shared by its ranks
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    config.experiment.workers = std::max(1, cores / std::max(1, group.nodeRanks()));
  }
  installStopHandlers();
  experiment::ExperimentOptions options;
  options.progress = &std::cerr;
  options.stop = &stopFlag();
  auto run = [&](experiment::ExperimentPhase phase) {
    options.phase = phase;
    return experiment::runExperiment(config, out, options).stopped ? kStopped : 0;
  };
  // Rank 0 alone records the traffic: two ranks recording one SUMO trace would run SUMO twice.
  int status = group.rank() == 0 ? guarded(group, "prepare", [&] { return run(experiment::ExperimentPhase::Prepare); }) : 0;
  if ((status = agree(group, status, "prepare")) != 0) return status;

  options.pairs = {group.rank(), group.size()};
  status = guarded(group, "pairs", [&] { return run(experiment::ExperimentPhase::Pairs); });
  if ((status = agree(group, status, "pairs")) != 0) return status;
  if (group.rank() != 0) return 0;

  status = guarded(group, "summary", [&] {
    run(experiment::ExperimentPhase::Summarize);
    const auto missing = experiment::missingPairs(out);
    if (missing.empty()) return 0;
    for (const auto& p : missing) spdlog::error("missing pair {}", experiment::pairLabel(p));
    return 1;
  });
  if (status == 0) {
    spdlog::info("done: {} ranks ran the pairs of {} (index % {} == rank); results in {}", group.size(),
                 config.name, group.size(), out.string());
    std::cout << out.string() << "\n";
  }
  return status;
}

}  // namespace uabs::cli
