// `uabs inspect`: summary of a service state folder or a run's logs (inspect.hpp).

#include <iostream>

#include "commands.hpp"
#include "uabs/service/checkpoint.hpp"
#include "uabs/service/inspect.hpp"
#include "uabs/service/serve.hpp"

namespace uabs::cli {

void addInspectCommands(CLI::App& app, Action& action) {
  struct Args {
    std::string path;
    std::string csv;
    std::string episodes_csv;
    bool json = false;
    bool check = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("inspect", "summarise a service state folder or a tasks.jsonl / episodes.jsonl");
  cmd->add_option("path", a->path, "state folder, log folder or log file")->required();
  cmd->add_option("--csv", a->csv, "write one row per task (completed attempts only) to this CSV file");
  cmd->add_option("--episodes-csv", a->episodes_csv, "write one row per episode (completed attempts only)");
  cmd->add_flag("--json", a->json, "print the summary as JSON");
  cmd->add_flag("--check", a->check, "load the checkpoint into a learner (exit 1 if it does not load)");
  cmd->callback([&action, a]() {
    action = [a]() {
      const auto data = service::inspect(a->path);
      if (a->json)
        std::cout << data.summary.dump(2) << "\n";
      else
        std::cout << service::formatSummary(data);
      if (!a->csv.empty()) service::writeTasksCsv(data, a->csv);
      if (!a->episodes_csv.empty()) service::writeEpisodesCsv(data, a->episodes_csv);
      if (a->check) {
        const auto method = service::loadServiceMethod(a->path);
        const auto init = method->nextInitialisation();
        std::cout << "checkpoint loads: method " << method->name() << ", initialisation "
                  << (init ? std::to_string(init->size()) + " parameters" : std::string("not yet drawn")) << "\n";
      }
      return 0;
    };
  });
}

}  // namespace uabs::cli
