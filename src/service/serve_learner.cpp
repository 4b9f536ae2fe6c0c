// The service's learner and a task's N episodes through it, one UABS or a fleet
// (serve_learner.hpp).

#include "serve_learner.hpp"

#include "uabs/core/progress.hpp"
#include "uabs/runner/run_logs.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/runner/task_runner.hpp"
#include "uabs/service/checkpoint.hpp"

namespace uabs::service {

namespace fs = std::filesystem;
using runner::Command;

int ServedTask::bestEpisode() const { return is_fleet ? fleet.outcome.bestEpisode() : one.best_episode; }

double ServedTask::meanPackets() const { return is_fleet ? fleet.outcome.meanPackets() : one.meanPackets(); }

config::Json ServedTask::line(const runner::LineContext& context, const tasks::TaskInstance& task) const {
  return is_fleet ? runner::fleetTaskLine(context, task, fleet) : runner::taskLine(context, task, one);
}

void ServedTask::saveInitialisations(const runner::LogConfig& log, const fs::path& folder, int index) const {
  if (is_fleet)
    runner::saveFleetInitialisations(log, folder, index, fleet.outcome);
  else
    runner::saveInitialisation(log, folder, index, one);
}

ServeLearner::ServeLearner(const Settings& settings, const ServeOptions& options, fs::path state)
    : settings_(settings),
      o_(options),
      state_(std::move(state)),
      encoder_(runner::makeConfiguredEncoder(settings.config)) {}

void ServeLearner::rebuild() {
  fleet_ = nullptr;
  method_.reset();
  const auto current = currentCheckpoint(state_);
  restoreStore(state_, current);
  method_ = makeServiceMethod(settings_, encoder_->dim(), state_ / "store");
  if (current) loadCheckpoint(*current, *method_);
  fleet_ = dynamic_cast<learn::FleetMethod*>(method_.get());
}

ServedTask ServeLearner::run(const tasks::TaskInstance& task, const runner::LineContext& context,
                             const std::string& label) {
  runner::TaskRunnerOptions ro = runner::taskRunnerOptions(settings_.config, Command::Serve, state_ / "logs", context);
  if (o_.log_steps) ro.steps_file = state_ / "logs" / "steps.jsonl";
  ro.live_view = o_.gui;
  ro.realtime = o_.realtime;
  std::unique_ptr<Progress> progress;
  if (o_.progress != nullptr) progress = std::make_unique<Progress>("serve", ro.episodes, *o_.progress, 2.0);
  ro.progress = progress.get();
  ro.stop = o_.stop;
  ServedTask out;
  if (fleet_ == nullptr) {
    runner::TaskRunner one(ro);
    out.one = one.run(*method_, task, *encoder_, settings_.seed, label);
    return out;
  }
  out.is_fleet = true;
  runner::FleetTaskRunner fleet(ro, method_->setup().discount);
  out.fleet = fleet.run(fleet_->fleet(), task, *encoder_, settings_.seed, label);
  return out;
}

}  // namespace uabs::service
