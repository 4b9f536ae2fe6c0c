// The one task runner: traffic and environment for the task, logs and observers around
// the method's episode loop.

#include "uabs/runner/task_runner.hpp"

#include "uabs/runner/pacer.hpp"

namespace uabs::runner {

TaskRunner::TaskRunner(TaskRunnerOptions options)
    : o_(std::move(options)),
      episodes_(o_.episodes_file, o_.context, o_.trajectories, o_.episodes),
      sink_(episodes_, o_.progress, o_.context.method, o_.episodes) {
  if (o_.steps_file) steps_ = std::make_unique<StepLog>(*o_.steps_file, o_.context);
}

learn::TaskOutcome TaskRunner::run(learn::Method& method, const tasks::TaskInstance& task,
                                   const env::StateEncoder& encoder, std::uint64_t seed, const std::string& label) {
  const auto traffic = task.traffic->make();
  env::UabsEnv env(task.params, *traffic);
  if (o_.stop != nullptr && o_.stop->load()) {
    learn::TaskOutcome none;
    none.aborted = true;
    return none;
  }
  episodes_.beginTask(task);
  if (steps_) steps_->beginTask(task);
  sink_.setLabel(label);
  std::unique_ptr<Pacer> pacer;
  if (o_.realtime > 0 && !o_.live_view) pacer = std::make_unique<Pacer>(o_.realtime, task.params.step_s);
  ObserverList observers;
  observers.add(steps_.get());
  observers.add(pacer.get());
  if (o_.live_view) observers.add(&live_view_);

  learn::TaskRun run;
  run.index = task.index;
  run.env = &env;
  run.encoder = &encoder;
  run.episodes = o_.episodes;
  run.seed = seed;
  run.traffic_seed = [&task](int n) { return task.trafficSeed(n); };
  run.sink = &sink_;
  run.observer = observers.empty() ? nullptr : &observers;
  run.stop = o_.stop;
  run.initial_rollout = o_.initial_rollout;
  return method.runTask(run);
}

}  // namespace uabs::runner
