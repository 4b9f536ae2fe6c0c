// The settings of a `uabs serve` state folder (service.json) and what reads them back.

#include "service_settings.hpp"

#include "uabs/core/error.hpp"
#include "uabs/learn/fleet_method.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/service/checkpoint.hpp"

namespace uabs::service {

using namespace uabs::runner;  // the runner layer (one namespace down)

namespace fs = std::filesystem;
using config::Json;

Settings resolveSettings(const ServeOptions& o) {
  const auto stored = serviceSettings(o.state);
  const fs::path settings_file = o.state / "service.json";
  Settings s;
  if (o.config_source.empty() && o.overrides.empty() && stored) {
    config::readConfig((*stored)["config"], s.config, settings_file.string(), "config");
  } else {
    s.config = loadExperimentConfig(o.config_source.empty() ? "urban" : o.config_source, o.overrides);
  }
  if (o.episodes > 0) s.config.experiment.episodes = o.episodes;
  s.method = o.method ? *o.method : (stored ? stored->value("method", std::string("comps")) : std::string("comps"));
  if (!learn::isLearner(s.method))
    throw ConfigError("--method", "", "the service runs a learner: comps, transfer or conventional");
  s.seed = o.seed ? *o.seed : (stored ? (*stored).value("seed", std::uint64_t{0}) : 0);
  s.scenario = !o.scenario.empty() ? fs::absolute(o.scenario).lexically_normal().string()
                                   : (stored ? (*stored).value("scenario", "") : "");
  if (o.generate)
    s.generate = *o.generate;
  else if (stored)
    s.generate = (*stored).value("generate", 0LL);
  else
    s.generate = s.scenario.empty() ? 0 : -1;
  if (stored) {
    Json now = s.json();
    Json before = *stored;
    if (before.contains("config")) before["config"] = storedConfigJson(before["config"], settings_file.string(), "config");
    for (Json* j : {&now, &before})  // the live section is uabs live's, added later
      if ((*j).contains("config") && (*j)["config"].is_object()) (*j)["config"].erase("live");
    const std::string diff = config::firstDifference(before, now);
    if (!diff.empty())
      throw ConfigError(settings_file.string(), diff,
                        "this state folder belongs to a service with other settings (differs at this key); "
                        "restart with the same settings (or none: they are read from service.json), or use another --state");
  }
  return s;
}

std::optional<Json> serviceSettings(const fs::path& state) {
  const fs::path f = state / "service.json";
  if (!fs::exists(f)) return std::nullopt;
  Json j = config::loadJsonFile(f.string());
  if (j.value("format", "") != kSettingsFormat) throw ConfigError(f.string(), "format", "not a uabs service settings file");
  return j;
}

StoredService loadStoredService(const fs::path& state) {
  const auto j = serviceSettings(state);
  const fs::path f = state / "service.json";
  if (!j) throw ConfigError(f.string(), "", "no service settings: not a uabs serve state folder");
  StoredService s;
  config::readConfig((*j)["config"], s.config, f.string(), "config");
  s.method = j->value("method", std::string("comps"));
  if (!learn::isLearner(s.method)) throw ConfigError(f.string(), "method", "not a learner: \"" + s.method + "\"");
  s.seed = j->value("seed", std::uint64_t{0});
  return s;
}

std::unique_ptr<learn::Method> makeServiceMethod(const ExperimentConfig& config, const std::string& method,
                                                 std::uint64_t seed, int input_dim, const fs::path& store_folder) {
  const learn::MethodSetup setup = methodSetup(config, method, seed, input_dim, store_folder);
  if (config.fleet.size <= 1) return learn::makeMethod(setup);
  learn::requireFleetForm(method, config.fleet.size, "--method", "");
  return std::make_unique<learn::FleetMethod>(setup, config.fleet.learning, config.fleet.size);
}

std::unique_ptr<learn::Method> loadServiceMethod(const fs::path& state) {
  const StoredService s = loadStoredService(state);
  const auto ckpt = currentCheckpoint(state);
  if (!ckpt) throw IoError((state / "checkpoint.json").string() + ": no checkpoint");
  verifyCheckpoint(*ckpt);
  const auto encoder = makeConfiguredEncoder(s.config);
  // Built on the checkpoint's own store (read only): the state folder is not changed.
  auto method = makeServiceMethod(s.config, s.method, s.seed, encoder->dim(), ckpt->folder / "store");
  loadCheckpoint(*ckpt, *method);
  return method;
}

}  // namespace uabs::service
