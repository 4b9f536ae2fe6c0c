#pragma once
/// \file sumo_config.hpp
/// Configuration of the SUMO traffic sources (config-fields pattern: strict keys, ranges,
/// documented; see docs/sumo.md). SUMO-free: parsing a task file does not need SUMO; the
/// sources themselves are in sumo_traffic.hpp (library uabs_sumo).
///
///   SumoConfig         how to run SUMO: backend, scenario files, server, timeouts, GUI
///   SumoTrafficConfig  a task's traffic: SumoConfig + who the ground users are + seeds
///                      + live or record/replay

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/core/geometry.hpp"
#include "uabs/traffic/synthetic_demand.hpp"

namespace uabs::traffic {

/// Where SUMO runs.
enum class SumoBackend {
  Embedded,  ///< libsumo, in this process (fastest; one simulation per process)
  Traci,     ///< a sumo / sumo-gui server over TraCI (launched or connected to)
};

/// For the TraCI backend: start a server or use one that runs already.
enum class SumoServer {
  Launch,   ///< start `sumo` (or `sumo-gui`) on a free port, owned by the source
  Connect,  ///< connect to host:port, as one client among `num_clients`
};

/// Additional files of a .sumocfg that write output files (detectors, meandata, ...):
/// those write next to themselves whatever the command line says.
enum class OutputAdditionals {
  Drop,  ///< leave them out (with a warning naming the file); the default
  Keep,  ///< load them anyway (their outputs are written where their XML says)
};

/// The SUMO seed of an episode.
enum class SumoSeedPolicy {
  Fixed,       ///< every episode uses `sumo_seed`: the same traffic in every episode
  PerEpisode,  ///< episode seed s uses deriveSeed(sumo_seed, s) mod 2^31-1: new traffic per episode
  Given,       ///< episode seed s is the SUMO seed (s mod 2^31-1): for an env that manages SUMO seeds itself
};

/// A ground user that cannot be routed (no path between its edges).
enum class Unroutable {
  Skip,  ///< leave it out, with a warning naming it (SumoTraffic::warnings())
  Fail,  ///< throw SimulationError naming it
};

/// How a TraCI source fetches positions each step.
enum class TraciPositions {
  Auto,           ///< context when most vehicles are ground users (penetration >= 0.5), else subscriptions
  Subscriptions,  ///< one variable subscription per ground user
  Context,        ///< one context subscription around a junction covering the whole net
};

/// Live SUMO, or record each SUMO seed's traffic once and replay it.
enum class TrafficMode {
  Live,    ///< every episode runs SUMO (needed for co-simulation and the GUI)
  Replay,  ///< record once per SUMO seed (in memory and in trace_dir), replay after
};

/// sumo-gui live view (TraCI). Used when `enabled`.
struct SumoGuiConfig {
  bool enabled = false;
  double realtime = 0.0;             ///< pace steps at this many times wall clock; 0 = unpaced
  std::string screenshot_dir;        ///< save view PNGs here; empty = none
  int screenshot_every = 1;          ///< one screenshot every this many steps
  std::array<int, 2> window_size{1280, 800};
  std::string settings_file;         ///< sumo-gui settings (scheme, ...); empty = uabs's own (see docs/sumo.md)
  std::optional<Area> view;          ///< visible area; null = the operating area (or the net)
  bool keep_open = false;            ///< leave the window open when the source closes
  double uabs_size_m = 40.0;         ///< drawn size of the UABS marker
  double vehicle_exaggeration = 3.0; ///< vehicles drawn this many times their size (uabs's settings only)
  std::array<int, 4> uabs_rgba{220, 20, 60, 255};
  std::array<int, 4> disc_rgba{30, 144, 255, 60};
  std::array<int, 4> ground_user_rgba{0, 90, 255, 255};
  std::array<int, 4> covered_rgba{0, 200, 0, 255};
  std::array<int, 4> background_rgba{150, 150, 150, 255};
  /// A fleet's colours, UABS u the u-th (repeating): its marker, its disc (with
  /// disc_rgba's alpha) and the users it serves. Eight that stay apart from the ground
  /// users' blue and the background grey on a white map.
  std::vector<std::array<int, 4>> fleet_rgba{{220, 20, 60, 255}, {0, 160, 0, 255},   {255, 140, 0, 255},
                                             {148, 0, 211, 255}, {0, 170, 170, 255}, {139, 69, 19, 255},
                                             {255, 0, 255, 255}, {128, 128, 0, 255}};
  int disc_vertices = 48;

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("enabled", enabled, any(), "run the episode in sumo-gui (forces backend traci, server launch, mode live)");
    v("realtime", realtime, nonNegative(), "pace steps at F x wall clock (1 = real time); 0 = as fast as possible");
    v("screenshot_dir", screenshot_dir, any(), "folder for PNG screenshots of the view; empty = none");
    v("screenshot_every", screenshot_every, between(1, 1e9), "one screenshot every N steps");
    v("window_size", window_size, between(100, 10000), "sumo-gui window [width, height] in pixels");
    v("settings_file", settings_file, any(), "sumo-gui settings file; empty = uabs's own (white background, larger vehicles)");
    v("view", view, any(), "area shown [m]; null = the operating area, else the net boundary");
    v("keep_open", keep_open, any(), "keep the sumo-gui window open after the source closes");
    v("uabs_size_m", uabs_size_m, positive(), "size of the UABS marker (POI and a diamond) [m]");
    v("vehicle_exaggeration", vehicle_exaggeration, between(1.0, 100.0), "vehicle size factor in uabs's GUI settings");
    v("uabs_rgba", uabs_rgba, between(0, 255), "UABS marker colour [r, g, b, a]");
    v("disc_rgba", disc_rgba, between(0, 255), "coverage disc colour [r, g, b, a] (a < 255: translucent)");
    v("ground_user_rgba", ground_user_rgba, between(0, 255), "colour of ground users that are not covered");
    v("covered_rgba", covered_rgba, between(0, 255), "colour of covered ground users");
    v("background_rgba", background_rgba, between(0, 255), "colour of background vehicles (not ground users)");
    v("fleet_rgba", fleet_rgba, any(),
      "a fleet's colours [[r, g, b, a], ...], UABS u the u-th (repeating): its marker, disc and served users");
    v("disc_vertices", disc_vertices, between(8, 1000), "vertices of the coverage disc polygon");
  }
  template <class R>
  void validate(const R& r) const {
    if (fleet_rgba.empty()) r.failField("fleet_rgba", "needs at least one colour");
    for (std::size_t k = 0; k < fleet_rgba.size(); ++k)
      for (const int c : fleet_rgba[k])
        if (c < 0 || c > 255) r.failField("fleet_rgba", "colour " + std::to_string(k) + " has a value outside [0, 255]");
  }
};

/// How to run SUMO.
struct SumoConfig {
  SumoBackend backend = SumoBackend::Embedded;
  std::string sumocfg;                         ///< a .sumocfg; or give net_file
  std::string net_file;                        ///< a .net.xml[.gz]; overrides the sumocfg's net
  std::string osm_file;                        ///< an OpenStreetMap extract, converted by netconvert (if no net_file)
  std::vector<std::string> route_files;        ///< added to the sumocfg's
  std::vector<std::string> additional_files;   ///< added to the sumocfg's
  OutputAdditionals output_additionals = OutputAdditionals::Drop;
  std::string binary;                          ///< TraCI launch: sumo binary; empty = sumo / sumo-gui from PATH
  SumoServer server = SumoServer::Launch;
  std::string host = "localhost";              ///< connect: server host
  int port = 0;                                ///< launch: 0 = a free port; connect: the server's port
  int num_clients = 1;                         ///< TraCI clients of the server (--num-clients)
  int client_order = 1;                        ///< this client's place in each step (SetOrder)
  double step_length_s = 1.0;                  ///< one step (SUMO --step-length)
  double warmup_s = 0.0;                       ///< simulated before t = 0
  double connect_timeout_s = 30.0;
  double step_timeout_s = 30.0;
  std::string output_dir;                      ///< SUMO's logs; empty = a private temporary folder
  std::vector<std::string> extra_args;         ///< more SUMO options, verbatim (argument vector, no shell)
  bool quiet = true;                           ///< --no-warnings (warnings still reach the error log)
  TraciPositions traci_positions = TraciPositions::Auto;
  SumoGuiConfig gui;

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("backend", backend, any(), "embedded: libsumo in process; traci: a sumo server over TraCI");
    v("sumocfg", sumocfg, any(), "SUMO configuration (.sumocfg); or give net_file");
    v("net_file", net_file, any(), "road net (.net.xml or .net.xml.gz); overrides the sumocfg's net-file");
    v("osm_file", osm_file, any(),
      "OpenStreetMap extract (.osm.xml[.gz]) made into the net by netconvert (cached in output_dir); used without net_file");
    v("route_files", route_files, any(), "route files loaded besides the sumocfg's");
    v("additional_files", additional_files, any(), "additional files loaded besides the sumocfg's");
    v("output_additionals", output_additionals, any(),
      "drop: leave out the sumocfg's additional files that write outputs (detectors); keep: load them");
    v("binary", binary, any(), "traci launch: the sumo binary; empty = sumo (or sumo-gui) from PATH");
    v("server", server, any(), "traci: launch a server, or connect to host:port");
    v("host", host, any(), "traci connect: server host");
    v("port", port, between(0, 65535), "traci: server port; launch: 0 = pick a free port");
    v("num_clients", num_clients, between(1, 64), "TraCI clients of the server (sumo --num-clients)");
    v("client_order", client_order, between(1, 1e6), "this client's order in each step (TraCI SetOrder)");
    v("step_length_s", step_length_s, between(0.001, 3600.0), "seconds per step (sumo --step-length)");
    v("warmup_s", warmup_s, between(0.0, 1e7), "seconds simulated before t = 0 (fills the roads)");
    v("connect_timeout_s", connect_timeout_s, between(0.1, 3600.0), "longest wait for a server to accept");
    v("step_timeout_s", step_timeout_s, between(0.1, 86400.0), "longest wait for one step (or reset) of a server");
    v("output_dir", output_dir, any(), "folder for SUMO's error log and server log; empty = private temp folder");
    v("extra_args", extra_args, any(), "further SUMO options, passed verbatim as arguments (never through a shell)");
    v("quiet", quiet, any(), "pass --no-warnings (errors are still reported)");
    v("traci_positions", traci_positions, any(),
      "traci: subscriptions (one per ground user), context (one for the whole net), or auto (context if penetration >= 0.5)");
    v("gui", gui, any(), "sumo-gui live view");
  }
  template <class R>
  void validate(const R& r) const {
    const bool connect = backend == SumoBackend::Traci && server == SumoServer::Connect;
    if (sumocfg.empty() && net_file.empty() && osm_file.empty() && !connect)
      r.failField("sumocfg", "give a .sumocfg, a net_file or an osm_file (only traci connect may go without: it adopts the server's simulation)");
    if (client_order < 1) r.failField("client_order", "must be >= 1");
    if (backend == SumoBackend::Traci && server == SumoServer::Connect && port == 0)
      r.failField("port", "connect needs the server's port");
    if (num_clients > 1 && backend == SumoBackend::Embedded && !gui.enabled)
      r.failField("num_clients", "several TraCI clients need backend \"traci\"");
  }
};

/// A task's traffic on SUMO.
struct SumoTrafficConfig {
  SumoConfig sumo;
  /// Fraction of the scenario's own vehicles (its route files) that are ground users,
  /// sampled per vehicle with selection_seed (penetration.hpp). null = 1 without a
  /// demand, 0 with one (then only the demand's vehicles are ground users).
  std::optional<double> penetration_rate;
  std::uint64_t selection_seed = 0;
  SyntheticDemand demand;                    ///< ground users added to the scenario
  SumoSeedPolicy seed_policy = SumoSeedPolicy::Fixed;
  std::uint32_t sumo_seed = 42;
  Unroutable unroutable = Unroutable::Skip;
  std::optional<Area> area;                  ///< operating area; null = the net boundary
  bool clip_to_area = false;                 ///< report only ground users inside the area
  TrafficMode mode = TrafficMode::Live;
  std::string trace_dir;                     ///< replay: where traces are kept; empty = memory only
  std::string name;                          ///< names the task in messages (e.g. "tasks.json: task 3")

  double penetration() const { return penetration_rate.value_or(demand.vehicles.empty() ? 1.0 : 0.0); }

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("sumo", sumo, any(), "how to run SUMO");
    v("penetration_rate", penetration_rate, probability(),
      "fraction of the scenario's own vehicles that are ground users; null = 1 without demand, 0 with");
    v("selection_seed", selection_seed, any(), "seed of the penetration-rate sampling (the task seed)");
    v("demand", demand, any(), "ground users added to the scenario (synthetic task)");
    v("seed_policy", seed_policy, any(),
      "fixed: sumo_seed in every episode; per_episode: derived from sumo_seed and the episode seed; given: the episode seed is the SUMO seed");
    v("sumo_seed", sumo_seed, between(0, 2147483646), "SUMO --seed (fixed), or the base of per-episode seeds");
    v("unroutable", unroutable, any(), "a ground user without a route: skip (warning) or fail");
    v("area", area, any(), "operating area [m] in SUMO's net frame; null = the net boundary");
    v("clip_to_area", clip_to_area, any(), "report only ground users inside the area");
    v("mode", mode, any(), "live: run SUMO every episode; replay: record each SUMO seed once, replay after");
    v("trace_dir", trace_dir, any(), "replay: folder of trace files (reused across runs); empty = memory only");
    v("name", name, any(), "names the task in messages");
  }
};

/// Who the ground users of a task stream are.
enum class GroundUsers {
  Synthetic,  ///< G synthetic vehicles per task (the paper's urban tasks), the scenario's own vehicles are background
  Scenario,   ///< the scenario's own vehicles at `traffic.penetration_rate`, sampled per task
};

/// A stream of K tasks on one SUMO scenario (the paper's urban experiment, Section IV-B).
struct SumoTaskStreamConfig {
  SumoTrafficConfig traffic;                 ///< the scenario and what every task shares
  GroundUsers ground_users = GroundUsers::Synthetic;
  SyntheticDemandConfig demand;              ///< synthetic: the task distribution (also p_msg for both kinds)
  int k = 50;                                ///< K tasks
  std::uint64_t seed = 0;                    ///< the stream's seed (task i uses deriveSeed(seed, i))
  std::optional<std::array<double, 2>> area_size;  ///< [w, h]: an area of this size centred in the net
  std::string tasks_file;                    ///< synthetic: read the tasks from here; if absent, generate and write it

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("traffic", traffic, any(), "the scenario (SUMO settings, seeds, mode) shared by the tasks");
    v("ground_users", ground_users, any(), "synthetic: G added vehicles per task; scenario: the scenario's own at penetration_rate");
    v("demand", demand, any(), "synthetic task distribution (G, speeds, departures, p_msg, area)");
    v("k", k, between(1, 1e7), "K: number of tasks");
    v("seed", seed, any(), "seed of the task stream");
    v("area_size", area_size, positive(),
      "[w, h] of an operating area centred in the net (paper: [1500, 900]); null = traffic.area or the whole net");
    v("tasks_file", tasks_file, any(), "synthetic: JSON task file to read, or to write when it does not exist yet");
  }
};

/// Makes every relative file name in `config` absolute, relative to `base` (e.g. the
/// folder of the JSON file it came from). Empty names stay empty.
void resolvePaths(SumoConfig& config, const std::filesystem::path& base);

/// The file that names a scenario in logs and messages: the sumocfg, else the net file,
/// else the OpenStreetMap extract ("" for a connect-only configuration).
const std::string& scenarioFile(const SumoConfig& config) noexcept;

/// The SUMO seed of an episode under `policy` (in [0, 2^31 - 2], SUMO's --seed range).
std::uint32_t sumoSeedFor(SumoSeedPolicy policy, std::uint32_t sumo_seed, std::uint64_t episode_seed) noexcept;

}  // namespace uabs::traffic

template <>
struct uabs::config::EnumNames<uabs::traffic::SumoBackend> {
  static constexpr std::array<std::pair<uabs::traffic::SumoBackend, const char*>, 2> values{{
      {uabs::traffic::SumoBackend::Embedded, "embedded"},
      {uabs::traffic::SumoBackend::Traci, "traci"},
  }};
};
template <>
struct uabs::config::EnumNames<uabs::traffic::SumoServer> {
  static constexpr std::array<std::pair<uabs::traffic::SumoServer, const char*>, 2> values{{
      {uabs::traffic::SumoServer::Launch, "launch"},
      {uabs::traffic::SumoServer::Connect, "connect"},
  }};
};
template <>
struct uabs::config::EnumNames<uabs::traffic::OutputAdditionals> {
  static constexpr std::array<std::pair<uabs::traffic::OutputAdditionals, const char*>, 2> values{{
      {uabs::traffic::OutputAdditionals::Drop, "drop"},
      {uabs::traffic::OutputAdditionals::Keep, "keep"},
  }};
};
template <>
struct uabs::config::EnumNames<uabs::traffic::SumoSeedPolicy> {
  static constexpr std::array<std::pair<uabs::traffic::SumoSeedPolicy, const char*>, 3> values{{
      {uabs::traffic::SumoSeedPolicy::Fixed, "fixed"},
      {uabs::traffic::SumoSeedPolicy::PerEpisode, "per_episode"},
      {uabs::traffic::SumoSeedPolicy::Given, "given"},
  }};
};
template <>
struct uabs::config::EnumNames<uabs::traffic::Unroutable> {
  static constexpr std::array<std::pair<uabs::traffic::Unroutable, const char*>, 2> values{{
      {uabs::traffic::Unroutable::Skip, "skip"},
      {uabs::traffic::Unroutable::Fail, "fail"},
  }};
};
template <>
struct uabs::config::EnumNames<uabs::traffic::TrafficMode> {
  static constexpr std::array<std::pair<uabs::traffic::TrafficMode, const char*>, 2> values{{
      {uabs::traffic::TrafficMode::Live, "live"},
      {uabs::traffic::TrafficMode::Replay, "replay"},
  }};
};
template <>
struct uabs::config::EnumNames<uabs::traffic::GroundUsers> {
  static constexpr std::array<std::pair<uabs::traffic::GroundUsers, const char*>, 2> values{{
      {uabs::traffic::GroundUsers::Synthetic, "synthetic"},
      {uabs::traffic::GroundUsers::Scenario, "scenario"},
  }};
};
template <>
struct uabs::config::EnumNames<uabs::traffic::TraciPositions> {
  static constexpr std::array<std::pair<uabs::traffic::TraciPositions, const char*>, 3> values{{
      {uabs::traffic::TraciPositions::Auto, "auto"},
      {uabs::traffic::TraciPositions::Subscriptions, "subscriptions"},
      {uabs::traffic::TraciPositions::Context, "context"},
  }};
};
