#include "experiment_phases.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "uabs/core/error.hpp"
#include "uabs/experiment/experiment.hpp"

namespace uabs::cli {

namespace fs = std::filesystem;

void addPhaseOptions(CLI::App* cmd, PhaseOptions& o) {
  const std::string group = "Phases (for a cluster; docs/cluster.md)";
  auto* prepare = cmd->add_flag("--prepare", o.prepare,
                                "only write config.json and tasks.json and record the SUMO traces; print the number of "
                                "(seed, method) pairs P")
                      ->group(group);
  auto* pair = cmd->add_option("--pair", o.pair,
                               "only run pair I (0-based; I = method position x seeds + seed position), resumable")
                   ->check(CLI::NonNegativeNumber)
                   ->group(group);
  auto* shard = cmd->add_option("--shard", o.shard, "only run the pairs whose index % N == I")->type_name("I/N")->group(group);
  auto* summarize = cmd->add_flag("--summarize", o.summarize,
                                  "only merge the finished pairs into summary.json / summary.md; exit 3 and name the "
                                  "missing pairs if some are not finished")
                        ->group(group);
  auto* count = cmd->add_flag("--count-pairs", o.count_pairs, "print the number of pairs P and exit (no run folder)")
                    ->group(group);
  auto* list = cmd->add_flag("--list-pairs", o.list_pairs,
                             "print one line per pair: index, method, seed, done|todo (done: RUN/<method>/seed_<s>/done.json)")
                   ->group(group);
  const std::vector<CLI::Option*> all{prepare, pair, shard, summarize, count, list};
  for (auto* a : all)
    for (auto* b : all)
      if (a != b) a->excludes(b);
}

int runPhase(const PhaseOptions& o, const runner::ExperimentConfig& config, const std::string& out_text) {
  const auto pairs = experiment::experimentPairs(config);
  const int total = static_cast<int>(pairs.size());
  if (o.count_pairs) {
    std::cout << total << "\n";
    return 0;
  }
  if (o.list_pairs) {
    for (const auto& p : pairs) {
      const bool done =
          !out_text.empty() && fs::exists(experiment::pairFolder(out_text, p.method, p.seed) / "done.json");
      std::cout << p.index << "\t" << p.method << "\t" << p.seed << "\t" << (done ? "done" : "todo")
                << "\n";
    }
    return 0;
  }
  if (out_text.empty()) throw Error("--prepare, --pair, --shard and --summarize need --out RUN (the shared run folder)");
  const fs::path out(out_text);
  installStopHandlers();
  experiment::ExperimentOptions options;
  options.progress = &std::cerr;
  options.stop = &stopFlag();
  if (o.prepare) {
    options.phase = experiment::ExperimentPhase::Prepare;
  } else if (o.summarize) {
    options.phase = experiment::ExperimentPhase::Summarize;
  } else {
    options.phase = experiment::ExperimentPhase::Pairs;
    if (!o.shard.empty()) {
      options.pairs = experiment::parseShard(o.shard);
    } else {
      if (o.pair >= total)
        throw Error("--pair " + std::to_string(o.pair) + ": this experiment has " + std::to_string(total) +
                    " pairs (0.." + std::to_string(total - 1) + ")");
      options.pairs = {o.pair, total};
      const auto& p = pairs[static_cast<std::size_t>(o.pair)];
      if (fs::exists(experiment::pairFolder(out, p.method, p.seed) / "done.json")) {  // a re-submitted array
        spdlog::info("pair {} ({} s{}) is already done in {}", o.pair, p.method, p.seed, out.string());
        std::cout << out.string() << "\n";
        return 0;
      }
    }
  }
  const auto result = experiment::runExperiment(config, out, options);
  if (result.stopped) {
    spdlog::warn("stopped before the end; run the same command again to resume in {}", out.string());
    return 75;  // EX_TEMPFAIL: a signal (Slurm's at the time limit, scancel), not an error
  }
  switch (options.phase) {
    case experiment::ExperimentPhase::Prepare:
      spdlog::info("prepared {} in {:.1f} s: {} (seed, method) pairs", out.string(), result.seconds, total);
      std::cout << total << "\n";
      return 0;
    case experiment::ExperimentPhase::Summarize: {
      const auto missing = experiment::missingPairs(out);
      if (!missing.empty()) {
        for (const auto& p : missing) spdlog::warn("missing pair {}", experiment::pairLabel(p));
        spdlog::warn("summary of {} of {} pairs in {}; {} missing (listed in summary.json as missing_pairs)",
                     total - static_cast<int>(missing.size()), total, out.string(), missing.size());
        return 3;
      }
      spdlog::info("summary of all {} pairs in {}", total, out.string());
      std::cout << out.string() << "\n";
      return 0;
    }
    default:
      spdlog::info("pairs {}: {} run, {} were already done, {:.1f} s; results in {}",
                   o.shard.empty() ? std::to_string(o.pair) : "shard " + o.shard, result.pairs_run,
                   result.pairs_skipped, result.seconds, out.string());
      std::cout << out.string() << "\n";
      return 0;
  }
}

}  // namespace uabs::cli
