// `uabs preset` and `uabs config`.

#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "uabs/runner/experiment_config.hpp"
#include "uabs/runner/presets.hpp"

namespace uabs::cli {

void addInfoCommands(CLI::App& app, Action& action) {
  auto name = std::make_shared<std::string>();
  auto list = std::make_shared<bool>(false);
  auto* preset = app.add_subcommand("preset", "print a preset's configuration, every key (a starting point for your own; null radio constants follow the environment)");
  preset->add_option("name", *name, "preset name");
  preset->add_flag("--list", *list, "list the presets");
  preset->callback([&action, name, list]() {
    action = [name, list]() {
      if (*list || name->empty()) {
        for (const auto& n : runner::presetNames()) std::cout << n << "\n";
        return 0;
      }
      std::cout << runner::presetFileJson(*name).dump(2) << "\n";  // radio constants: null = from the environment
      return 0;
    };
  });

  auto source = std::make_shared<std::string>();
  auto describe = std::make_shared<bool>(false);
  auto* cfg = app.add_subcommand("config", "check a configuration and print it resolved, or describe every key");
  cfg->add_option("config", *source, "a preset name or a JSON configuration file");
  cfg->add_flag("--describe", *describe, "list every configuration key with its default, allowed values and meaning");
  cfg->callback([&action, source, describe]() {
    action = [source, describe]() {
      if (*describe) {
        const runner::ExperimentConfig defaults;
        for (const auto& row : config::describe(defaults)) {
          std::cout << row.key << " = " << row.default_value;
          if (!row.allowed.empty()) std::cout << "   (" << row.allowed << ")";
          std::cout << "\n    " << row.doc << "\n";
        }
        return 0;
      }
      if (source->empty()) {
        std::cerr << "give a configuration (or --describe)\n";
        return 2;
      }
      std::cout << runner::resolvedJson(runner::loadExperimentConfig(*source)).dump(2) << "\n";
      return 0;
    };
  });
}

}  // namespace uabs::cli
