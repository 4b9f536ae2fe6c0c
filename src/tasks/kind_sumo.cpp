// Task kind "sumo": a task JSON naming a SUMO scenario (.sumocfg or net) with the task's
// traffic parameters (a spool file), and the urban task stream of `scenario.kind = sumo`
// (sumo_stream.cpp). docs/service.md has the file format.

#include <filesystem>

#include "sumo_task.hpp"
#include "uabs/core/error.hpp"
#include "uabs/tasks/task_notes.hpp"
#include "uabs/tasks/task_policy.hpp"

namespace uabs::tasks {

std::unique_ptr<TaskStream> makeSumoStream(const StreamContext& c);

namespace {

namespace fs = std::filesystem;
using config::Json;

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

TaskInstance loadSumoJson(const TaskFileContext& c, const Json* body) {
  if (body == nullptr) throw ConfigError(c.file.string(), "", "a sumo task is a JSON file");
  rejectOperatorOnlyFields(*body, c.name);  // binary, output locations, free SUMO arguments
  // The scenario goes into traffic.sumo before parsing, so that SumoConfig's own checks
  // (which need a scenario) see it.
  Json j = *body;
  if (j.contains("scenario") && j["scenario"].is_string() && (!j.contains("traffic") || j["traffic"].is_object())) {
    const std::string sc = j["scenario"].get<std::string>();
    Json& sumo = j["traffic"]["sumo"];
    if (sumo.is_null()) sumo = Json::object();
    if (sumo.is_object() && !sumo.contains("sumocfg") && !sumo.contains("net_file")) sumo[isNetFile(sc) ? "net_file" : "sumocfg"] = sc;
  }
  SumoTaskFile f;
  f.stream = sumoFileStreamBase(c.scenario);  // the service's SUMO settings, under the file's
  config::readConfig(j, f, c.name);
  auto& sumo = f.stream.traffic.sumo;
  if (!f.scenario.empty()) {
    const fs::path p = fs::path(f.scenario).is_absolute() ? fs::path(f.scenario) : c.folder / f.scenario;
    if (!fs::exists(p)) throw ConfigError(c.name, "scenario", "no such file: " + p.string());
    (isNetFile(f.scenario) ? sumo.net_file : sumo.sumocfg) = p.string();
  }
  traffic::resolvePaths(sumo, c.folder);
  noteNetVersion(c.name, sumo, c.work);  // a net from a newer SUMO: warn, and say so if it fails
  f.stream.seed = f.seed.value_or(sumoFileTaskSeed(c));
  return sumoFileTask(c, f.stream, f.task, f.id, traffic::scenarioFile(sumo));
}

}  // namespace

TaskKind sumoKind() {
  return {"sumo", "a SUMO scenario (.sumocfg or net) with the task's traffic parameters (JSON)", {}, loadSumoJson,
          makeSumoStream};
}

}  // namespace uabs::tasks
