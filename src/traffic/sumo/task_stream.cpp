// The urban task streams on a SUMO scenario: the K tasks of a stream, the net, the operating area.
#include <algorithm>
#include <filesystem>
#include <optional>

#include "uabs/core/error.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/traffic/sumo_task_stream.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::traffic {

namespace fs = std::filesystem;

namespace {

/// A configuration that only loads the scenario (no ground users, no GUI, no warm-up):
/// for reading the net and routing.
SumoTrafficConfig netOnlyConfig(const SumoConfig& sumo) {
  SumoTrafficConfig t;
  t.sumo = sumo;
  t.sumo.gui = SumoGuiConfig{};
  t.sumo.warmup_s = 0.0;
  t.penetration_rate = 0.0;
  return t;
}

}  // namespace

NetInfo readNetInfo(const SumoConfig& sumo) {
  SumoTraffic src(netOnlyConfig(sumo));
  src.reset(0);
  NetInfo n = src.netInfo();
  src.close();
  return n;
}

std::vector<SyntheticTask> generateSyntheticTasks(const SumoConfig& sumo, const SyntheticDemandConfig& demand, int k,
                                                  std::uint64_t seed) {
  SumoTraffic src(netOnlyConfig(sumo));
  src.reset(0);
  const NetInfo net = src.netInfo();
  const Router router = [&](const std::string& from, const std::string& to) { return src.findRoute(from, to, demand.vtype); };
  auto tasks = generateSyntheticTasks(net, router, demand, k, seed);
  src.close();
  return tasks;
}

Area centredArea(const Area& net, const std::optional<std::array<double, 2>>& size) {
  if (!size) return net;
  const double w = (*size)[0];
  const double h = (*size)[1];
  const Vec2 c = net.center();
  Area a{c.x() - 0.5 * w, c.y() - 0.5 * h, c.x() + 0.5 * w, c.y() + 0.5 * h};
  a.x_min = std::max(a.x_min, net.x_min);
  a.y_min = std::max(a.y_min, net.y_min);
  a.x_max = std::min(a.x_max, net.x_max);
  a.y_max = std::min(a.y_max, net.y_max);
  return a;
}

std::vector<SumoTask> makeSumoTaskStream(const SumoTaskStreamConfig& config) {
  const SumoTrafficConfig& base = config.traffic;
  const std::string where = base.name.empty() ? std::string("task stream") : base.name;
  // The operating area.
  std::optional<Area> area = base.area;
  std::optional<NetInfo> net;
  if (!area || config.ground_users == GroundUsers::Synthetic) {
    const bool need_net = !(config.ground_users == GroundUsers::Synthetic && !config.tasks_file.empty() && fs::exists(config.tasks_file));
    if (need_net || !area) net = readNetInfo(base.sumo);
  }
  if (!area) area = centredArea(net->boundary, config.area_size);
  if (!area->valid()) throw ConfigError("", "area", where + ": the operating area is empty");

  std::vector<SumoTask> out;
  if (config.ground_users == GroundUsers::Synthetic) {
    std::vector<SyntheticTask> tasks;
    if (!config.tasks_file.empty() && fs::exists(config.tasks_file)) {
      tasks = readTasksFile(config.tasks_file);
      if (static_cast<int>(tasks.size()) < config.k)
        throw ConfigError(config.tasks_file, "tasks", "holds " + std::to_string(tasks.size()) + " tasks, the stream needs k = " +
                                                          std::to_string(config.k));
      tasks.resize(static_cast<std::size_t>(config.k));
    } else {
      SyntheticDemandConfig d = config.demand;
      d.area = area;
      // Route with one short simulation (closed again before any task runs).
      SumoTraffic router(netOnlyConfig(base.sumo));
      router.reset(0);
      const Router route = [&](const std::string& from, const std::string& to) { return router.findRoute(from, to, d.vtype); };
      tasks = generateSyntheticTasks(*net, route, d, config.k, config.seed);
      router.close();
      if (!config.tasks_file.empty()) writeTasksFile(config.tasks_file, tasks);
    }
    for (const auto& t : tasks) out.push_back({t, synthesizedTaskConfig(base, t)});
  } else {
    for (int i = 0; i < config.k; ++i) {
      SumoTask st;
      st.task.index = i;
      st.task.seed = deriveSeed(config.seed, static_cast<std::uint64_t>(i));
      st.task.area = *area;
      Rng rng(st.task.seed);
      st.task.uabs_start = {rng.uniform(area->x_min, area->x_max), rng.uniform(area->y_min, area->y_max)};
      const auto& d = config.demand;
      st.task.p_msg = d.p_msg_max > d.p_msg_min ? rng.uniform(d.p_msg_min, d.p_msg_max) : d.p_msg_min;
      st.traffic = base;
      st.traffic.area = *area;
      st.traffic.selection_seed = st.task.seed;
      st.traffic.name = where + " task " + std::to_string(i);
      out.push_back(std::move(st));
    }
  }
  return out;
}

SumoTrafficConfig synthesizedTaskConfig(const SumoTrafficConfig& base, const SyntheticTask& task) {
  SumoTrafficConfig c = base;
  c.demand = task.demand;
  c.area = task.area;
  c.selection_seed = task.seed;
  c.name = (base.name.empty() ? std::string("synthetic") : base.name) + " task " + std::to_string(task.index);
  return c;
}

}  // namespace uabs::traffic
