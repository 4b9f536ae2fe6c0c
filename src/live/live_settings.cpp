// The settings of a live state folder and the SUMO source of a run.
#include "live_settings.hpp"

#include <fstream>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/runner/presets.hpp"
#include "learner_set.hpp"
#include "window_task.hpp"

namespace uabs::live {

namespace fs = std::filesystem;
using config::Json;

namespace {

constexpr const char* kFormat = "uabs-live-1";
constexpr std::uint64_t kSumoSeedStream = 0x5EED11FE;

std::string scenarioOf(const runner::ExperimentConfig& c) {
  return c.scenario.sumo ? c.scenario.sumo->traffic.sumo.sumocfg : std::string();
}

runner::ExperimentConfig defaultConfig(const LiveOptions& o) {
  if (!o.config_source.empty()) return runner::loadExperimentConfig(o.config_source, o.overrides);
  runner::ExperimentConfig bologna = runner::loadExperimentConfig("urban-bologna", o.overrides);
  if (fs::exists(scenarioOf(bologna))) return bologna;
  return runner::loadExperimentConfig("urban", o.overrides);
}

}  // namespace

LiveSettings resolveLiveSettings(const LiveOptions& o) {
  const fs::path file = o.state / "live.json";
  std::optional<Json> stored;
  if (fs::exists(file)) {
    stored = config::loadJsonFile(file.string());
    if (stored->value("format", "") != kFormat) throw ConfigError(file.string(), "format", "not a uabs live settings file");
  }
  LiveSettings s;
  if (stored && o.config_source.empty() && o.overrides.empty())
    config::readConfig((*stored)["config"], s.config, file.string(), "config");
  else
    s.config = defaultConfig(o);
  if (o.windows >= 0) s.config.live.windows = o.windows;
  (void)liveMethods(s.config.live);
  s.seed = o.seed;
  s.connect = !o.connect.empty();
  if (s.connect) {
    const auto colon = o.connect.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == o.connect.size())
      throw ConfigError("--connect", "", "expected HOST:PORT (got \"" + o.connect + "\")");
    s.host = o.connect.substr(0, colon);
    try {
      std::size_t used = 0;
      s.port = std::stoi(o.connect.substr(colon + 1), &used);
      if (used != o.connect.size() - colon - 1 || s.port <= 0 || s.port > 65535) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw ConfigError("--connect", "", "the port must be a number in 1..65535 (got \"" + o.connect + "\")");
    }
  } else {
    const std::string cfg = !o.sumocfg.empty() ? o.sumocfg : scenarioOf(s.config);
    if (cfg.empty())
      throw ConfigError("--sumocfg", "", "give a .sumocfg to run (the configuration's scenario is not a SUMO one)");
    s.sumocfg = fs::absolute(cfg).lexically_normal().string();
    if (!fs::exists(s.sumocfg)) throw ConfigError("--sumocfg", "", s.sumocfg + ": no such file");
  }
  // What must not change across restarts: the configuration (but the per-run stop) and the seed.
  Json now{{"format", kFormat}, {"config", runner::resolvedJson(s.config)}, {"seed", s.seed}};
  if (stored) {
    Json before = *stored;
    if (before.contains("config")) before["config"] = runner::storedConfigJson(before["config"], file.string(), "config");
    for (Json* j : {&now, &before})
      if ((*j).contains("config") && (*j)["config"].contains("live")) (*j)["config"]["live"].erase("windows");
    before.erase("run");
    const std::string diff = config::firstDifference(before, now);
    if (!diff.empty())
      throw ConfigError(file.string(), diff,
                        "this state folder belongs to a live run with other settings (differs at this key); restart "
                        "with the same settings (or none: they are read from live.json), or use another --state");
  } else {
    makeDirectories(o.state);
    writeFileAtomic(file, now.dump(2) + "\n");
  }
  return s;
}

traffic::SumoTrafficConfig liveTraffic(const LiveSettings& s, const LiveOptions& o, double warmup_s) {
  const auto& live = s.config.live;
  traffic::SumoTrafficConfig t;
  t.name = s.connect ? "live: " + s.host + ":" + std::to_string(s.port) : "live: " + s.sumocfg;
  t.mode = traffic::TrafficMode::Live;
  t.seed_policy = traffic::SumoSeedPolicy::Fixed;
  t.sumo_seed = live.sumo_seed ? *live.sumo_seed
                               : static_cast<std::uint32_t>(deriveSeed(s.seed, kSumoSeedStream) % 2147483647u);
  t.penetration_rate = runner::penetrationRate(s.config, runner::Command::Live);
  t.selection_seed = deriveSeed(s.seed, 0x6E0E);
  t.sumo.step_length_s = s.config.task.step_s;
  t.sumo.warmup_s = s.connect ? 0.0 : warmup_s;
  if (s.connect) {
    t.sumo.backend = traffic::SumoBackend::Traci;
    t.sumo.server = traffic::SumoServer::Connect;
    t.sumo.host = s.host;
    t.sumo.port = s.port;
    t.sumo.client_order = o.client_order;
  } else {
    t.sumo.sumocfg = s.sumocfg;
    const bool traci = o.backend == "traci" || o.num_clients > 1 || o.gui;
    if (!o.backend.empty() && o.backend != "traci" && o.backend != "embedded")
      throw ConfigError("--backend", "", "embedded or traci (got \"" + o.backend + "\")");
    if (o.backend == "embedded" && o.num_clients > 1)
      throw ConfigError("--num-clients", "", "other TraCI clients need --backend traci");
    t.sumo.backend = traci ? traffic::SumoBackend::Traci : traffic::SumoBackend::Embedded;
    t.sumo.server = traffic::SumoServer::Launch;
    t.sumo.num_clients = o.num_clients;
    t.sumo.port = o.port;
    t.sumo.client_order = 1;
    t.sumo.output_dir = (o.state / "sumo").string();
  }
  if (o.gui) {  // the scenario's GUI settings (colours, screenshots, ...), switched on
    if (s.config.scenario.sumo) t.sumo.gui = s.config.scenario.sumo->traffic.sumo.gui;
    t.sumo.gui.enabled = true;
    t.sumo.gui.realtime = o.realtime;
  }
  return t;
}

ResumePoint resumePoint(const fs::path& state, int last_learned_window, const std::vector<WindowTask>& pending) {
  ResumePoint r;
  r.next_window = last_learned_window + 1;
  auto consider = [&r](int w, double elapsed, std::optional<Vec2> pos) {
    if (w + 1 < r.next_window) return;
    r.next_window = w + 1;
    r.elapsed_s = elapsed;
    r.position = pos;
  };
  std::ifstream in(state / "live" / "windows.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    try {
      const Json j = Json::parse(line);
      const auto& e = j.at("end_position");
      consider(j.at("window").get<int>(), j.at("elapsed_end_s").get<double>(),
               Vec2(e.at(0).get<double>(), e.at(1).get<double>()));
    } catch (const Json::exception&) {
      // a line of another format or a torn last line: skip
    }
  }
  for (const auto& w : pending) consider(w.window, w.elapsed_end_s, std::nullopt);
  return r;
}

}  // namespace uabs::live
