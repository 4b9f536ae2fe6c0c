// SUMO traffic factories (live, or record once and replay) and the trace key of a task's traffic.
#include <cstdio>
#include <filesystem>

#include "scenario.hpp"
#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::traffic {

namespace fs = std::filesystem;

SumoTrafficConfig effectiveConfig(const SumoTrafficConfig& config) {
  SumoTrafficConfig c = config;
  if (c.sumo.gui.enabled) {
    c.sumo.backend = SumoBackend::Traci;
    c.sumo.server = SumoServer::Launch;
    c.mode = TrafficMode::Live;
  }
  return c;
}

std::string InputDigest::hex() const {
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(fnv1a64));
  return out;
}

std::vector<InputDigest> scenarioDigests(const SumoConfig& config) {
  std::vector<InputDigest> out;
  for (const auto& f : sumo_detail::scenarioInputs(config)) {
    std::string bytes;
    try {
      bytes = readFile(f);
    } catch (const IoError&) {
    }
    out.push_back({f, fnv1a64(bytes)});
  }
  return out;
}

std::string trafficKey(const SumoTrafficConfig& config) {
  config::Json j;
  j["format"] = "uabs-traffic-key-1";
  config::Json files = config::Json::array();
  for (const auto& d : scenarioDigests(config.sumo)) files.push_back(fs::path(d.file).filename().string() + ":" + d.hex());
  j["files"] = files;
  j["output_additionals"] = config::Writer::write(config.sumo.output_additionals);
  j["step_length_s"] = config.sumo.step_length_s;
  j["warmup_s"] = config.sumo.warmup_s;
  j["extra_args"] = config.sumo.extra_args;
  j["penetration"] = config.penetration();
  j["selection_seed"] = config.selection_seed;
  j["demand"] = demandToJson(config.demand);
  j["unroutable"] = config::Writer::write(config.unroutable);
  j["area"] = config.area ? config::toJson(*config.area) : config::Json(nullptr);
  j["clip_to_area"] = config.clip_to_area;
  return j.dump();
}

namespace {

class SumoLiveFactory final : public LiveFactory {
 public:
  explicit SumoLiveFactory(SumoTrafficConfig c) : c_(std::move(c)) { c_.mode = TrafficMode::Live; }
  std::unique_ptr<TrafficSource> make() const override { return std::make_unique<SumoTraffic>(c_); }
  std::uint64_t sumoSeed(std::uint64_t seed) const override { return sumoSeedFor(c_.seed_policy, c_.sumo_seed, seed); }
  bool fixedSeed() const override { return c_.seed_policy == SumoSeedPolicy::Fixed; }
  std::string describe() const override {
    std::string s = c_.sumo.backend == SumoBackend::Embedded ? "libsumo" : "traci";
    s += ": " + fs::path(scenarioFile(c_.sumo)).filename().string();
    if (!c_.demand.vehicles.empty()) s += ", " + std::to_string(c_.demand.vehicles.size()) + " synthetic ground users";
    return s;
  }

 private:
  SumoTrafficConfig c_;
};

}  // namespace

std::unique_ptr<TrafficSource> makeSumoTraffic(const SumoTrafficConfig& config, int horizon_steps) {
  return SumoTrafficFactory(config, horizon_steps).make();
}

SumoTrafficFactory::SumoTrafficFactory(SumoTrafficConfig config, int horizon_steps)
    : config_(effectiveConfig(config)), horizon_steps_(horizon_steps) {
  if (horizon_steps_ < 0) throw Error("SumoTrafficFactory: horizon_steps must be >= 0");
  if (config_.mode == TrafficMode::Replay) {
    // Checks the scenario now: a missing file is reported here, as a live source would.
    key_ = trafficKey(config_);
    store_ = TraceStore::forDir(config_.trace_dir);
  }
}

std::unique_ptr<TrafficSource> SumoTrafficFactory::make() const {
  if (config_.mode == TrafficMode::Live) return std::make_unique<SumoTraffic>(config_);
  TraceCacheOptions o;
  o.store = store_;
  o.key = key_;
  o.steps = horizon_steps_;
  return makeRecordReplay(std::make_shared<SumoLiveFactory>(config_), o);
}

std::uint32_t SumoTrafficFactory::sumoSeedFor(std::uint64_t seed) const {
  return traffic::sumoSeedFor(config_.seed_policy, config_.sumo_seed, seed);
}

}  // namespace uabs::traffic
