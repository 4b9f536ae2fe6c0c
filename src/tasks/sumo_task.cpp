// The one conversion SUMO task -> TaskInstance, and the part the SUMO file kinds share.

#include "sumo_task.hpp"

#include "uabs/core/error.hpp"
#include "uabs/core/rng.hpp"

namespace uabs::tasks {

using config::Json;

bool isNetFile(const std::string& f) { return endsWith(f, ".net.xml") || endsWith(f, ".net.xml.gz"); }

TaskInstance sumoTaskInstance(const traffic::SumoTask& st, env::TaskParams params, const SumoTaskOptions& o) {
  TaskInstance t;
  t.kind = "sumo";
  t.params = std::move(params);
  t.params.area = st.task.area;
  if (!o.keep_start) t.params.uabs.start = st.task.uabs_start;
  if (!o.keep_p_msg) t.params.p_msg = st.task.p_msg;
  traffic::SumoTrafficConfig tc = st.traffic;
  tc.sumo.step_length_s = t.params.step_s;
  if (o.gui) {
    tc.sumo.gui.enabled = true;
    tc.sumo.gui.realtime = o.realtime > 0 ? o.realtime : 1.0;
  }
  const traffic::SumoSeedPolicy configured = tc.seed_policy;
  t.fixed_traffic = configured == traffic::SumoSeedPolicy::Fixed;
  t.traffic_seed = tc.sumo_seed;
  tc.seed_policy = traffic::SumoSeedPolicy::Given;
  t.traffic = std::make_shared<traffic::SumoTrafficFactory>(tc, t.params.horizon_steps);
  if (st.task.demand.vehicles.empty())
    t.penetration_rate = tc.penetration();
  else
    t.ground_users = static_cast<int>(st.task.demand.vehicles.size());
  const auto& s = tc.sumo;
  t.details = {{"index", st.task.index},
               {"seed", st.task.seed},
               {"scenario", traffic::scenarioFile(s)},
               {"ground_users", st.task.demand.vehicles.empty() ? "scenario" : "synthetic"},
               {"area", config::toJson(st.task.area)},
               {"seed_policy", config::enumName(configured)},
               {"sumo_seed", tc.sumo_seed},
               {"warmup_s", s.warmup_s},
               {"mode", config::enumName(tc.mode)},
               {"backend", config::enumName(traffic::effectiveConfig(tc).sumo.backend)}};
  return t;
}

traffic::SumoTaskStreamConfig sumoFileStreamBase(const ScenarioConfig* service) {
  traffic::SumoTaskStreamConfig s;
  if (service == nullptr || !service->sumo) return s;
  s = *service->sumo;
  auto& sumo = s.traffic.sumo;
  sumo.sumocfg.clear();
  sumo.net_file.clear();
  sumo.osm_file.clear();
  sumo.route_files.clear();
  sumo.additional_files.clear();
  s.traffic.area.reset();
  s.traffic.demand = {};
  s.traffic.name.clear();
  s.tasks_file.clear();
  s.k = 1;
  return s;
}

std::uint64_t sumoFileTaskSeed(const TaskFileContext& c) { return deriveSeed(0x5E9, static_cast<std::uint64_t>(c.seq)); }

TaskInstance sumoFileTask(const TaskFileContext& c, traffic::SumoTaskStreamConfig stream, const Json& overrides,
                          const std::string& id, const std::string& scenario_label) {
  const env::TaskParams base = taskParamsFrom(*c.task, overrides, c.name);
  stream.k = 1;
  if (!stream.area_size && !stream.traffic.area) stream.area_size = kPaperArea;
  stream.traffic.name = c.name;
  if (stream.traffic.sumo.output_dir.empty()) stream.traffic.sumo.output_dir = (c.work / "sumo").string();
  std::vector<traffic::SumoTask> made;
  try {
    made = traffic::makeSumoTaskStream(stream);
  } catch (const ConfigError&) {
    throw;
  } catch (const SimulationError&) {
    throw;  // SUMO failed while reading or routing: retried with a fresh SUMO, then failed
  } catch (const Error& e) {
    throw ConfigError(c.name, "scenario", e.what());  // e.g. no routable edges for the demand
  }
  if (made.empty()) throw ConfigError(c.name, "scenario", "the task generator made no task");
  SumoTaskOptions o;
  o.keep_start = overrides.is_object() && overrides.contains("uabs") && overrides["uabs"].is_object() &&
                 overrides["uabs"].contains("start");
  o.keep_p_msg = overrides.is_object() && overrides.contains("p_msg");
  o.gui = c.gui;
  o.realtime = c.realtime;
  TaskInstance t = sumoTaskInstance(made.front(), base, o);
  if (!t.params.area.contains(t.params.uabs.startPosition()))
    throw ConfigError(c.name, "task.uabs.start", "lies outside the operating area of the scenario");
  t.id = id.empty() ? c.name : id;
  t.details["scenario"] = scenario_label;
  return t;
}

}  // namespace uabs::tasks
