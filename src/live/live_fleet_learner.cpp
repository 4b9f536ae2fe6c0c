// The live learner thread's fleet part (live_learner.hpp; fleet.size = U > 1): the window
// replayed by every method's fleet, each learner's fleet adapted on it (learn::FleetLearner
// through runner::FleetTaskRunner, as `uabs experiment` flies a fleet task), the next
// policies checkpointed and handed over.
#include "live_learner.hpp"
#include "uabs/env/fleet_env.hpp"
#include "uabs/runner/run_logs.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/traffic/trace.hpp"

namespace uabs::live {

using config::Json;

const FleetFlying& LiveLearner::fleetFlyingFor(int version) const {
  auto it = fleet_history_.lower_bound(version);
  if (it == fleet_history_.end()) it = std::prev(fleet_history_.end());
  return it->second;
}

Json LiveLearner::replayFleet(const FleetFlying& flying, const WindowTask& w, const env::TaskParams& params) const {
  traffic::TraceReplay traffic(w.trace);  // one replay for every method
  env::FleetEnv env(params, traffic);
  Json methods = Json::object();
  for (std::size_t k = 0; k < c_.fleet->size(); ++k) {
    const auto actor = c_.fleet->actor(k, flying, c_.config->live.argmax);
    const std::vector<env::Experience> e = env::runFleetEpisode(env, *c_.encoder, *actor, w.seeds);
    double packets = 0.0;
    Json uabs = Json::array();
    for (const auto& x : e) {
      packets += x.packets();
      uabs.push_back(x.packets());
    }
    methods[c_.fleet->at(k).method()] =
        Json{{"packets", packets}, {"coverage", runner::round3(env::fleetServedRatio(e))}, {"uabs", uabs}};
  }
  return methods;
}

std::optional<Json> LiveLearner::learnFleetWindow(const WindowTask& w, const tasks::TaskInstance& task, int& flew_version) {
  flew_version = fleetFlyingFor(w.policy_version).version;
  Json methods = replayFleet(fleetFlyingFor(w.policy_version), w, task.params);
  for (std::size_t k = 0; k < c_.fleet->size(); ++k) {
    if (!fleet_runners_[k]) continue;
    auto& m = c_.fleet->at(k);
    const runner::FleetTaskResult r =
        fleet_runners_[k]->run(m, task, *c_.encoder, c_.seed, m.method() + " window " + std::to_string(w.window));
    const learn::FleetTaskOutcome& out = r.outcome;
    if (out.aborted) return std::nullopt;
    const auto& fleet = out.fleet_packets;
    auto& line = methods[m.method()];
    line["learned"] = Json{{"mean_packets", runner::round3(out.meanPackets())},
                           {"last_packets", fleet.empty() ? 0.0 : fleet.back()},
                           {"seconds", runner::round3(out.seconds)},
                           {"bytes_exchanged", out.bytes_exchanged}};
    for (const auto& [key, value] : out.extras.items()) line[key] = runner::roundedJson(value);
  }
  return methods;
}

service::CheckpointInfo LiveLearner::handOverFleet(int i, const WindowTask& w) {
  FleetFlying next = c_.fleet->flying(i + 1, c_.config->live.handover);
  c_.fleet->setFlying(next);
  const service::CheckpointInfo info =
      service::commitCheckpoint(c_.state, *c_.fleet, i + 1, i + 1, w.window, "window-" + std::to_string(w.window));
  fleet_history_[i + 1] = next;
  while (fleet_history_.size() > 1 && fleet_history_.begin()->first < w.policy_version)
    fleet_history_.erase(fleet_history_.begin());
  auto actor = c_.fleet->actor(0, next, c_.config->live.argmax);
  std::lock_guard lock(mutex_);
  fleet_handover_ = std::move(actor);
  handover_version_ = i + 1;
  return info;
}

}  // namespace uabs::live
