#include "uabs/traffic/synthetic_demand.hpp"

#include <algorithm>
#include <sstream>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/traffic/corridors.hpp"

namespace uabs::traffic {

namespace {

std::string areaText(const Area& a) {
  std::ostringstream s;
  s << "[" << a.x_min << ", " << a.x_max << "] x [" << a.y_min << ", " << a.y_max << "] m";
  return s.str();
}

/// The file format of a task stream.
struct TaskStream {
  std::vector<SyntheticTask> tasks;
  template <class V>
  void fields(V& v) {
    v("tasks", tasks, config::any(), "the tasks, in stream order");
  }
};

}  // namespace

AreaEdges::AreaEdges(const NetInfo& net, const Area& area) : area_(area) {
  by_id_.reserve(net.edges.size());
  for (const auto& e : net.edges) {
    by_id_.emplace(e.id, &e);
    if (e.passenger && e.length_m > 0.0 && e.inside(area)) candidates_.push_back(&e);
  }
}

bool AreaEdges::routeInside(const RouteFound& r) const {
  return std::all_of(r.edges.begin(), r.edges.end(), [&](const std::string& id) {
    const auto it = by_id_.find(id);
    return it != by_id_.end() && it->second->inside(area_);
  });
}

SyntheticTask generateSyntheticTask(const NetInfo& net, const Router& route, const SyntheticDemandConfig& config,
                                    std::uint64_t seed, int index, const std::vector<Corridor>* corridors) {
  if (!route) throw Error("synthetic demand: no router given");
  const Area area = config.area.value_or(net.boundary);
  const std::string where = (net.source.empty() ? std::string("net") : net.source) + ": synthetic task " + std::to_string(index);
  if (!area.valid()) throw Error(where + ": operating area " + areaText(area) + " is empty");
  if (config.g_max < config.g_min || config.g_min < 1) throw Error(where + ": need 1 <= g_min <= g_max");

  const AreaEdges edges(net, area);
  const auto& candidates = edges.candidates();
  if (candidates.size() < 2)
    throw Error(where + ": fewer than two passenger edges lie inside the operating area " + areaText(area) +
                " (the net boundary is " + areaText(net.boundary) + ")");

  Rng rng(seed);
  SyntheticTask task;
  task.index = index;
  task.seed = seed;
  task.area = area;
  const auto g = static_cast<int>(rng.uniformInt(static_cast<std::int64_t>(config.g_min), static_cast<std::int64_t>(config.g_max)));
  task.uabs_start = {rng.uniform(area.x_min, area.x_max), rng.uniform(area.y_min, area.y_max)};
  task.p_msg = config.p_msg_max > config.p_msg_min ? rng.uniform(config.p_msg_min, config.p_msg_max) : config.p_msg_min;

  const auto n = static_cast<std::uint64_t>(candidates.size());
  for (int k = 0; k < g; ++k) {
    DemandVehicle v;
    v.id = config.id_prefix + std::to_string(index) + "_" + std::to_string(k);
    v.vtype = config.vtype;
    bool found = false;
    if (corridors != nullptr && !corridors->empty()) {  // conflicting tasks: the corridor's route of this direction
      const RouteFound& r = (*corridors)[static_cast<std::size_t>(k) % corridors->size()].route(index);
      v.from = r.edges.front();
      v.to = r.edges.back();
      v.edges = r.edges;
      found = true;
    }
    for (int attempt = 0; attempt < config.max_tries && !found; ++attempt) {
      const NetEdge* from = candidates[rng.uniformInt(n)];
      const NetEdge* to = candidates[rng.uniformInt(n)];
      if (from == to) continue;
      RouteFound r = route(from->id, to->id);
      if (r.edges.empty() || r.length_m < config.min_route_length_m) continue;
      if (config.routes_inside_area && !edges.routeInside(r)) continue;
      v.from = from->id;
      v.to = to->id;
      v.edges = std::move(r.edges);
      found = true;
    }
    if (!found)
      throw Error(where + ": no route of at least " + std::to_string(config.min_route_length_m) + " m" +
                  (config.routes_inside_area ? " inside the operating area " + areaText(area) : std::string()) +
                  " found for ground user " + std::to_string(k) + " in " + std::to_string(config.max_tries) +
                  " tries (lower min_route_length_m, enlarge the area or set routes_inside_area false)");
    v.max_speed_mps = std::clamp(rng.normal(config.speed_mean_mps, config.speed_std_mps), config.speed_min_mps,
                                 config.speed_max_mps);
    const auto t_g = rng.uniformInt(static_cast<std::int64_t>(config.depart_min_step), static_cast<std::int64_t>(config.depart_max_step));
    v.depart_s = static_cast<double>(t_g) * config.step_s;
    task.demand.vehicles.push_back(std::move(v));
  }
  return task;
}

std::vector<SyntheticTask> generateSyntheticTasks(const NetInfo& net, const Router& route,
                                                  const SyntheticDemandConfig& config, int k, std::uint64_t seed) {
  if (k < 0) throw Error("synthetic demand: the number of tasks must be >= 0");
  std::vector<SyntheticTask> tasks;
  tasks.reserve(static_cast<std::size_t>(k));
  const std::vector<Corridor> corridors =
      config.corridors > 0 ? pickCorridors(net, route, config, config.area.value_or(net.boundary)) : std::vector<Corridor>{};
  for (int i = 0; i < k; ++i)
    tasks.push_back(generateSyntheticTask(net, route, config, deriveSeed(seed, static_cast<std::uint64_t>(i)), i, &corridors));
  return tasks;
}

config::Json demandToJson(const SyntheticDemand& demand) { return config::toJson(demand); }

SyntheticDemand demandFromJson(const config::Json& j, const std::string& file, const std::string& path) {
  SyntheticDemand d;
  config::readConfig(j, d, file, path);
  return d;
}

config::Json tasksToJson(const std::vector<SyntheticTask>& tasks) {
  TaskStream s{tasks};
  return config::toJson(s);
}

std::vector<SyntheticTask> tasksFromJson(const config::Json& j, const std::string& file) {
  TaskStream s;
  config::readConfig(j, s, file);
  return std::move(s.tasks);
}

void writeTasksFile(const std::string& path, const std::vector<SyntheticTask>& tasks) {
  writeFileAtomic(path, tasksToJson(tasks).dump(1) + "\n");
}

std::vector<SyntheticTask> readTasksFile(const std::string& path) { return tasksFromJson(config::loadJsonFile(path), path); }

}  // namespace uabs::traffic
