#include "uabs/service/task_files.hpp"

#include <algorithm>
#include <cctype>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace uabs::service {

namespace fs = std::filesystem;
using config::Json;

bool endsWith(const std::string& name, const std::string& suffix) {
  if (name.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), name.rbegin(), [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
  });
}

env::TaskParams taskParamsFrom(const env::TaskParams& base, const Json& overrides, const std::string& file) {
  env::TaskParams p = base;
  if (overrides.is_null()) return p;
  config::readConfig(overrides, p, file, "task");
  return p;
}

namespace {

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

struct ToyTaskFile {
  std::string kind;
  std::string id;
  Json task;
  bool clockwise = true;
  std::optional<env::ToyConfig> toy;

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("kind", kind, any(), "toy");
    v("id", id, any(), "task name in the logs");
    v("task", task, any(), "partial task parameters over the service's");
    v("clockwise", clockwise, any(), "GUEs go clockwise (true) or counter-clockwise");
    v("toy", toy, any(), "toy GUEs; null = the service configuration's scenario.toy");
  }
  template <class R>
  void validate(const R& r) const {
    if (!task.is_null() && !task.is_object()) r.failField("task", "expected a JSON object");
  }
};

std::string defaultId(const TaskFileContext& c, const std::string& id) { return id.empty() ? c.name : id; }

env::TaskInstance loadScripted(const TaskFileContext& c, const Json* body) {
  const std::string file = c.file.string();
  if (body == nullptr) throw ConfigError(file, "", "a scripted task is a JSON file");
  ScriptedTaskFile f;
  config::readConfig(*body, f, c.name);
  env::TaskInstance t;
  t.params = taskParamsFrom(c.config->task, f.task, c.name);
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
  t.id = defaultId(c, f.id);
  t.traffic = std::make_shared<env::ScriptedTrafficFactory>(vehicles, t.params.step_s);
  t.fixed_traffic = true;
  t.description = {{"kind", "scripted"}, {"G", vehicles.size()}, {"uabs_start", t.params.uabs.start}};
  return t;
}

env::TaskInstance loadToy(const TaskFileContext& c, const Json* body) {
  if (body == nullptr) throw ConfigError(c.file.string(), "", "a toy task is a JSON file");
  ToyTaskFile f;
  config::readConfig(*body, f, c.name);
  const env::ToyConfig toy = f.toy.value_or(c.config->scenario.toy);
  env::TaskInstance t;
  t.params = taskParamsFrom(c.config->task, f.task, c.name);
  t.id = defaultId(c, f.id);
  t.traffic = std::make_shared<env::ScriptedTrafficFactory>(env::toyVehicles(toy, t.params.area, f.clockwise), t.params.step_s);
  t.fixed_traffic = true;
  t.description = {{"kind", "toy"},
                   {"direction", f.clockwise ? "clockwise" : "counterclockwise"},
                   {"G", toy.start_steps.size()},
                   {"uabs_start", t.params.uabs.start}};
  return t;
}

TaskKinds makeStandard() {
  TaskKinds k;
  k.add({"toy", "the toy task of Section IV-A (clockwise or counter-clockwise GUEs)", {}, loadToy});
  k.add({"scripted", "ground vehicles on polyline paths at constant speeds from given start steps", {}, loadScripted});
  registerSumoTaskKinds(k);
  return k;
}

}  // namespace

const TaskKinds& TaskKinds::standard() {
  static const TaskKinds kinds = makeStandard();
  return kinds;
}

void TaskKinds::add(TaskKind kind) {
  const auto it = std::find_if(kinds_.begin(), kinds_.end(), [&](const TaskKind& k) { return k.name == kind.name; });
  if (it != kinds_.end())
    *it = std::move(kind);
  else
    kinds_.push_back(std::move(kind));
}

const TaskKind* TaskKinds::find(const std::string& name) const {
  for (const auto& k : kinds_)
    if (k.name == name) return &k;
  return nullptr;
}

std::optional<std::string> TaskKinds::kindOfFile(const std::string& name) const {
  // Longest matching suffix wins (".osm.xml.gz" before ".xml.gz").
  const TaskKind* best = nullptr;
  std::size_t best_len = 0;
  for (const auto& k : kinds_)
    for (const auto& s : k.suffixes)
      if (endsWith(name, s) && s.size() > best_len) {
        best = &k;
        best_len = s.size();
      }
  if (best != nullptr) return best->name;
  if (endsWith(name, ".json")) return std::string("json");
  return std::nullopt;
}

bool TaskKinds::isScenarioData(const std::string& name) {
  if (endsWith(name, ".osm.xml") || endsWith(name, ".osm.xml.gz")) return false;
  return endsWith(name, ".xml") || endsWith(name, ".xml.gz");
}

env::TaskInstance TaskKinds::load(const TaskFileContext& c) const {
  const auto kind = kindOfFile(c.name);
  if (!kind) throw ConfigError(c.name, "", "not a task file (no task kind takes this file name)");
  if (*kind != "json") {
    const TaskKind* k = find(*kind);
    env::TaskInstance t = k->load(c, nullptr);
    t.description["kind"] = k->name;
    return t;
  }
  std::string text;
  try {
    text = readFile(c.file);
  } catch (const IoError& e) {
    throw ConfigError(c.name, "", std::string("cannot read: ") + e.what());
  }
  const Json body = config::parseJson(text, c.name);
  if (!body.is_object()) throw ConfigError(c.name, "", "expected a JSON object at the top level");
  if (!body.contains("kind") || !body["kind"].is_string())
    throw ConfigError(c.name, "kind", "missing: name the task kind (one of: " + [&] {
      std::string s;
      for (const auto& k : kinds_) s += (s.empty() ? "" : ", ") + k.name;
      return s;
    }() + ")");
  const std::string name = body["kind"].get<std::string>();
  const TaskKind* k = find(name);
  if (k == nullptr) {
    std::string s;
    for (const auto& x : kinds_) s += (s.empty() ? "" : ", ") + x.name;
    throw ConfigError(c.name, "kind", "unknown task kind \"" + name + "\" (this build has: " + s + ")");
  }
  return k->load(c, &body);
}

}  // namespace uabs::service
