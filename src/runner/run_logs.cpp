#include "uabs/runner/run_logs.hpp"

#include <cmath>
#include <cstdio>

#include "uabs/core/binary_io.hpp"
#include "uabs/env/action.hpp"
#include "uabs/learn/method_registry.hpp"

namespace uabs::runner {

double round3(double x) { return std::round(x * 1000.0) / 1000.0; }

config::Json roundedJson(const config::Json& j) {
  if (j.is_number_float()) return round3(j.get<double>());
  if (!j.is_structured()) return j;
  config::Json out = j;
  for (auto it = out.begin(); it != out.end(); ++it) *it = roundedJson(*it);
  return out;
}

config::Json pointJson(const Vec2& p) { return config::Json::array({round3(p.x()), round3(p.y())}); }

config::Json trajectoryJson(const std::vector<Vec2>& trajectory) {
  config::Json a = config::Json::array();
  for (const auto& p : trajectory) a.push_back(pointJson(p));
  return a;
}

void putContext(config::Json& j, const LineContext& c) {
  j["method"] = c.method;
  j["seed"] = c.seed;
  if (!c.attempt.empty()) j["attempt"] = c.attempt;
}

EpisodeLog::EpisodeLog(const std::filesystem::path& file, LineContext context, TrajectoryLog trajectories, int episodes)
    : out_(file), context_(std::move(context)), trajectories_(trajectories), episodes_(episodes) {}

config::Json sumoReplayDetails(const tasks::TaskInstance& task) {
  if (!task.details.contains("warmup_s")) return config::Json();
  return {{"scenario", task.details.value("scenario", "")}, {"warmup_s", task.details["warmup_s"]}};
}

bool logsTrajectory(TrajectoryLog rule, int episode, int episodes) {
  return rule == TrajectoryLog::All || (rule == TrajectoryLog::FirstLast && (episode == 0 || episode == episodes - 1));
}

void EpisodeLog::beginTask(const tasks::TaskInstance& task) {
  task_ = task.index;
  task_id_ = task.id;
  sumo_ = sumoReplayDetails(task);
}

void EpisodeLog::onEpisode(const learn::EpisodeRecord& r) {
  const env::Experience& e = *r.experience;
  config::Json j;
  putContext(j, context_);
  j["task"] = r.task;
  j["task_id"] = task_id_;
  j["episode"] = r.episode;
  j["packets"] = e.packets();
  j["return"] = round3(r.discounted_return);
  j["coverage"] = round3(e.coverageRatio());
  j["packets_made"] = e.packets_made;
  j["packets_deliverable"] = e.packets_deliverable;
  j["seeds"] = {{"env", r.seeds.env}, {"traffic", r.seeds.traffic}, {"actor", r.seeds.actor}};
  if (!sumo_.is_null()) {  // seeds.traffic is the --seed SUMO ran with (docs/logs.md: re-making the traffic)
    j["sumo"] = sumo_;
    j["sumo"]["seed"] = r.seeds.traffic;
  }
  if (logsTrajectory(trajectories_, r.episode, episodes_)) j["trajectory"] = trajectoryJson(e.trajectory);
  out_.write(j);
}

void ProgressSink::onEpisode(const learn::EpisodeRecord& r) {
  inner_.onEpisode(r);
  report(r.episode, r.experience->packets());
}

void ProgressSink::report(int episode, double packets) {
  if (progress_ == nullptr) return;
  char detail[200];
  std::snprintf(detail, sizeof detail, "%s episode %d/%d packets %.0f", label_.c_str(), episode + 1, episodes_, packets);
  // The time since this worker's previous episode: an episode, or (episode 0) a task end
  // with its meta-update, for the ETA.
  const auto now = std::chrono::steady_clock::now();
  const double gap = timed_ ? std::chrono::duration<double>(now - last_).count() : -1.0;
  last_ = now;
  timed_ = true;
  progress_->advance(detail, key_, gap, episode == 0);
}

StepLog::StepLog(const std::filesystem::path& file, LineContext context) : out_(file), context_(std::move(context)) {}

void StepLog::beginTask(const tasks::TaskInstance& task) {
  task_ = task.index;
  episode_ = -1;
}

void StepLog::onReset(const env::UabsEnv&) { ++episode_; }

namespace {

/// A link's columns (docs/logs.md, steps.jsonl); `sinr`: a co-channel fleet's SINR too.
void putLink(config::Json& j, const radio::LinkSample& l, bool sinr) {
  j["distance_m"] = round3(l.distance_m);
  j["elevation_deg"] = round3(l.elevation_deg);
  j["p_los"] = round3(l.p_los);
  j["los"] = l.los;
  j["path_loss_db"] = round3(l.path_loss_db);
  j["snr_db"] = round3(l.snr_db);
  if (sinr) j["sinr_db"] = round3(l.sinr_db);
  j["covered"] = l.covered;
}

}  // namespace

void StepLog::onStep(const env::UabsEnv& env, int t, int action, int reward) {
  config::Json j;
  putContext(j, context_);
  j["task"] = task_;
  j["episode"] = episode_;
  j["t"] = t + 1;  // the state s[t+1] the step led to
  j["action"] = env::actionName(action);
  j["uabs"] = pointJson(env.uabsPosition());
  j["reward"] = reward;
  if (env.fleet().agents() > 1) j["separation_hovers"] = env.fleet().separationHovers();  // one UABS: as before
  config::Json vehicles = config::Json::array();
  const auto& frame = env.traffic().vehicles();
  const auto& links = env.links();
  const auto& packets = env.packets();
  for (std::size_t g = 0; g < frame.size(); ++g) {
    config::Json v{{"id", env.traffic().name(frame[g].id)}, {"pos", pointJson(frame[g].position)}};
    putLink(v, links[g], false);
    v["packet_made"] = packets.made[g] != 0;
    v["packet_received"] = packets.received[g] != 0;
    vehicles.push_back(std::move(v));
  }
  j["vehicles"] = std::move(vehicles);
  out_.write(j);
}

void StepLog::onReset(const env::FleetEnv&) { ++episode_; }

void StepLog::onStep(const env::FleetEnv& env, int t, std::span<const int> actions) {
  config::Json j;
  putContext(j, context_);
  j["task"] = task_;
  j["episode"] = episode_;
  j["t"] = t + 1;
  j["reward"] = env.fleetReward();  // sum_u r_u[t]
  j["separation_hovers"] = env.separationHovers();
  config::Json uabs = config::Json::array();
  for (int u = 0; u < env.agents(); ++u)
    uabs.push_back({{"action", env::actionName(actions[static_cast<std::size_t>(u)])},
                    {"pos", pointJson(env.agent(u).position)},
                    {"reward", env.reward(u)},
                    {"held", env.agent(u).held}});
  j["uabs"] = std::move(uabs);
  const bool sinr = env.params().fleet.channel == env::FleetChannel::CoChannel;
  const auto& frame = env.traffic().vehicles();
  const auto& server = env.state().server;
  config::Json vehicles = config::Json::array();
  for (std::size_t g = 0; g < frame.size(); ++g) {
    const int s = server[g];
    config::Json links = config::Json::array();
    for (int u = 0; u < env.agents(); ++u) {
      config::Json l;
      putLink(l, env.agent(u).links[g], sinr);
      links.push_back(std::move(l));
    }
    vehicles.push_back({{"id", env.traffic().name(frame[g].id)},
                        {"pos", pointJson(frame[g].position)},
                        {"server", s},
                        {"packet_made", env.state().made[g] != 0},
                        {"packet_received", s >= 0 && env.agent(s).packets.received[g] != 0},
                        {"links", std::move(links)}});
  }
  j["vehicles"] = std::move(vehicles);
  out_.write(j);
}

config::Json taskLine(const LineContext& context, const tasks::TaskInstance& task, const learn::TaskOutcome& o) {
  config::Json j;
  putContext(j, context);
  j["task"] = task.index;
  j["task_id"] = task.id;
  j["episodes"] = o.packets.size();
  j["mean_packets"] = round3(o.meanPackets());
  j["packets"] = o.packets;
  config::Json returns = config::Json::array();
  for (double r : o.returns) returns.push_back(round3(r));
  j["returns"] = returns;
  config::Json coverage = config::Json::array();
  for (double c : o.coverage) coverage.push_back(round3(c));
  j["coverage"] = coverage;
  j["best_episode"] = o.best_episode;
  j["aborted"] = o.aborted;
  if (!o.initial_trajectory.empty()) j["initial_trajectory"] = trajectoryJson(o.initial_trajectory);
  for (const auto& [key, value] : o.extras.items()) j[key] = roundedJson(value);
  j["seconds"] = round3(o.seconds);
  j["description"] = task.description();
  return j;
}

void writeInitialisation(const std::filesystem::path& dir, int task, const Eigen::VectorXd& theta0) {
  makeDirectories(dir);
  char name[32];
  std::snprintf(name, sizeof name, "task_%06d.vec", task);
  writeVectorFile(dir / name, theta0);
}

void saveInitialisation(const LogConfig& log, const std::filesystem::path& folder, int task,
                        const learn::TaskOutcome& outcome) {
  if (log.save_initialisations && outcome.theta0) writeInitialisation(folder / "init", task, *outcome.theta0);
}

void writeMethodsFile(const std::filesystem::path& file, const std::vector<std::string>& methods) {
  config::Json list = config::Json::array();
  for (const auto& name : methods) {
    const learn::MethodInfo& m = *learn::findMethod(name);
    list.push_back({{"name", m.name}, {"label", m.label}, {"colour", m.colour}, {"learns", m.learns}});
  }
  writeFileAtomic(file, list.dump(2) + "\n");
}

}  // namespace uabs::runner
