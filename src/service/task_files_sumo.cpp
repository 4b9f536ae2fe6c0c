// The SUMO task kinds (built when the sumo traffic layer, target uabs_sumo, is present):
//   sumo      a task JSON: a scenario (.sumocfg or net) and the task's traffic parameters
//   sumocfg   a .sumocfg dropped as is: one task of the urban distribution on it
//   osm       an OpenStreetMap extract (.osm, .osm.xml, .osm.xml.gz): netconvert makes a
//             net in the task's work folder, the urban task generator makes the demand
// and the live view and the --scenario generator. docs/service.md has the file formats.

#include <cmath>

#include "uabs/core/error.hpp"
#include "uabs/env/sumo_task_stream.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/service/crash_guard.hpp"
#include "uabs/service/task_files.hpp"
#include "uabs/service/task_policy.hpp"
#include "uabs/traffic/sumo_config.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::service {

namespace fs = std::filesystem;
using config::Json;

namespace {

/// The paper's operating area: 1500 m x 900 m of the city (Section IV-B).
constexpr std::array<double, 2> kPaperArea{1500.0, 900.0};

/// A task JSON of kind "sumo": the fields of a one-task SumoTaskStreamConfig plus the
/// scenario, an id and task parameters.
struct SumoTaskFile {
  std::string kind;
  std::string id;
  Json task;
  std::string scenario;
  std::optional<std::uint64_t> seed;
  traffic::SumoTaskStreamConfig stream;

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("kind", kind, any(), "sumo");
    v("id", id, any(), "task name in the logs");
    v("task", task, any(), "partial task parameters over the service's (a uabs.start given here wins)");
    v("scenario", scenario, any(), "a .sumocfg or a net (.net.xml[.gz]); relative to the spool folder");
    v("seed", seed, any(), "the task's seed (synthetic demand, UABS start); null = derived from its arrival number");
    v("traffic", stream.traffic, any(), "SUMO settings and the task's traffic parameters (penetration_rate, sumo_seed, ...)");
    v("ground_users", stream.ground_users, any(), "synthetic: G generated vehicles; scenario: its own at penetration_rate");
    v("demand", stream.demand, any(), "the synthetic task distribution (G range, speeds, departures, p_msg)");
    v("area_size", stream.area_size, positive(), "[w, h] of an operating area centred in the net; null = [1500, 900]");
  }
  template <class R>
  void validate(const R& r) const {
    if (scenario.empty() && stream.traffic.sumo.sumocfg.empty() && stream.traffic.sumo.net_file.empty())
      r.failField("scenario", "name the scenario: a .sumocfg or a net file");
    if (!task.is_null() && !task.is_object()) r.failField("task", "expected a JSON object");
  }
};

bool isNet(const std::string& f) { return endsWith(f, ".net.xml") || endsWith(f, ".net.xml.gz"); }

/// A TaskInstance from one task of a SUMO stream: the task's area, UABS start (unless
/// `keep_start`) and p_msg (unless `keep_p_msg`) over `params`; its traffic (with the
/// step length of `params`, and sumo-gui when `gui`).
env::TaskInstance instanceOf(const traffic::SumoTask& st, env::TaskParams params, bool keep_start, bool keep_p_msg,
                             bool gui, double realtime) {
  env::TaskInstance t;
  t.params = std::move(params);
  t.params.area = st.task.area;
  if (!keep_start) t.params.uabs.start = st.task.uabs_start;
  if (!keep_p_msg) t.params.p_msg = st.task.p_msg;
  traffic::SumoTrafficConfig tc = st.traffic;
  tc.sumo.step_length_s = t.params.step_s;
  if (gui) {
    tc.sumo.gui.enabled = true;
    tc.sumo.gui.realtime = realtime > 0 ? realtime : 1.0;
  }
  t.traffic = std::make_shared<env::SumoTaskTraffic>(tc, t.params.horizon_steps);
  t.fixed_traffic = tc.seed_policy == traffic::SumoSeedPolicy::Fixed;
  t.traffic_seed = st.task.seed;
  t.description = {{"seed", st.task.seed},
                   {"area", {st.task.area.x_min, st.task.area.y_min, st.task.area.x_max, st.task.area.y_max}},
                   {"uabs_start", t.params.uabs.start},
                   {"p_msg", t.params.p_msg},
                   {"backend", config::enumName(tc.sumo.backend)}};
  if (st.task.demand.vehicles.empty())
    t.description["penetration_rate"] = tc.penetration();
  else
    t.description["G"] = st.task.demand.vehicles.size();
  return t;
}

/// Builds the task from a one-task stream configuration.
env::TaskInstance sumoTask(const TaskFileContext& c, traffic::SumoTaskStreamConfig stream, const Json& task_overrides,
                           const std::string& id, const std::string& kind, const std::string& scenario_label) {
  const env::TaskParams overridden = taskParamsFrom(c.config->task, task_overrides, c.name);
  stream.k = 1;
  if (!stream.area_size && !stream.traffic.area) stream.area_size = kPaperArea;
  stream.traffic.name = c.name;
  if (stream.traffic.sumo.output_dir.empty()) stream.traffic.sumo.output_dir = (c.work / "sumo").string();
  std::vector<traffic::SumoTask> tasks;
  try {
    tasks = traffic::makeSumoTaskStream(stream);
  } catch (const ConfigError&) {
    throw;
  } catch (const SimulationError&) {
    throw;  // SUMO failed while reading or routing: retried with a fresh SUMO, then failed
  } catch (const Error& e) {
    throw ConfigError(c.name, "scenario", e.what());  // e.g. no routable edges for the demand
  }
  if (tasks.empty()) throw ConfigError(c.name, "scenario", "the task generator made no task");
  const bool keep_start = task_overrides.is_object() && task_overrides.contains("uabs") &&
                          task_overrides["uabs"].is_object() && task_overrides["uabs"].contains("start");
  const bool keep_p_msg = task_overrides.is_object() && task_overrides.contains("p_msg");
  env::TaskInstance t = instanceOf(tasks.front(), overridden, keep_start, keep_p_msg, c.gui, c.realtime);
  if (!t.params.area.contains(t.params.uabs.startPosition()))
    throw ConfigError(c.name, "task.uabs.start", "lies outside the operating area of the scenario");
  t.id = id.empty() ? c.name : id;
  t.description["kind"] = kind;
  t.description["scenario"] = scenario_label;
  return t;
}

std::uint64_t taskSeed(const TaskFileContext& c) { return deriveSeed(0x5E9, static_cast<std::uint64_t>(c.seq)); }

env::TaskInstance loadSumoJson(const TaskFileContext& c, const Json* body) {
  if (body == nullptr) throw ConfigError(c.file.string(), "", "a sumo task is a JSON file");
  rejectOperatorOnlyFields(*body, c.name);  // binary, output locations, free SUMO arguments
  // The scenario goes into traffic.sumo before parsing, so that SumoConfig's own checks
  // (which need a scenario) see it.
  Json j = *body;
  if (j.contains("scenario") && j["scenario"].is_string() && (!j.contains("traffic") || j["traffic"].is_object())) {
    const std::string sc = j["scenario"].get<std::string>();
    Json& sumo = j["traffic"]["sumo"];
    if (sumo.is_null()) sumo = Json::object();
    if (sumo.is_object() && !sumo.contains("sumocfg") && !sumo.contains("net_file")) sumo[isNet(sc) ? "net_file" : "sumocfg"] = sc;
  }
  SumoTaskFile f;
  config::readConfig(j, f, c.name);
  auto& sumo = f.stream.traffic.sumo;
  if (!f.scenario.empty()) {
    const fs::path p = fs::path(f.scenario).is_absolute() ? fs::path(f.scenario) : c.folder / f.scenario;
    if (!fs::exists(p)) throw ConfigError(c.name, "scenario", "no such file: " + p.string());
    (isNet(f.scenario) ? sumo.net_file : sumo.sumocfg) = p.string();
  }
  traffic::resolvePaths(sumo, c.folder);
  noteNetVersion(c.name, sumo, c.work);  // a net from a newer SUMO: warn, and say so if it fails
  f.stream.seed = f.seed.value_or(taskSeed(c));
  const std::string label = !sumo.sumocfg.empty() ? sumo.sumocfg : sumo.net_file;
  return sumoTask(c, f.stream, f.task, f.id, "sumo", label);
}

env::TaskInstance loadSumocfg(const TaskFileContext& c, const Json*) {
  traffic::SumoTaskStreamConfig stream;
  stream.traffic.sumo.sumocfg = c.file.string();
  noteNetVersion(c.name, stream.traffic.sumo, c.work);
  stream.seed = taskSeed(c);
  return sumoTask(c, stream, Json(), "", "sumocfg", c.name);
}

env::TaskInstance loadOsm(const TaskFileContext& c, const Json*) {
  const fs::path net = c.work / "net.net.xml.gz";
  try {
    traffic::convertOsm(c.file.string(), net.string(), 600.0);
  } catch (const SimulationError& e) {
    throw ConfigError(c.name, "", std::string("netconvert rejected this OpenStreetMap file: ") + e.what());
  }
  traffic::SumoTaskStreamConfig stream;
  stream.traffic.sumo.net_file = net.string();
  stream.seed = taskSeed(c);
  env::TaskInstance t = sumoTask(c, stream, Json(), "", "osm", c.name);
  t.description["net"] = net.string();
  return t;
}

/// The --scenario generator: the urban distribution on one scenario, in chunks of 50
/// tasks (task g is task g % 50 of chunk g / 50, seeded deriveSeed(seed, chunk)), each
/// chunk generated once and kept in the work folder.
class ScenarioGenerator final : public env::TaskStream {
 public:
  ScenarioGenerator(const ExperimentConfig& config, std::string scenario, long long tasks, std::uint64_t seed,
                    fs::path work, bool gui, double realtime)
      : config_(config),
        scenario_(std::move(scenario)),
        tasks_(tasks),
        seed_(seed),
        work_(std::move(work)),
        gui_(gui),
        realtime_(realtime) {}
  int size() const override { return tasks_ < 0 ? 1000000000 : static_cast<int>(tasks_); }
  env::TaskInstance task(int g) const override {
    constexpr int kChunk = 50;
    const int chunk = g / kChunk;
    traffic::SumoTaskStreamConfig stream;
    (isNet(scenario_) ? stream.traffic.sumo.net_file : stream.traffic.sumo.sumocfg) = scenario_;
    stream.k = kChunk;
    stream.seed = deriveSeed(seed_, static_cast<std::uint64_t>(chunk));
    stream.area_size = kPaperArea;
    stream.tasks_file = (work_ / ("generator-chunk-" + std::to_string(chunk) + ".json")).string();
    stream.traffic.sumo.output_dir = (work_ / "sumo").string();
    makeDirectories(work_);
    auto all = traffic::makeSumoTaskStream(stream);
    env::TaskInstance t = instanceOf(all.at(static_cast<std::size_t>(g % kChunk)), config_.task, false, false, gui_,
                                     realtime_);
    t.id = fs::path(scenario_).filename().string() + "-" + std::to_string(g);
    t.description["kind"] = "sumo";
    t.description["scenario"] = scenario_;
    return t;
  }

 private:
  ExperimentConfig config_;
  std::string scenario_;
  long long tasks_;
  std::uint64_t seed_;
  fs::path work_;
  bool gui_;
  double realtime_;
};

}  // namespace

bool registerSumoTaskKinds(TaskKinds& kinds) {
  kinds.add({"sumo", "a SUMO scenario (.sumocfg or net) with the task's traffic parameters (JSON)", {}, loadSumoJson});
  kinds.add({"sumocfg", "a .sumocfg: one task of the urban distribution on it", {".sumocfg"}, loadSumocfg});
  kinds.add({"osm", "an OpenStreetMap extract: netconvert makes the net, the task generator the demand",
             {".osm", ".osm.xml", ".osm.xml.gz", ".osm.gz"}, loadOsm});
  return true;
}

std::unique_ptr<env::TaskStream> makeScenarioGenerator(const ExperimentConfig& config, const std::string& scenario,
                                                       long long tasks, std::uint64_t seed, const fs::path& work, bool gui,
                                                       double realtime) {
  if (!fs::exists(scenario)) throw ConfigError("--scenario", "", "no such file: " + scenario);
  return std::make_unique<ScenarioGenerator>(config, fs::absolute(scenario).string(), tasks, seed, work, gui, realtime);
}

}  // namespace uabs::service
