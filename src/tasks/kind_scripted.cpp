// Task kind "scripted": ground vehicles on polyline paths at constant speeds from given
// start steps (a spool file; traffic::ScriptedTraffic moves them).

#include <cmath>

#include "uabs/core/error.hpp"
#include "uabs/tasks/task_kinds.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace uabs::tasks {

namespace {

using config::Json;

struct VehicleSpec {
  std::string name;
  std::vector<std::array<double, 2>> path;
  double speed_mps = 10.0;
  int start_step = 1;

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("name", name, any(), "vehicle name (default veh<k>)");
    v("path", path, any(), "P_g: at least two points [[x, y], ...] [m]");
    v("speed_mps", speed_mps, positive(), "v_g [m/s]");
    v("start_step", start_step, between(0, 100000000), "t_g: the step it appears");
  }
  template <class R>
  void validate(const R& r) const {
    if (path.size() < 2) r.failField("path", "needs at least two points (got " + std::to_string(path.size()) + ")");
    for (const auto& p : path)
      if (!std::isfinite(p[0]) || !std::isfinite(p[1])) r.failField("path", "points must be finite numbers");
  }
};

struct ScriptedTaskFile {
  std::string kind;
  std::string id;
  Json task;
  std::vector<VehicleSpec> vehicles;

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("kind", kind, any(), "scripted");
    v("id", id, any(), "task name in the logs");
    v("task", task, any(), "partial task parameters over the service's");
    v("vehicles", vehicles, any(), "the ground vehicles: polyline paths, speeds, start steps");
  }
  template <class R>
  void validate(const R& r) const {
    if (vehicles.empty()) r.failField("vehicles", "needs at least one vehicle");
    if (!task.is_null() && !task.is_object()) r.failField("task", "expected a JSON object");
  }
};

TaskInstance loadScripted(const TaskFileContext& c, const Json* body) {
  const std::string file = c.file.string();
  if (body == nullptr) throw ConfigError(file, "", "a scripted task is a JSON file");
  ScriptedTaskFile f;
  config::readConfig(*body, f, c.name);
  TaskInstance t;
  t.params = taskParamsFrom(*c.task, f.task, c.name);
  std::vector<traffic::ScriptedVehicle> vehicles;
  for (std::size_t k = 0; k < f.vehicles.size(); ++k) {
    const auto& s = f.vehicles[k];
    traffic::ScriptedVehicle v;
    v.name = s.name.empty() ? "veh" + std::to_string(k) : s.name;
    for (const auto& p : s.path) v.path.emplace_back(p[0], p[1]);
    v.speed_mps = s.speed_mps;
    v.start_step = s.start_step;
    if (s.start_step > t.params.horizon_steps)
      throw ConfigError(c.name, "vehicles[" + std::to_string(k) + "].start_step",
                        "must be <= task.horizon_steps = " + std::to_string(t.params.horizon_steps) + " (got " +
                            std::to_string(s.start_step) + ")");
    vehicles.push_back(std::move(v));
  }
  t.id = f.id.empty() ? c.name : f.id;
  t.traffic = std::make_shared<traffic::ScriptedTrafficFactory>(vehicles, t.params.step_s);
  t.fixed_traffic = true;
  t.ground_users = static_cast<int>(vehicles.size());
  return t;
}

}  // namespace

TaskKind scriptedKind() {
  return {"scripted", "ground vehicles on polyline paths at constant speeds from given start steps", {}, loadScripted, {}};
}

}  // namespace uabs::tasks
