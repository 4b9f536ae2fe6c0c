// A run's method, encoder and task stream from its configuration.

#include "uabs/runner/setup.hpp"

#include "uabs/core/error.hpp"
#include "uabs/tasks/task_kinds.hpp"

namespace uabs::runner {

learn::MethodSetup methodSetup(const ExperimentConfig& config, const std::string& method, std::uint64_t seed,
                               int input_dim, const std::filesystem::path& store_folder) {
  learn::MethodSetup setup;
  setup.method = method;
  setup.input_dim = input_dim;
  setup.policy = config.policy;
  setup.discount = config.reinforce.discount;
  if (const learn::MethodInfo* info = learn::findMethod(method); info != nullptr && !info->settings.empty()) {
    const config::Json all = config::toJson(config);
    for (const auto& name : info->settings) {
      if (!all.contains(name))
        throw Error("method " + method + " reads the configuration section \"" + name + "\", which it has not");
      setup.settings[name] = all[name];
    }
  }
  setup.seed = seed;
  setup.store_folder = store_folder;
  return setup;
}

TaskRunnerOptions taskRunnerOptions(const ExperimentConfig& config, Command command, const std::filesystem::path& folder,
                                    LineContext context) {
  const bool live = command == Command::Live;
  TaskRunnerOptions o;
  o.episodes_file = folder / "episodes.jsonl";
  if (config.log.steps && !live) o.steps_file = folder / "steps.jsonl";
  o.context = std::move(context);
  o.trajectories = config.log.trajectories;
  o.episodes = episodesPerTask(config, command);
  o.initial_rollout = config.log.initial_rollout && !live;
  return o;
}

std::unique_ptr<env::StateEncoder> makeConfiguredEncoder(const ExperimentConfig& config) {
  return env::makeEncoder(config.encoder, config.fleet.size);
}

std::unique_ptr<tasks::TaskStream> makeTaskStream(const ExperimentConfig& config, const std::filesystem::path& work) {
  const ExperimentConfig c = withRunFolder(config, work.string());
  const env::TaskParams task = taskParams(c, Command::Experiment);
  tasks::StreamContext context;
  context.scenario = &c.scenario;
  context.task = &task;
  context.tasks = c.experiment.tasks;
  return tasks::TaskKinds::standard().stream(context);
}

}  // namespace uabs::runner
