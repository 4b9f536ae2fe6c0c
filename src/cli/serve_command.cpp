// `uabs serve`: the long-running learner (serve.hpp, docs/service.md).

#include <spdlog/spdlog.h>

#include <iostream>

#include "commands.hpp"
#include "uabs/core/error.hpp"
#include "uabs/service/serve.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/tasks/task_kinds.hpp"

namespace uabs::cli {

namespace {

struct ServeArgs {
  service::ServeOptions o;
  std::string state;
  std::string spool;
  std::string generate;
  std::string method;
  long long seed = -1;
  bool list_kinds = false;
};

}  // namespace

void addServeCommands(CLI::App& app, Action& action) {
  auto a = std::make_shared<ServeArgs>();
  auto* cmd = app.add_subcommand(
      "serve", "long-running learner: take tasks from a generator and a spool folder, adapt, meta-update, checkpoint");
  cmd->add_option("config", a->o.config_source,
                  "a preset name or JSON configuration (default: the state folder's, else urban)");
  cmd->add_option("--state,-s", a->state, "state folder (journal, checkpoints, logs; created if missing)")->required();
  cmd->add_option("--spool", a->spool, "folder users drop task files into (default: <state>/spool)");
  cmd->add_option("--scenario", a->o.scenario, "generator scenario: a .sumocfg or a net (SUMO builds)");
  cmd->add_option("--generate,-K", a->generate,
                  "generator tasks: a count K, 'endless' or 'none' (default: endless with --scenario, else none)");
  cmd->add_option("--method,-m", a->method, "comps (default), transfer or conventional");
  cmd->add_option("--seed", a->seed, "experiment seed (default 0)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--episodes,-N", a->o.episodes, "episodes per task N (overrides experiment.episodes)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--set", a->o.overrides, "override a configuration key, e.g. --set task.horizon_steps=100")
      ->type_name("KEY=VALUE");
  cmd->add_flag("--log-steps", a->o.log_steps, "also write logs/steps.jsonl (per step, per vehicle)");
  cmd->add_option("--realtime", a->o.realtime, "pace steps at F x wall clock (1 = real time; 0 = unpaced)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--gui", a->o.gui, "watch SUMO tasks in sumo-gui (SUMO builds)");
  cmd->add_option("--poll", a->o.poll_s, "seconds between spool scans when idle")->check(CLI::PositiveNumber);
  cmd->add_option("--settle", a->o.settle_s, "take files only once unmodified for this many seconds")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--exit-when-idle", a->o.exit_when_idle, "exit when no task is pending (batch mode)");
  cmd->add_option("--max-tasks", a->o.max_tasks, "exit after this many tasks finished in this run")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--retries", a->o.retries, "re-runs of a task after a simulation failure before it fails")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--list-kinds", a->list_kinds, "list the task kinds of this build and exit");
  cmd->callback([&action, a]() {
    action = [a]() {
      if (a->list_kinds) {
        for (const auto& k : tasks::TaskKinds::standard().kinds()) {
          std::string suffixes;
          for (const auto& s : k.suffixes) suffixes += " " + s;
          std::cout << k.name << ": " << k.doc << (suffixes.empty() ? "" : " (files:" + suffixes + ")") << "\n";
        }
        return 0;
      }
      service::ServeOptions o = a->o;
      o.state = a->state;
      o.spool = a->spool;
      if (!a->generate.empty()) {
        if (a->generate == "endless")
          o.generate = -1;
        else if (a->generate == "none")
          o.generate = 0;
        else {
          try {
            std::size_t used = 0;
            o.generate = std::stoll(a->generate, &used);
            if (used != a->generate.size() || *o.generate < 0) throw std::invalid_argument("");
          } catch (const std::exception&) {
            throw ConfigError("--generate", "", "expected a count, 'endless' or 'none' (got \"" + a->generate + "\")");
          }
        }
      }
      if (!a->method.empty()) {
        if (!learn::isLearner(a->method))
          throw ConfigError("--method", "", "\"" + a->method + "\" is not a learner (the service runs one of the learners of: " +
                                                learn::methodNames() + ")");
        o.method = a->method;
      }
      if (a->seed >= 0) o.seed = static_cast<std::uint64_t>(a->seed);
      o.progress = &std::cerr;
      installStopHandlers();
      o.stop = &stopFlag();
      const auto r = service::runService(o);
      std::cout << "serve: " << r.done << " done, " << r.failed << " failed this run; " << r.tasks_done_total
                << " tasks in the checkpoint" << (r.stopped ? " (stopped by signal)" : "") << "\n";
      return 0;
    };
  });
}

}  // namespace uabs::cli
