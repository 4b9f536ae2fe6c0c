#pragma once
/// \file setup.hpp
/// Building a run's pieces from its configuration (used by experiments, the service and
/// the live mode): a method (by its registered name), the task runner's options, the
/// state encoder, the task stream.

#include <filesystem>
#include <memory>
#include <string>

#include "uabs/env/state_encoder.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/runner/experiment_config.hpp"
#include "uabs/runner/task_runner.hpp"
#include "uabs/tasks/task.hpp"

namespace uabs::runner {

/// What method `method` is built from: the network, gamma (reinforce.discount) and the
/// configuration sections its registry entry names (MethodInfo::settings); an unregistered
/// name (the live learner set) gets none.
learn::MethodSetup methodSetup(const ExperimentConfig& config, const std::string& method, std::uint64_t seed,
                               int input_dim, const std::filesystem::path& store_folder);

/// What every task runner of a command starts from: N (episodesPerTask), the logs in
/// `folder` (episodes.jsonl; steps.jsonl when log.steps), log.trajectories and
/// log.initial_rollout, and `context`. The live learner writes no step log (the live
/// flight's is live/steps.jsonl) and no initial rollout. The caller adds what is its own:
/// the live view, pacing, progress, the stop flag.
TaskRunnerOptions taskRunnerOptions(const ExperimentConfig& config, Command command,
                                    const std::filesystem::path& folder, LineContext context);

/// The encoder of a configuration.
std::unique_ptr<env::StateEncoder> makeConfiguredEncoder(const ExperimentConfig& config);

/// The task stream of a configuration (its scenario kind's, from the task-kind registry).
/// `work` is a folder for derived files (traces, the SUMO task file).
std::unique_ptr<tasks::TaskStream> makeTaskStream(const ExperimentConfig& config, const std::filesystem::path& work);

}  // namespace uabs::runner
