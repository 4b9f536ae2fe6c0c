// The task runner of a fleet: the fleet environment of the task, the learner's episode
// loop (learn::FleetLearner), the fleet's episode lines and progress.

#include "uabs/runner/fleet_task_runner.hpp"

#include <algorithm>

#include "uabs/env/fleet_env.hpp"
#include "uabs/runner/pacer.hpp"

namespace uabs::runner {

namespace {

config::Json rounded(const std::vector<double>& v) {
  config::Json a = config::Json::array();
  for (double x : v) a.push_back(round3(x));
  return a;
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

}  // namespace

FleetTaskRunner::FleetTaskRunner(TaskRunnerOptions options, double discount)
    : o_(std::move(options)),
      discount_(discount),
      episodes_(o_.episodes_file),
      progress_(no_sink_, o_.progress, o_.context.method, o_.episodes) {
  if (o_.steps_file) steps_ = std::make_unique<StepLog>(*o_.steps_file, o_.context);
}

FleetTaskResult FleetTaskRunner::run(learn::FleetLearner& method, const tasks::TaskInstance& task,
                                     const env::StateEncoder& encoder, std::uint64_t seed, const std::string& label) {
  FleetTaskResult result;
  if (o_.stop != nullptr && o_.stop->load()) {
    result.outcome.aborted = true;
    return result;
  }
  const auto traffic = task.traffic->make();
  env::FleetEnv env(task.params, *traffic);
  task_ = task.index;
  task_id_ = task.id;
  sumo_ = sumoReplayDetails(task);
  progress_.setLabel(label);
  result.coverage.resize(static_cast<std::size_t>(env.agents()));
  result.served_by.resize(static_cast<std::size_t>(env.agents()));

  learn::FleetTaskRun run;
  run.index = task.index;
  run.env = &env;
  run.encoder = &encoder;
  run.episodes = o_.episodes;
  run.seed = seed;
  run.traffic_seed = [&task](int n) { return task.trafficSeed(n); };
  run.stop = o_.stop;
  std::unique_ptr<Pacer> pacer;  // --realtime, as TaskRunner paces one UABS
  if (o_.realtime > 0 && !o_.live_view) pacer = std::make_unique<Pacer>(o_.realtime, task.params.step_s);
  if (steps_) steps_->beginTask(task);
  FleetObserverList observers;
  observers.add(steps_.get());
  observers.add(o_.live_view ? static_cast<env::FleetObserver*>(&live_view_) : pacer.get());
  if (!observers.empty()) run.observer = &observers;
  run.on_episode = [&](int n, const std::vector<env::Experience>& e) {
    logEpisode(n, e, learn::episodeSeeds(seed, task.index, n, task.trafficSeed(n)), result);
  };
  result.outcome = method.runTask(run);
  return result;
}

void FleetTaskRunner::logEpisode(int n, const std::vector<env::Experience>& e, const env::EpisodeSeeds& seeds,
                                 FleetTaskResult& result) {
  config::Json j;
  putContext(j, o_.context);
  j["task"] = task_;
  j["task_id"] = task_id_;
  j["episode"] = n;
  double packets = 0.0, ret = 0.0;
  std::int64_t deliverable = 0, held = 0;
  config::Json uabs = config::Json::array();
  for (std::size_t u = 0; u < e.size(); ++u) {
    const env::Experience& x = e[u];
    const double r = env::discountedReturn(x.rewards, discount_);
    packets += x.packets();
    ret += r;
    deliverable += x.packets_deliverable;
    held += x.held_steps;
    result.coverage[u].push_back(x.coverageRatio());
    result.served_by[u].push_back(x.servedRatio());
    config::Json line{{"packets", x.packets()},
                      {"return", round3(r)},
                      {"coverage", round3(x.coverageRatio())},
                      {"served", round3(x.servedRatio())},
                      {"packets_deliverable", x.packets_deliverable},
                      {"separation_hovers", x.held_steps}};
    if (logsTrajectory(o_.trajectories, n, o_.episodes)) line["trajectory"] = trajectoryJson(x.trajectory);
    uabs.push_back(std::move(line));
  }
  const double served = env::fleetServedRatio(e);
  result.returns.push_back(ret);
  result.served.push_back(served);
  result.held.push_back(held);
  j["packets"] = packets;
  j["return"] = round3(ret);
  j["coverage"] = round3(served);  // a fleet's coverage: the GUE-steps some UABS serves
  j["packets_made"] = e.empty() ? 0 : e.front().packets_made;  // every GUE's, the same for every UABS
  j["packets_deliverable"] = deliverable;
  j["separation_hovers"] = held;
  j["seeds"] = {{"env", seeds.env}, {"traffic", seeds.traffic}, {"actor", seeds.actor}};
  if (!sumo_.is_null()) {
    j["sumo"] = sumo_;
    j["sumo"]["seed"] = seeds.traffic;
  }
  j["uabs"] = std::move(uabs);
  episodes_.write(j);
  progress_.report(n, packets);
}

config::Json fleetTaskLine(const LineContext& context, const tasks::TaskInstance& task, const FleetTaskResult& r) {
  const learn::FleetTaskOutcome& o = r.outcome;
  config::Json j;
  putContext(j, context);
  j["task"] = task.index;
  j["task_id"] = task.id;
  j["episodes"] = o.fleet_packets.size();
  j["mean_packets"] = round3(o.meanPackets());
  j["packets"] = o.fleet_packets;
  j["returns"] = rounded(r.returns);
  j["coverage"] = rounded(r.served);
  j["best_episode"] = o.bestEpisode();
  j["aborted"] = o.aborted;
  j["separation_hovers"] = r.held;
  j["bytes_exchanged"] = o.bytes_exchanged;
  config::Json uabs = config::Json::array();
  const std::vector<Vec2> starts = task.params.fleetStarts();
  for (std::size_t u = 0; u < o.packets.size(); ++u) {
    uabs.push_back({{"start", pointJson(starts.at(u))},
                    {"mean_packets", round3(mean(o.packets[u]))},
                    {"packets", o.packets[u]},
                    {"best_episode", o.best_episode.empty() ? 0 : o.best_episode[u]},
                    {"coverage", rounded(r.coverage[u])},
                    {"served", rounded(r.served_by[u])}});
  }
  j["uabs"] = std::move(uabs);
  for (const auto& [key, value] : o.extras.items()) j[key] = roundedJson(value);
  j["seconds"] = round3(o.seconds);
  j["description"] = task.description();
  return j;
}

void saveFleetInitialisations(const LogConfig& log, const std::filesystem::path& folder, int task,
                              const learn::FleetTaskOutcome& outcome) {
  if (!log.save_initialisations) return;
  for (std::size_t u = 0; u < outcome.theta0.size(); ++u)
    writeInitialisation(folder / "init" / ("uabs_" + std::to_string(u)), task, outcome.theta0[u]);
}

}  // namespace uabs::runner
