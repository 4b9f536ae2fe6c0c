// The settings of a live state folder and the SUMO source of a run.
#include "live_settings.hpp"

#include <algorithm>
#include <fstream>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/runner/presets.hpp"
#include "uabs/traffic/sumo_traffic.hpp"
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

/// A preset as live's defaults: its errors say so (a user who runs --sumocfg mine.sumocfg
/// did not ask for Bologna, though the settings are urban-bologna's).
runner::ExperimentConfig livePreset(const std::string& name, const LiveOptions& o) {
  try {
    return runner::loadExperimentConfig(name, o.overrides);
  } catch (const ConfigError& e) {
    const std::string ours = "preset:" + name;
    if (e.file().rfind(ours, 0) != 0) throw;
    // what() is "<file>: <key>: <message>" (the key part only when there is one)
    std::string message = std::string(e.what()).substr(e.file().size() + 2);
    if (!e.key().empty() && message.rfind(e.key() + ": ", 0) == 0) message = message.substr(e.key().size() + 2);
    throw ConfigError("uabs live's default settings (preset " + name + ")" + e.file().substr(ours.size()), e.key(),
                      message);
  }
}

runner::ExperimentConfig defaultConfig(const LiveOptions& o) {
  if (!o.config_source.empty()) return runner::loadExperimentConfig(o.config_source, o.overrides);
  runner::ExperimentConfig bologna = livePreset("urban-bologna", o);
  if (fs::exists(scenarioOf(bologna))) return bologna;
  return livePreset("urban", o);
}

/// The keys a restart may change: how a run proceeds and what it logs, not what flies over
/// which traffic (docs/live.md, "Restarts").
const std::vector<std::string>& restartKeys() {
  static const std::vector<std::string> keys{"live.windows", "live.max_backlog", "live.keep_traces",
                                             "live.synchronous", "live.learner_delay_s", "log.*"};
  return keys;
}

bool mayChangeOnRestart(const std::string& key) {  // key: "config.live.windows", ...
  for (const auto& k : restartKeys()) {
    const std::string full = "config." + k;
    if (full.back() == '*' ? key.rfind(full.substr(0, full.size() - 1), 0) == 0 : key == full) return true;
  }
  return false;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& k : v) out += (out.empty() ? "" : ", ") + k;
  return out;
}

/// A restart's configuration: the stored one with this run's --set on top (a new preset or
/// file is compared whole). Keys that may not change name themselves in the error.
runner::ExperimentConfig restartConfig(const LiveOptions& o, const Json& stored, const std::string& file,
                                       std::vector<std::string>& changed) {
  runner::ExperimentConfig c = o.config_source.empty()
                                   ? runner::storedConfigWith(stored.at("config"), o.overrides, file, "config")
                                   : defaultConfig(o);
  if (o.windows >= 0) c.live.windows = o.windows;
  c.log.steps = c.log.steps || o.log_steps;
  const Json before{{"config", runner::storedConfigJson(stored.at("config"), file, "config")}};
  const Json now{{"config", runner::resolvedJson(c)}};
  std::vector<std::string> fixed;
  for (const auto& k : config::differences(before, now)) (mayChangeOnRestart(k) ? changed : fixed).push_back(k);
  if (!fixed.empty())
    throw ConfigError(file, fixed.front(),
                      "this state folder's live run has other settings at " + joined(fixed) +
                          "; a restart may change only " + joined(restartKeys()) + " (--set), or use another --state");
  return c;
}

void parseConnect(const std::string& connect, LiveSettings& s) {
  const auto colon = connect.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == connect.size())
    throw ConfigError("--connect", "", "expected HOST:PORT (got \"" + connect + "\")");
  s.host = connect.substr(0, colon);
  try {
    std::size_t used = 0;
    s.port = std::stoi(connect.substr(colon + 1), &used);
    if (used != connect.size() - colon - 1 || s.port <= 0 || s.port > 65535) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw ConfigError("--connect", "", "the port must be a number in 1..65535 (got \"" + connect + "\")");
  }
}

/// live.json's "scenario": what the stream flies over. Launch: the .sumocfg and every file it
/// reads with its digest; connect: the server (the traffic is whatever it runs).
Json scenarioJson(const LiveSettings& s) {
  if (s.connect) return Json{{"mode", "connect"}, {"server", s.host + ":" + std::to_string(s.port)}};
  traffic::SumoConfig sumo;
  sumo.sumocfg = s.sumocfg;
  Json inputs = Json::array();
  for (const auto& d : traffic::scenarioDigests(sumo)) inputs.push_back(Json{{"file", d.file}, {"fnv1a64", d.hex()}});
  return Json{{"mode", "launch"}, {"sumocfg", s.sumocfg}, {"inputs", inputs}};
}

/// A restart flies over the stream's scenario: same mode, same .sumocfg, same file contents.
void checkScenario(const Json& stored, const Json& now, const std::string& file) {
  const std::string mode = stored.value("mode", "");
  if (mode != now.value("mode", ""))
    throw ConfigError(file, "scenario.mode", "this stream ran in " + mode + " mode; this start asks for " +
                                                 now.value("mode", "") + " (use another --state for a new stream)");
  if (mode != "launch") return;
  const std::string before = stored.value("sumocfg", ""), after = now.value("sumocfg", "");
  if (before != after)
    throw ConfigError(file, "scenario.sumocfg", "this stream runs " + before + "; this start asks for " + after +
                                                    " (use another --state for a new stream)");
  if (stored.value("inputs", Json()) == now.value("inputs", Json())) return;
  for (const auto& f : now.at("inputs"))
    if (std::find(stored.at("inputs").begin(), stored.at("inputs").end(), f) == stored.at("inputs").end())
      throw ConfigError(file, "scenario.inputs", f.at("file").get<std::string>() +
                                                     " changed since the stream began (its digest is not the stored "
                                                     "one): the same .sumocfg no longer makes the same traffic");
  throw ConfigError(file, "scenario.inputs", before + " reads other files than when the stream began");
}

Json ranksJson(const RankInfo& r) {
  return Json{{"rank", r.rank}, {"ranks", r.ranks}, {"mode", r.mode}, {"base_seed", r.base_seed},
              {"seed_rule", "seed = base_seed + rank"}};
}

/// A rank's restart: the same rank of as many ranks (its folder is <state>/rank_<r>).
void checkRanks(const Json& stored, const RankInfo& now, const std::string& file) {
  if (!stored.contains("ranks")) return;  // a stream begun alone, now one rank of several: its own folder
  const Json& r = stored["ranks"];
  if (r.value("rank", -1) != now.rank || r.value("ranks", -1) != now.ranks)
    throw ConfigError(file, "ranks", "this stream is rank " + std::to_string(r.value("rank", -1)) + " of " +
                                         std::to_string(r.value("ranks", -1)) + "; this start is rank " +
                                         std::to_string(now.rank) + " of " + std::to_string(now.ranks) +
                                         " (restart with as many ranks, or use another --state)");
}

}  // namespace

LiveSettings resolveLiveSettings(const LiveOptions& o) {
  const fs::path file = o.state / "live.json";
  std::optional<Json> stored;
  if (fs::exists(file)) {
    stored = config::loadJsonFile(file.string());
    if (stored->value("format", "") != kFormat) throw ConfigError(file.string(), "format", "not a uabs live settings file");
    if (!stored->contains("config")) throw ConfigError(file.string(), "config", "missing");
  }
  LiveSettings s;
  if (stored) {
    s.config = restartConfig(o, *stored, file.string(), s.changed);
  } else {
    s.config = defaultConfig(o);
    if (o.windows >= 0) s.config.live.windows = o.windows;
    s.config.log.steps = s.config.log.steps || o.log_steps;
  }
  (void)liveMethods(s.config.live);
  s.seed = o.seed;
  if (stored && stored->value("seed", s.seed) != s.seed)
    throw ConfigError(file.string(), "seed", "this stream's seed is " + std::to_string(stored->value("seed", 0ULL)) +
                                                 "; restart with the same --seed, or use another --state");
  const Json* stored_scenario = stored && stored->contains("scenario") ? &(*stored)["scenario"] : nullptr;
  s.connect = !o.connect.empty();
  if (s.connect) {
    parseConnect(o.connect, s);
  } else {
    std::string cfg = o.sumocfg;
    if (cfg.empty() && stored_scenario != nullptr) cfg = stored_scenario->value("sumocfg", "");
    if (cfg.empty()) cfg = scenarioOf(s.config);
    if (cfg.empty())
      throw ConfigError("--sumocfg", "", "give a .sumocfg to run (the configuration's scenario is not a SUMO one)");
    s.sumocfg = fs::absolute(cfg).lexically_normal().string();
    if (!fs::exists(s.sumocfg)) throw ConfigError("--sumocfg", "", s.sumocfg + ": no such file");
  }
  s.scenario = scenarioJson(s);
  if (stored_scenario != nullptr) checkScenario(*stored_scenario, s.scenario, file.string());
  if (stored && stored->contains("area")) s.stored_area = (*stored)["area"];
  s.first_start = !stored;
  s.rank = o.rank;
  if (stored && o.rank) checkRanks(*stored, *o.rank, file.string());
  return s;
}

void recordLiveSettings(const fs::path& state, const LiveSettings& s, const Json& area) {
  if (!s.first_start) {
    if (s.stored_area && *s.stored_area != area)
      throw ConfigError((state / "live.json").string(), "area",
                        "this stream's operating area was " + s.stored_area->dump() + "; the simulation now gives " +
                            area.dump() + " (another net): use another --state for a new stream");
    return;
  }
  Json now{{"format", kFormat}, {"config", runner::resolvedJson(s.config)}, {"seed", s.seed},
           {"scenario", s.scenario}, {"area", area}};
  if (s.rank) now["ranks"] = ranksJson(*s.rank);
  writeFileAtomic(state / "live.json", now.dump(2) + "\n");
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
  auto consider = [&r](int w, double elapsed, std::vector<Vec2> ends) {
    if (w + 1 < r.next_window) return;
    if (w + 1 == r.next_window && ends.empty()) return;  // a pending window already in windows.jsonl: keep its ends
    r.next_window = w + 1;
    r.elapsed_s = elapsed;
    r.positions = std::move(ends);
  };
  std::ifstream in(state / "live" / "windows.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    try {
      const Json j = Json::parse(line);
      // Unrounded where present (resume_positions: UABS 0..U-1), else the rounded columns.
      std::vector<Vec2> ends;
      if (j.contains("resume_positions"))
        for (const auto& p : j.at("resume_positions")) ends.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
      else if (j.contains("uabs"))
        for (const auto& u : j.at("uabs"))
          ends.emplace_back(u.at("end_position").at(0).get<double>(), u.at("end_position").at(1).get<double>());
      else
        ends.emplace_back(j.at("end_position").at(0).get<double>(), j.at("end_position").at(1).get<double>());
      if (ends.empty()) continue;  // not a window line of uabs live
      consider(j.at("window").get<int>(), j.at("elapsed_end_s").get<double>(), std::move(ends));
    } catch (const Json::exception&) {
      // a line of another format or a torn last line: skip
    }
  }
  for (const auto& w : pending) consider(w.window, w.elapsed_end_s, {});
  return r;
}

}  // namespace uabs::live
