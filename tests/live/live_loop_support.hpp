#pragma once
// What the C++ live-loop tests share: the toy preset over a scripted live source, and
// reading the state folder back.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/test_util.hpp"
#include "uabs/live/live.hpp"
#include "uabs/traffic/live_traffic.hpp"

namespace uabs::live::support {

/// The toy preset's area: the whole scripted net is the operating area.
inline const Area kToyArea{-20.0, 0.0, 20.0, 40.0};

/// `uabs live toy` with `overrides` and `seed` over `traffic`; a restart's warm-up
/// fast-forwards the scripted stream as it does SUMO's.
inline LiveOptions scriptedOptions(const std::filesystem::path& state, std::vector<std::string> overrides,
                                   std::uint64_t seed, traffic::ScriptedLiveConfig traffic) {
  LiveOptions o;
  o.state = state;
  o.config_source = "toy";
  o.overrides = std::move(overrides);
  o.sumocfg = UABS_SOURCE_DIR "/sumo_scenarios/default/default.sumocfg";  // named in the logs; never run
  o.seed = seed;
  o.traffic = [traffic](double warmup_s) {
    traffic::ScriptedLiveConfig c = traffic;
    c.warmup_s = warmup_s;
    return std::make_unique<traffic::ScriptedLiveTraffic>(c);
  };
  return o;
}

/// The JSON lines of <state>/live/<file>.
inline std::vector<nlohmann::json> liveLines(const std::filesystem::path& state, const std::string& file) {
  return test::readJsonl(state / "live" / file);
}

/// The windows the checkpoint has learned.
inline int checkpointTasks(const std::filesystem::path& state) {
  std::ifstream in(state / "checkpoint.json");
  return nlohmann::json::parse(in).at("tasks_done").get<int>();
}

}  // namespace uabs::live::support
