#pragma once
// The `uabs` subcommands: each registers its options on the app and returns the action to
// run when it is chosen.

#include <CLI/CLI.hpp>
#include <functional>

namespace uabs::cli {

using Action = std::function<int()>;

/// `uabs run` (one method, one seed) and `uabs experiment` (the grid).
void addExperimentCommands(CLI::App& app, Action& action);
/// `uabs preset`, `uabs config`.
void addInfoCommands(CLI::App& app, Action& action);

/// `uabs serve` (the long-running learner).
void addServeCommands(CLI::App& app, Action& action);
/// `uabs live` (the online co-simulation).
void addLiveCommands(CLI::App& app, Action& action);
/// `uabs inspect`.
void addInspectCommands(CLI::App& app, Action& action);

/// SIGINT / SIGTERM set this; long work stops after the current episode.
const std::atomic<bool>& stopFlag();
void installStopHandlers();

}  // namespace uabs::cli
