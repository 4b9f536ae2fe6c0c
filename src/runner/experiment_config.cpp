#include "uabs/runner/experiment_config.hpp"

#include <filesystem>

#include "uabs/core/error.hpp"
#include "uabs/runner/presets.hpp"

#ifndef UABS_SOURCE_DIR
#define UABS_SOURCE_DIR "."
#endif

namespace uabs::runner {

namespace fs = std::filesystem;

namespace {

/// Applies `patch` onto `base` recursively (objects merge, everything else replaces).
void mergeInto(config::Json& base, const config::Json& patch) {
  for (auto it = patch.begin(); it != patch.end(); ++it) {
    if (it.value().is_object() && base.contains(it.key()) && base[it.key()].is_object())
      mergeInto(base[it.key()], it.value());
    else
      base[it.key()] = it.value();
  }
}

/// Sets each "dotted.key=value" of `overrides` in `j` (value parsed as JSON, else taken as
/// a string) and appends " --set key=value" to `origin`, the name errors give the result.
void applyOverrides(config::Json& j, const std::vector<std::string>& overrides, std::string& origin) {
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set", o, "expected key=value");
    const std::string key = o.substr(0, eq);
    const std::string text = o.substr(eq + 1);
    config::Json value;
    try {
      value = config::Json::parse(text);
    } catch (const config::Json::parse_error&) {
      value = text;
    }
    config::Json* node = &j;
    std::size_t from = 0;
    for (;;) {
      const auto dot = key.find('.', from);
      const std::string part = key.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
      if (!node->is_object()) throw ConfigError("--set", key, "is not inside an object");
      if (dot == std::string::npos) {
        (*node)[part] = value;
        break;
      }
      if (!node->contains(part)) (*node)[part] = config::Json::object();
      node = &(*node)[part];
      from = dot + 1;
    }
    origin += " --set " + o;
  }
}

/// A configuration file that names a preset (`{"preset": "urban", ...}`) keeps the preset's
/// own relative scenario paths relative to the uabs source tree, where they were written;
/// only the paths the file itself sets are relative to the file.
void anchorPresetPaths(config::Json& preset) {
  if (!preset.contains("scenario") || !preset["scenario"].contains("sumo")) return;
  auto& sumo = preset["scenario"]["sumo"];
  if (!sumo.contains("traffic") || !sumo["traffic"].contains("sumo")) return;
  auto& t = sumo["traffic"]["sumo"];
  const auto anchor = [](config::Json& v) {
    if (v.is_string() && !v.get<std::string>().empty() && fs::path(v.get<std::string>()).is_relative())
      v = (fs::path(UABS_SOURCE_DIR) / v.get<std::string>()).lexically_normal().string();
  };
  for (const char* key : {"sumocfg", "net_file", "osm_file"})
    if (t.contains(key)) anchor(t[key]);
  for (const char* key : {"route_files", "additional_files"})
    if (t.contains(key) && t[key].is_array())
      for (auto& f : t[key]) anchor(f);
}

}  // namespace

ExperimentConfig loadExperimentConfig(const std::string& source, const std::vector<std::string>& overrides) {
  config::Json j;
  std::string file = source;
  if (isPreset(source) && !std::filesystem::exists(source)) {
    j = presetJson(source);
    file = "preset:" + source;
  } else {
    j = config::loadJsonFile(source);
    if (!j.is_object()) throw ConfigError(source, "", "expected a JSON object at the top level");
    if (j.contains("preset")) {
      if (!j["preset"].is_string()) throw ConfigError(source, "preset", "expected a preset name");
      const std::string name = j["preset"].get<std::string>();
      if (!isPreset(name)) throw ConfigError(source, "preset", "unknown preset \"" + name + "\"");
      config::Json base = presetJson(name);
      anchorPresetPaths(base);
      j.erase("preset");
      mergeInto(base, j);
      j = std::move(base);
    }
  }
  applyOverrides(j, overrides, file);
  ExperimentConfig c;
  config::readConfig(j, c, file);
  // Relative scenario paths: relative to the configuration file, or for a preset to the
  // uabs source tree (where sumo_scenarios/ lives).
  if (c.scenario.kind == "sumo" && c.scenario.sumo) {
    const fs::path base = file.rfind("preset:", 0) == 0 ? fs::path(UABS_SOURCE_DIR) : fs::absolute(source).parent_path();
    auto& s = *c.scenario.sumo;
    traffic::resolvePaths(s.traffic.sumo, base);
    if (!s.tasks_file.empty() && fs::path(s.tasks_file).is_relative())
      s.tasks_file = (base / s.tasks_file).lexically_normal().string();
    auto& td = s.traffic.trace_dir;
    if (!td.empty() && fs::path(td).is_relative()) td = (base / td).lexically_normal().string();
  }
  return c;
}

ExperimentConfig withRunFolder(ExperimentConfig c, const std::string& out) {
  if (c.scenario.kind == "sumo" && c.scenario.sumo) {
    const fs::path folder = fs::absolute(out);
    auto& s = *c.scenario.sumo;
    s.k = c.experiment.tasks;
    if (s.tasks_file.empty() && s.ground_users == traffic::GroundUsers::Synthetic)
      s.tasks_file = (folder / "sumo_tasks.json").string();
    if (s.traffic.trace_dir.empty() && s.traffic.mode == traffic::TrafficMode::Replay)
      s.traffic.trace_dir = (folder / "traces").string();
  }
  return c;
}

ExperimentConfig storedConfigWith(const config::Json& stored, const std::vector<std::string>& overrides,
                                  const std::string& file, const std::string& path) {
  config::Json j = storedConfigJson(stored, file, path);
  std::string origin = file + " (" + path + ")";
  applyOverrides(j, overrides, origin);
  ExperimentConfig c;
  config::readConfig(j, c, origin);
  return c;
}

config::Json storedConfigJson(const config::Json& stored, const std::string& file, const std::string& path) {
  ExperimentConfig c;
  config::readConfig(stored, c, file, path);
  return resolvedJson(c);
}

int episodesPerTask(const ExperimentConfig& c, Command command) {
  if (command == Command::Live && c.live.episodes > 0) return c.live.episodes;
  return c.experiment.episodes;
}

env::TaskParams taskParams(const ExperimentConfig& c, Command command) {
  env::TaskParams p = c.task;
  p.fleet = static_cast<const env::FleetConfig&>(c.fleet);  // the model; fleet.learning is the learners'
  if (command == Command::Live) p.horizon_steps = c.live.window_steps;
  return p;
}

std::optional<double> penetrationRate(const ExperimentConfig& c, Command command) {
  if (command == Command::Live) return c.live.penetration_rate;
  if (c.scenario.sumo) return c.scenario.sumo->traffic.penetration_rate;
  return std::nullopt;
}

config::Json resolvedJson(const ExperimentConfig& config) {
  ExperimentConfig c = config;
  c.task.radio.resolve();
  return config::toJson(c);
}

}  // namespace uabs::runner
