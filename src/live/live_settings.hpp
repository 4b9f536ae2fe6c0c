#pragma once
// Internal to `uabs live`: the settings of a state folder (live.json), the SUMO source the
// options ask for, and where a restarted stream resumes.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "uabs/live/live.hpp"
#include "uabs/runner/experiment_config.hpp"
#include "uabs/traffic/sumo_config.hpp"
#include "window_task.hpp"

namespace uabs::live {

struct LiveSettings {
  runner::ExperimentConfig config;
  std::uint64_t seed = 0;
  bool connect = false;
  std::string sumocfg;  ///< launch: absolute path
  std::string host;     ///< connect
  int port = 0;
  config::Json scenario;                    ///< live.json "scenario": the mode, the .sumocfg and its files' digests
  bool first_start = false;                 ///< no live.json yet: recordLiveSettings() writes it
  std::optional<config::Json> stored_area;  ///< live.json "area" of the stream's first start
  std::vector<std::string> changed;         ///< the keys this restart's --set changed (those that may change)
  std::optional<RankInfo> rank;             ///< over ranks: live.json "ranks"
};

/// A first start: the options, else the default preset (urban-bologna when its scenario is
/// present, else urban). A restart: <state>/live.json's configuration with this run's --set
/// on top, where only the keys that may change differ (ConfigError naming every other one);
/// the same scenario (mode, .sumocfg and its files' digests; no --sumocfg = the stored one)
/// and seed.
LiveSettings resolveLiveSettings(const LiveOptions& o);

/// Once the simulation runs: a first start writes live.json (configuration, seed, scenario
/// and the operating area that ran); a restart checks the area is the stream's.
void recordLiveSettings(const std::filesystem::path& state, const LiveSettings& s, const config::Json& area);

/// The SUMO source of the run: the scenario's own vehicles at live.penetration_rate,
/// never reloaded; launch mode warms up `warmup_s`.
traffic::SumoTrafficConfig liveTraffic(const LiveSettings& s, const LiveOptions& o, double warmup_s);

/// Where a stream resumes: the window after the last one flown (from live/windows.jsonl
/// and the `pending` windows, flown but not learned), the simulated seconds it had run,
/// where every UABS ended it.
struct ResumePoint {
  int next_window = 0;
  double elapsed_s = 0.0;
  std::vector<Vec2> positions;  ///< UABS 0..U-1 at the end of the last window flown; empty: unknown
};
ResumePoint resumePoint(const std::filesystem::path& state, int last_learned_window,
                        const std::vector<WindowTask>& pending);

}  // namespace uabs::live
