// TaskInstance: the SUMO seed of an episode and the task's description for the logs; a
// stream's description for tasks.json.

#include "uabs/tasks/task.hpp"

#include "uabs/core/rng.hpp"
#include "uabs/traffic/sumo_config.hpp"

namespace uabs::tasks {

std::uint64_t TaskInstance::trafficSeed(int episode) const {
  const std::uint64_t s = fixed_traffic ? traffic_seed : deriveSeed(traffic_seed, static_cast<std::uint64_t>(episode));
  // The seed SUMO is started with (its --seed is an int); the factories pass it on as given.
  return traffic::sumoSeedFor(traffic::SumoSeedPolicy::Given, 0, s);
}

nlohmann::ordered_json TaskInstance::description() const {
  nlohmann::ordered_json j;
  j["kind"] = kind;
  for (auto it = details.begin(); it != details.end(); ++it) j[it.key()] = it.value();
  if (ground_users) j["G"] = *ground_users;
  if (penetration_rate) j["penetration_rate"] = *penetration_rate;
  j["uabs_start"] = params.uabs.start;
  if (params.fleet.size > 1) j["fleet_starts"] = params.fleet.starts;  // UABS 1..U-1 (one UABS: as before)
  j["p_msg"] = params.p_msg;
  return j;
}

nlohmann::ordered_json streamDescription(const TaskStream& stream) {
  nlohmann::ordered_json tasks = nlohmann::ordered_json::array();
  for (int i = 0; i < stream.size(); ++i) {
    const TaskInstance t = stream.task(i);
    nlohmann::ordered_json d = t.description();
    d["index"] = i;
    d["id"] = t.id;
    d["fixed_traffic"] = t.fixed_traffic;
    d["traffic_seed"] = t.traffic_seed;
    tasks.push_back(d);
  }
  return tasks;
}

}  // namespace uabs::tasks
