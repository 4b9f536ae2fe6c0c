// `uabs run` and `uabs experiment`.

#include <spdlog/spdlog.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "experiment_phases.hpp"
#include "experiment_ranks.hpp"
#include "uabs/core/error.hpp"
#include "uabs/dist/group.hpp"
#include "uabs/experiment/experiment.hpp"

namespace uabs::cli {

namespace {

struct GridOptions {
  std::string source;
  std::string out;
  std::vector<std::string> set;
  int tasks = 0;
  int episodes = 0;
  int workers = -1;
  bool log_steps = false;
  bool gui = false;
  double realtime = 0.0;
  std::string screenshot_dir;
};

void addGridOptions(CLI::App* cmd, GridOptions& o) {
  cmd->add_option("config", o.source, "a preset name (uabs preset --list) or a JSON configuration file")->required();
  cmd->add_option("--out,-o", o.out, "run folder (default: runs/<name>-<date>-<time>)");
  cmd->add_option("--set", o.set, "override a configuration key, e.g. --set reinforce.learning_rate=0.01")
      ->type_name("KEY=VALUE");
  cmd->add_option("--tasks,-K", o.tasks, "number of tasks K (overrides experiment.tasks)")->check(CLI::PositiveNumber);
  cmd->add_option("--episodes,-N", o.episodes, "episodes per task N (overrides experiment.episodes)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--workers,-j", o.workers, "(seed, method) pairs in parallel (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--log-steps", o.log_steps, "also write steps.jsonl (per-step, per-vehicle link details)");
  cmd->add_flag("--gui", o.gui, "watch in sumo-gui: the UABS, its coverage disc, covered vehicles (SUMO scenarios)");
  cmd->add_option("--realtime", o.realtime, "with --gui: pace steps at F x wall clock")->check(CLI::NonNegativeNumber);
  cmd->add_option("--screenshot", o.screenshot_dir, "with --gui: save a PNG of the view per step into DIR");
}

std::filesystem::path defaultOut(const std::string& name) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return std::filesystem::path("runs") / (name + "-" + stamp);
}

int runGrid(const GridOptions& o, runner::ExperimentConfig config, const PhaseOptions* phase = nullptr) {
  if (o.tasks > 0) config.experiment.tasks = o.tasks;
  if (o.episodes > 0) config.experiment.episodes = o.episodes;
  if (o.workers >= 0) config.experiment.workers = o.workers;
  if (o.log_steps) config.log.steps = true;
  if (o.gui || o.realtime > 0 || !o.screenshot_dir.empty()) {
    if (!config.scenario.sumo) throw ConfigError(o.source, "scenario", "--gui, --realtime and --screenshot need a SUMO scenario");
    auto& gui = config.scenario.sumo->traffic.sumo.gui;
    gui.enabled = true;  // implies TraCI, a launched sumo-gui and live traffic
    if (o.realtime > 0) gui.realtime = o.realtime;
    if (!o.screenshot_dir.empty()) gui.screenshot_dir = std::filesystem::absolute(o.screenshot_dir).string();
  }
  const auto world = dist::worldFromEnvironment();  // MPI under mpirun / srun, else one serial rank
  if (world->size() > 1) {
    if (phase != nullptr && phase->requested())
      throw Error("--prepare, --pair, --shard and --summarize are separate invocations; under mpirun (" +
                  world->describe() + ") every rank already runs its share of the pairs");
    if (o.out.empty()) throw Error("under mpirun (" + world->describe() + ") the ranks share one run folder: give --out RUN");
    return runExperimentOverRanks(*world, config, o.out);
  }
  if (phase != nullptr && phase->requested()) return runPhase(*phase, config, o.out);
  const std::filesystem::path out = o.out.empty() ? defaultOut(config.name) : std::filesystem::path(o.out);
  installStopHandlers();
  experiment::ExperimentOptions options;
  options.progress = &std::cerr;
  options.stop = &stopFlag();
  const auto result = experiment::runExperiment(config, out, options);
  if (result.stopped) {
    spdlog::warn("stopped; {} of {} pairs done. Run the same command again to finish: it resumes in {}",
                 result.pairs_run + result.pairs_skipped, result.pairs_total, out.string());
    return 0;
  }
  spdlog::info("done: {} pairs run, {} were already done, {:.1f} s; results in {}", result.pairs_run,
               result.pairs_skipped, result.seconds, out.string());
  std::cout << out.string() << "\n";
  return 0;
}

}  // namespace

void addExperimentCommands(CLI::App& app, Action& action) {
  auto grid = std::make_shared<GridOptions>();
  auto* exp = app.add_subcommand("experiment", "run K tasks x N episodes x seeds x methods and summarise over seeds");
  addGridOptions(exp, *grid);
  auto seeds = std::make_shared<int>(0);
  auto methods = std::make_shared<std::vector<std::string>>();
  exp->add_option("--seeds", *seeds, "use seeds 0..S-1 (overrides experiment.seeds)")->check(CLI::PositiveNumber);
  exp->add_option("--methods", *methods, "methods to run (overrides experiment.methods)")->delimiter(',');
  auto phase = std::make_shared<PhaseOptions>();
  addPhaseOptions(exp, *phase);
  exp->callback([&action, grid, seeds, methods, phase]() {
    action = [grid, seeds, methods, phase]() {
      std::vector<std::string> set = grid->set;
      if (*seeds > 0) {
        std::string list = "[";
        for (int s = 0; s < *seeds; ++s) list += (s ? "," : "") + std::to_string(s);
        set.push_back("experiment.seeds=" + list + "]");
      }
      if (!methods->empty()) {
        std::string list = "[";
        for (std::size_t k = 0; k < methods->size(); ++k) list += (k ? ",\"" : "\"") + (*methods)[k] + "\"";
        set.push_back("experiment.methods=" + list + "]");
      }
      return runGrid(*grid, runner::loadExperimentConfig(grid->source, set), phase.get());
    };
  });

  auto one = std::make_shared<GridOptions>();
  auto method = std::make_shared<std::string>("conventional");
  auto seed = std::make_shared<std::uint64_t>(0);
  auto* run = app.add_subcommand("run", "run one method with one seed on K tasks x N episodes");
  addGridOptions(run, *one);
  run->add_option("--method,-m", *method, "conventional, transfer, comps, hover, random or greedy");
  run->add_option("--seed,-s", *seed, "experiment seed");
  run->callback([&action, one, method, seed]() {
    action = [one, method, seed]() {
      std::vector<std::string> set = one->set;
      set.push_back("experiment.methods=[\"" + *method + "\"]");
      set.push_back("experiment.seeds=[" + std::to_string(*seed) + "]");
      return runGrid(*one, runner::loadExperimentConfig(one->source, set));
    };
  });
}

}  // namespace uabs::cli
