#include "uabs/traffic/sumo_traffic.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <spdlog/spdlog.h>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include "api.hpp"
#include "process.hpp"
#include "scenario.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/traffic/penetration.hpp"

namespace uabs::traffic {

namespace fs = std::filesystem;
using sumo_detail::Api;

namespace {

std::atomic<int> g_source_counter{0};

/// A private folder for SUMO's logs, removed with its owner.
class RunDir {
 public:
  explicit RunDir(const std::string& configured) {
    if (configured.empty()) {
      std::string tmpl = (fs::temp_directory_path() / "uabs-sumo-XXXXXX").string();
      if (::mkdtemp(tmpl.data()) == nullptr) throw IoError(tmpl + ": cannot create a temporary folder for SUMO's logs");
      path_ = tmpl;
      owned_ = true;
    } else {
      makeDirectories(configured);
      path_ = fs::absolute(configured).lexically_normal().string();
    }
  }
  ~RunDir() {
    if (owned_) {
      std::error_code ec;
      fs::remove_all(path_, ec);
    }
  }
  RunDir(const RunDir&) = delete;
  RunDir& operator=(const RunDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool owned_ = false;
};

std::vector<Vec2> circle(const Vec2& c, double r, int n) {
  std::vector<Vec2> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
    out.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  }
  return out;
}

/// Disarms the watchdog when a step ends, however it ends.
struct Armed {
  Armed(Api& api, double seconds, const std::string& what) : api_(api) { api_.arm(seconds, what); }
  ~Armed() { api_.disarm(); }
  Armed(const Armed&) = delete;
  Armed& operator=(const Armed&) = delete;
  Api& api_;
};

}  // namespace

/// A configuration that only loads the scenario (no ground users, no GUI, no warm-up):
/// for reading the net and routing.
SumoTrafficConfig netOnlyConfig(const SumoConfig& sumo);

// --- the source ------------------------------------------------------------------------

struct SumoTraffic::Impl final : LiveView {
  SumoTrafficConfig cfg;
  std::string owner;  // names the task in messages
  std::unique_ptr<RunDir> run_dir;
  sumo_detail::Scenario scenario;
  sumo_detail::Connection conn;
  std::unique_ptr<Api> api;
  bool gui = false;
  bool broken = false;  // a failure mid-episode: the next reset starts SUMO afresh
  int episodes = 0;
  bool adopted = false;

  // episode
  std::uint32_t seed = 0;
  int t = 0;
  bool ready = false;
  std::vector<std::string> warnings;
  std::vector<std::string> args;
  double rate = 1.0;
  std::size_t scenario_departed = 0;
  std::size_t scenario_gues = 0;
  std::optional<Area> area_;

  // vehicles
  std::unordered_set<std::string> demand_ids;
  std::vector<std::string> names;
  std::vector<bool> from_demand;
  std::unordered_map<std::string, VehicleId> ids;
  struct Active {
    std::string name;
    std::optional<VehicleId> id;
  };
  std::vector<Active> active;
  std::vector<std::string> departed, arrived;
  std::unordered_set<std::string> gone;
  std::vector<const std::string*> ptrs;
  std::vector<Vec2> pos;
  VehicleFrame frame;

  // live view
  bool drawn = false;
  std::unordered_map<VehicleId, int> colour;  // 1 = ground user, 2 = covered
  std::vector<VehicleId> covered_sorted;
  std::vector<std::string> shots;
  bool shot_pending = false;
  std::chrono::steady_clock::time_point wall_start;

  explicit Impl(SumoTrafficConfig c) : cfg(std::move(c)) {
    gui = cfg.sumo.gui.enabled;
    if (gui) {
      cfg.sumo.backend = SumoBackend::Traci;
      cfg.sumo.server = SumoServer::Launch;
    }
    const int n = ++g_source_counter;
    run_dir = std::make_unique<RunDir>(cfg.sumo.output_dir);
    const std::string stem = run_dir->path() + "/sumo-" + std::to_string(::getpid()) + "-" + std::to_string(n);
    conn.config = cfg.sumo;
    conn.context_positions =
        cfg.sumo.traci_positions == TraciPositions::Context ||
        (cfg.sumo.traci_positions == TraciPositions::Auto && cfg.penetration() >= 0.5);
    conn.error_log = stem + "-errors.log";
    conn.server_log = stem + "-server.log";
    conn.run_dir = run_dir->path();
    if (cfg.sumo.net_file.empty() && !cfg.sumo.osm_file.empty()) {
      // One conversion per OSM content (named by its hash) in the output folder.
      const std::string osm = fs::absolute(cfg.sumo.osm_file).lexically_normal().string();
      std::string bytes;
      try {
        bytes = readFile(osm);
      } catch (const IoError&) {
        throw ConfigError("", "sumo.osm_file", osm + " cannot be read");
      }
      char name[64];
      std::snprintf(name, sizeof name, "osm-%016llx.net.xml.gz", static_cast<unsigned long long>(fnv1a64(bytes)));
      const std::string net = run_dir->path() + "/" + name;
      if (!fs::exists(net)) convertOsm(osm, net);
      cfg.sumo.net_file = net;
    }
    if (gui && cfg.sumo.gui.settings_file.empty()) cfg.sumo.gui.settings_file = writeGuiSettings(stem + "-gui.xml");
    scenario = sumo_detail::prepareScenario(cfg.sumo, run_dir->path(), conn.error_log, gui);
    owner = !cfg.name.empty() ? cfg.name : (scenario.label.empty() ? std::string("sumo traffic") : scenario.label);
    conn.owner = owner;
    if (cfg.sumo.backend == SumoBackend::Traci && cfg.sumo.server == SumoServer::Launch) {
      const std::string wanted = !cfg.sumo.binary.empty() ? cfg.sumo.binary : (gui ? "sumo-gui" : "sumo");
      conn.binary_path = sumo_detail::findExecutable(wanted);
      if (conn.binary_path.empty())
        throw SimulationError(owner + ": SUMO is not installed: '" + wanted +
                              "' is not an executable in PATH, $SUMO_HOME/bin or /usr/share/sumo/bin (install the Debian packages sumo" +
                              (gui ? std::string(" and sumo-gui") : std::string()) + ", or set sumo.binary)");
    }
    for (std::size_t k = 0; k < cfg.demand.vehicles.size(); ++k) demand_ids.insert(cfg.demand.vehicles[k].id);
    rate = cfg.penetration();
    area_ = cfg.area;
    if (gui && !cfg.sumo.gui.screenshot_dir.empty()) makeDirectories(cfg.sumo.gui.screenshot_dir);
  }

  ~Impl() override { close(); }

  /// uabs's sumo-gui settings: white background, vehicles and the UABS POI large enough
  /// to see on a whole-district view.
  std::string writeGuiSettings(const std::string& file) const {
    const auto& g = cfg.sumo.gui;
    char text[1024];
    std::snprintf(text, sizeof text,
                  "<viewsettings>\n"
                  "  <scheme name=\"uabs\">\n"
                  "    <background backgroundColor=\"white\" showGrid=\"0\"/>\n"
                  "    <vehicles vehicleMode=\"0\" vehicleQuality=\"2\" vehicle_minSize=\"1\" vehicle_exaggeration=\"%.2f\""
                  " vehicle_constantSize=\"0\" showBlinker=\"0\"/>\n"
                  "    <pois poi_minSize=\"0\" poi_exaggeration=\"%.2f\" poi_constantSize=\"0\" poiDetail=\"16\""
                  " poiName_show=\"1\" poiName_size=\"60\" poiName_color=\"%d,%d,%d\" poiName_constantSize=\"1\"/>\n"
                  "  </scheme>\n"
                  "  <delay value=\"0\"/>\n"
                  "</viewsettings>\n",
                  g.vehicle_exaggeration, g.uabs_size_m / 2.6, g.uabs_rgba[0], g.uabs_rgba[1], g.uabs_rgba[2]);
    writeFileAtomic(file, text);
    return file;
  }

  std::unique_ptr<Api> makeApi() const {
    return cfg.sumo.backend == SumoBackend::Embedded ? sumo_detail::makeEmbeddedApi(conn) : sumo_detail::makeTraciApi(conn);
  }

  void close() noexcept {
    if (api && api->isOpen() && shot_pending && !broken) {
      try {
        Armed armed(*api, cfg.sumo.step_timeout_s, "the step that takes the last screenshot");
        api->step();
      } catch (...) {
      }
    }
    shot_pending = false;
    if (api) api->close();
    api.reset();
    ready = false;
  }

  void reset(std::uint64_t episode_seed) {
    const bool connect = cfg.sumo.backend == SumoBackend::Traci && cfg.sumo.server == SumoServer::Connect;
    if (broken) {
      if (api) api->close();
      api.reset();
      broken = false;
    }
    ready = false;
    warnings = scenario.warnings;
    seed = traffic::sumoSeedFor(cfg.seed_policy, cfg.sumo_seed, episode_seed);
    args = sumo_detail::argumentsFor(scenario, seed);
    try {
      if (!api) api = makeApi();
      if (!api->isOpen()) {
        Armed armed(*api, std::max(cfg.sumo.step_timeout_s, cfg.sumo.connect_timeout_s), "the start");
        if (connect) {
          api->open({});  // adopt the server's simulation for the first episode
          adopted = true;
          const std::string s = api->option("seed");
          seed = static_cast<std::uint32_t>(std::strtoul(s.c_str(), nullptr, 10));
          args.clear();
        } else {
          api->open(args);
        }
      } else {
        if (connect && scenario.base_args.empty())
          throw SimulationError(owner + ": the connected server's simulation was adopted for the first episode; a second reset needs sumo.sumocfg or sumo.net_file to reload");
        if (shot_pending) {
          Armed armed(*api, cfg.sumo.step_timeout_s, "the step that takes the last screenshot");
          api->step();
          shot_pending = false;
        }
        Armed armed(*api, cfg.sumo.step_timeout_s, "the reset (load)");
        api->load(args);
      }
      Armed armed(*api, cfg.sumo.step_timeout_s + cfg.sumo.warmup_s, "the episode start");
      startEpisode();
    } catch (...) {
      broken = true;
      throw;
    }
    ++episodes;
    ready = true;
  }

  void startEpisode() {
    active.clear();
    frame.clear();
    colour.clear();
    drawn = false;
    scenario_departed = 0;
    scenario_gues = 0;
    if (!area_) area_ = api->netBoundary();
    const double start = api->time();
    const auto warm_steps = static_cast<int>(std::llround(cfg.sumo.warmup_s / cfg.sumo.step_length_s));
    const double t0 = start + static_cast<double>(warm_steps) * cfg.sumo.step_length_s;
    addDemand(t0);
    for (int k = 0; k < warm_steps; ++k) {
      api->step();
      track();
    }
    t = 0;
    fillFrame();
    wall_start = std::chrono::steady_clock::now();
  }

  void addDemand(double t0) {
    const std::string net = scenario.net_file.empty() ? std::string("the server's net") : scenario.net_file;
    for (const auto& v : cfg.demand.vehicles) {
      auto known = [&](const std::string& edge, const char* role) {
        if (!edge.empty() && !api->hasEdge(edge))
          throw SimulationError(owner + ": ground user " + v.id + ": unknown " + role + " edge \"" + edge + "\" (not in " + net + ")");
      };
      known(v.from, "from");
      known(v.to, "to");
      for (const auto& e : v.edges) known(e, "route");
      std::vector<std::string> edges = v.edges;
      std::string why;
      if (edges.empty()) {
        edges = api->findRoute(v.from, v.to, v.vtype, t0 + v.depart_s).edges;
        if (edges.empty()) why = "cannot be routed: no route from \"" + v.from + "\" to \"" + v.to + "\"";
      }
      if (why.empty()) {
        try {
          api->addRoute("uabs!" + v.id, edges);
          api->addVehicle(v.id, "uabs!" + v.id, v.vtype, t0 + v.depart_s, v.max_speed_mps);
        } catch (const SimulationError& e) {
          why = std::string("cannot be added (SUMO refuses its route or id): ") + e.what();
        }
      }
      if (!why.empty()) {
        const std::string text = owner + ": ground user " + v.id + " " + why;
        if (cfg.unroutable == Unroutable::Fail) throw SimulationError(text + " (sumo: unroutable = \"fail\")");
        warnings.push_back(text + "; skipped");
        spdlog::warn("{}; skipped", text);
      }
    }
  }

  /// Applies the last step's departures and arrivals to the active ground users.
  void track() {
    api->departedArrived(departed, arrived);
    gone.clear();
    if (!arrived.empty()) gone.insert(arrived.begin(), arrived.end());
    for (const auto& name : departed) {
      if (gone.count(name) != 0) continue;  // departed and arrived within the step
      const bool demand = demand_ids.count(name) != 0;
      bool gue = demand;
      if (!demand) {
        ++scenario_departed;
        gue = isGroundUser(cfg.selection_seed, name, rate);
        if (gue) ++scenario_gues;
      }
      if (!gue) {
        if (gui) api->setVehicleColor(name, cfg.sumo.gui.background_rgba);
        continue;
      }
      std::optional<VehicleId> id;
      if (const auto it = ids.find(name); it != ids.end()) id = it->second;
      active.push_back({name, id});
      api->watch(name);
    }
    if (!gone.empty()) std::erase_if(active, [&](const Active& a) { return gone.count(a.name) != 0; });
  }

  void fillFrame() {
    ptrs.clear();
    for (const auto& a : active) ptrs.push_back(&a.name);
    api->positions(ptrs, pos);
    frame.clear();
    bool sorted = true;
    bool vanished = false;
    for (std::size_t k = 0; k < active.size(); ++k) {
      const Vec2& p = pos[k];
      if (std::isnan(p.x())) continue;  // not on the road this step
      if (std::isinf(p.x())) {          // removed by SUMO without arriving
        vanished = true;
        continue;
      }
      if (cfg.clip_to_area && !area_->contains(p)) continue;
      auto& a = active[k];
      if (!a.id) {
        const auto [it, fresh] = ids.try_emplace(a.name, static_cast<VehicleId>(names.size()));
        if (fresh) {
          names.push_back(a.name);
          from_demand.push_back(demand_ids.count(a.name) != 0);
        }
        a.id = it->second;
      }
      if (!frame.empty() && frame.back().id > *a.id) sorted = false;
      frame.push_back({*a.id, p});
    }
    if (!sorted) std::sort(frame.begin(), frame.end(), [](const GroundVehicle& x, const GroundVehicle& y) { return x.id < y.id; });
    if (vanished) {
      std::vector<Active> kept;
      kept.reserve(active.size());
      for (std::size_t k = 0; k < active.size(); ++k)
        if (!std::isinf(pos[k].x())) kept.push_back(std::move(active[k]));
      active = std::move(kept);
    }
  }

  void step() {
    if (!ready) throw SimulationError(owner + ": step() before reset()" + (broken ? " (the last reset or step failed)" : ""));
    try {
      Armed armed(*api, cfg.sumo.step_timeout_s, "step " + std::to_string(t + 1));
      api->step();
      track();
      ++t;
      fillFrame();
    } catch (...) {
      broken = true;
      ready = false;
      throw;
    }
  }

  // --- LiveView ---
  void show(const Vec2& uabs, double radius, std::span<const VehicleId> covered) override {
    if (!ready) throw SimulationError(owner + ": live view: show() before reset()");
    const auto& g = cfg.sumo.gui;
    try {
      Armed armed(*api, cfg.sumo.step_timeout_s, "the live view update at step " + std::to_string(t));
      const double r = std::max(radius, 0.5);
      if (!drawn) {
        api->setView("View #0", g.view.value_or(*area_));
        api->addPolygon("uabs_coverage", circle(uabs, r, g.disc_vertices), g.disc_rgba, -1);  // under the roads
        api->addPolygon("uabs_marker", circle(uabs, 0.5 * g.uabs_size_m, 4), g.uabs_rgba, 130);
        api->addPoi("uabs", uabs, g.uabs_rgba, g.uabs_size_m);
        drawn = true;
      } else {
        api->setPolygon("uabs_coverage", circle(uabs, r, g.disc_vertices));
        api->setPolygon("uabs_marker", circle(uabs, 0.5 * g.uabs_size_m, 4));
        api->movePoi("uabs", uabs);
      }
      covered_sorted.assign(covered.begin(), covered.end());
      std::sort(covered_sorted.begin(), covered_sorted.end());
      for (const auto& v : frame) {
        const int want = std::binary_search(covered_sorted.begin(), covered_sorted.end(), v.id) ? 2 : 1;
        auto& have = colour[v.id];
        if (have == want) continue;
        api->setVehicleColor(names[v.id], want == 2 ? g.covered_rgba : g.ground_user_rgba);
        have = want;
      }
      if (!g.screenshot_dir.empty() && t % g.screenshot_every == 0) {
        char file[64];
        std::snprintf(file, sizeof file, "uabs_e%03d_t%05d.png", episodes - 1, t);
        const std::string path = (fs::absolute(g.screenshot_dir) / file).string();
        api->screenshot("View #0", path, g.window_size[0], g.window_size[1]);
        shots.push_back(path);
        shot_pending = true;
      }
    } catch (...) {
      broken = true;
      ready = false;
      throw;
    }
    if (g.realtime > 0.0) {
      const auto due = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>(t * cfg.sumo.step_length_s / g.realtime));
      std::this_thread::sleep_until(due);
    }
  }
  const std::vector<std::string>& screenshots() const override { return shots; }
};

SumoTraffic::SumoTraffic(SumoTrafficConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
SumoTraffic::~SumoTraffic() = default;

void SumoTraffic::reset(std::uint64_t seed) { impl_->reset(seed); }
void SumoTraffic::step() { impl_->step(); }
int SumoTraffic::time() const { return impl_->t; }
const VehicleFrame& SumoTraffic::vehicles() const { return impl_->frame; }
const std::string& SumoTraffic::name(VehicleId id) const { return impl_->names.at(id); }
double SumoTraffic::stepLength() const { return impl_->cfg.sumo.step_length_s; }
bool SumoTraffic::deterministic() const { return impl_->cfg.seed_policy == SumoSeedPolicy::Fixed; }
LiveView* SumoTraffic::liveView() { return impl_->gui ? impl_.get() : nullptr; }
void SumoTraffic::close() { impl_->close(); }
bool SumoTraffic::running() const { return impl_->api && impl_->api->isOpen(); }
std::uint32_t SumoTraffic::sumoSeed() const { return impl_->seed; }
std::uint32_t SumoTraffic::sumoSeedFor(std::uint64_t seed) const {
  return traffic::sumoSeedFor(impl_->cfg.seed_policy, impl_->cfg.sumo_seed, seed);
}
int SumoTraffic::port() const { return impl_->api ? impl_->api->port() : 0; }
int SumoTraffic::serverPid() const { return impl_->api ? impl_->api->pid() : 0; }
bool SumoTraffic::isDemandVehicle(VehicleId id) const { return impl_->from_demand.at(id); }
std::size_t SumoTraffic::scenarioVehiclesDeparted() const { return impl_->scenario_departed; }
std::size_t SumoTraffic::scenarioGroundUsersDeparted() const { return impl_->scenario_gues; }
const std::vector<std::string>& SumoTraffic::warnings() const { return impl_->warnings; }
const std::vector<std::string>& SumoTraffic::arguments() const { return impl_->args; }
const SumoTrafficConfig& SumoTraffic::config() const { return impl_->cfg; }

Area SumoTraffic::area() const {
  if (impl_->area_) return *impl_->area_;
  throw SimulationError(impl_->owner + ": the net boundary is known after the first reset()");
}

NetInfo SumoTraffic::netInfo() {
  if (!running()) throw SimulationError(impl_->owner + ": netInfo() needs a running simulation (call reset() first)");
  NetInfo n;
  n.source = impl_->scenario.label;
  n.boundary = impl_->api->netBoundary();
  n.edges = impl_->api->edges();
  return n;
}

RouteFound SumoTraffic::findRoute(const std::string& from, const std::string& to, const std::string& vtype) {
  if (!running()) throw SimulationError(impl_->owner + ": findRoute() needs a running simulation (call reset() first)");
  return impl_->api->findRoute(from, to, vtype, -1.0);
}

std::string SumoTraffic::describe() const {
  const auto& c = impl_->cfg;
  std::string s = "libsumo";
  if (c.sumo.backend == SumoBackend::Traci) {
    if (impl_->api && impl_->api->isOpen()) {
      s = impl_->api->describe();
    } else if (c.sumo.server == SumoServer::Launch) {
      s = "traci " + fs::path(impl_->conn.binary_path).filename().string();
    } else {
      s = "traci server " + c.sumo.host + ":" + std::to_string(c.sumo.port);
    }
  }
  s += ": " + (impl_->scenario.label.empty() ? std::string("server's simulation") : fs::path(impl_->scenario.label).filename().string());
  if (!c.demand.vehicles.empty()) s += ", " + std::to_string(c.demand.vehicles.size()) + " synthetic ground users";
  const double rate = c.penetration();
  if (rate > 0.0) s += ", penetration " + std::to_string(rate).substr(0, 5) + " of the scenario's vehicles";
  if (c.seed_policy == SumoSeedPolicy::Fixed) {
    s += ", SUMO seed " + std::to_string(impl_->episodes > 0 ? impl_->seed : traffic::sumoSeedFor(c.seed_policy, c.sumo_seed, 0));
  } else {
    s += std::string(", SUMO seed ") + (c.seed_policy == SumoSeedPolicy::Given ? "given" : "per episode") +
         (impl_->episodes > 0 ? " (now " + std::to_string(impl_->seed) + ")" : std::string());
  }
  return s;
}

// --- factory and helpers ---------------------------------------------------------------

SumoTrafficConfig effectiveConfig(const SumoTrafficConfig& config) {
  SumoTrafficConfig c = config;
  if (c.sumo.gui.enabled) {
    c.sumo.backend = SumoBackend::Traci;
    c.sumo.server = SumoServer::Launch;
    c.mode = TrafficMode::Live;
  }
  return c;
}

std::string trafficKey(const SumoTrafficConfig& config) {
  config::Json j;
  j["format"] = "uabs-traffic-key-1";
  config::Json files = config::Json::array();
  for (const auto& f : sumo_detail::scenarioInputs(config.sumo)) {
    std::string bytes;
    try {
      bytes = readFile(f);
    } catch (const IoError&) {
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes)));
    files.push_back(fs::path(f).filename().string() + ":" + hex);
  }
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
  std::unique_ptr<TrafficSource> make() override { return std::make_unique<SumoTraffic>(c_); }
  std::uint64_t sumoSeed(std::uint64_t seed) const override { return sumoSeedFor(c_.seed_policy, c_.sumo_seed, seed); }
  bool fixedSeed() const override { return c_.seed_policy == SumoSeedPolicy::Fixed; }
  std::string describe() const override {
    std::string s = c_.sumo.backend == SumoBackend::Embedded ? "libsumo" : "traci";
    const std::string& f = !c_.sumo.sumocfg.empty() ? c_.sumo.sumocfg : c_.sumo.net_file;
    s += ": " + fs::path(f).filename().string();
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

config::Json taskDescription(const SumoTask& t) {
  config::Json j;
  j["index"] = t.task.index;
  j["seed"] = t.task.seed;
  const auto& c = t.traffic;
  j["scenario"] = !c.sumo.sumocfg.empty() ? c.sumo.sumocfg : (!c.sumo.net_file.empty() ? c.sumo.net_file : c.sumo.osm_file);
  j["ground_users"] = c.demand.vehicles.empty() ? "scenario" : "synthetic";
  j["G"] = t.task.demand.vehicles.size();
  j["penetration_rate"] = c.penetration();
  j["area"] = config::toJson(t.task.area);
  j["uabs_start"] = t.task.uabs_start;
  j["p_msg"] = t.task.p_msg;
  j["seed_policy"] = config::enumName(c.seed_policy);
  j["sumo_seed"] = c.sumo_seed;
  j["mode"] = config::enumName(c.mode);
  j["backend"] = config::enumName(effectiveConfig(c).sumo.backend);
  return j;
}

SumoTrafficConfig netOnlyConfig(const SumoConfig& sumo) {
  SumoTrafficConfig t;
  t.sumo = sumo;
  t.sumo.gui = SumoGuiConfig{};
  t.sumo.warmup_s = 0.0;
  t.penetration_rate = 0.0;
  return t;
}

void convertOsm(const std::string& osm_file, const std::string& net_file, double timeout_s) {
  const std::string netconvert = sumo_detail::findExecutable("netconvert");
  if (netconvert.empty())
    throw SimulationError(osm_file + ": SUMO is not installed: 'netconvert' is not in PATH (install the Debian package sumo)");
  const std::string osm = fs::absolute(osm_file).lexically_normal().string();
  const std::string out = fs::absolute(net_file).lexically_normal().string();
  if (!fs::is_regular_file(osm)) throw ConfigError(osm, "", "OpenStreetMap file does not exist");
  const std::string folder = fs::path(out).parent_path().string();
  makeDirectories(folder);
  const std::string tmp = out + ".part" + std::to_string(::getpid()) + (out.size() > 3 && out.substr(out.size() - 3) == ".gz" ? ".gz" : "");
  const std::string log = out + ".log";
  sumo_detail::ServerProcess p(netconvert,
                               {"--osm-files", osm, "-o", tmp, "--geometry.remove", "--ramps.guess", "--junctions.join",
                                "--tls.guess-signals", "--tls.discard-simple", "--tls.join", "--keep-edges.by-vclass", "passenger",
                                "--remove-edges.isolated", "--no-warnings", "--output.street-names", "true"},
                               folder, log);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (p.alive() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (p.alive()) {
    p.kill();
    p.stop(std::chrono::milliseconds(2000));
    std::error_code ec;
    fs::remove(tmp, ec);
    throw SimulationError(osm + ": netconvert did not finish within " + std::to_string(static_cast<int>(timeout_s)) + " s");
  }
  const std::string status = p.exitText();
  if (status != "exited with status 0" || !fs::exists(tmp)) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw SimulationError(osm + ": netconvert failed (" + status + "); last lines of " + log + ":\n" + p.logTail(8));
  }
  fs::rename(tmp, out);
}

NetInfo readNetInfo(const SumoConfig& sumo) {
  SumoTraffic src(netOnlyConfig(sumo));
  src.reset(0);
  NetInfo n = src.netInfo();
  src.close();
  return n;
}

std::vector<SyntheticTask> generateSyntheticTasks(const SumoConfig& sumo, const SyntheticDemandConfig& demand, int k,
                                                  std::uint64_t seed) {
  SumoTraffic src(netOnlyConfig(sumo));
  src.reset(0);
  const NetInfo net = src.netInfo();
  const Router router = [&](const std::string& from, const std::string& to) { return src.findRoute(from, to, demand.vtype); };
  auto tasks = generateSyntheticTasks(net, router, demand, k, seed);
  src.close();
  return tasks;
}

Area centredArea(const Area& net, double w, double h) {
  const Vec2 c = net.center();
  Area a{c.x() - 0.5 * w, c.y() - 0.5 * h, c.x() + 0.5 * w, c.y() + 0.5 * h};
  a.x_min = std::max(a.x_min, net.x_min);
  a.y_min = std::max(a.y_min, net.y_min);
  a.x_max = std::min(a.x_max, net.x_max);
  a.y_max = std::min(a.y_max, net.y_max);
  return a;
}

std::vector<SumoTask> makeSumoTaskStream(const SumoTaskStreamConfig& config) {
  const SumoTrafficConfig& base = config.traffic;
  const std::string where = base.name.empty() ? std::string("task stream") : base.name;
  // The operating area.
  std::optional<Area> area = base.area;
  std::optional<NetInfo> net;
  if (!area || config.ground_users == GroundUsers::Synthetic) {
    const bool need_net = !(config.ground_users == GroundUsers::Synthetic && !config.tasks_file.empty() && fs::exists(config.tasks_file));
    if (need_net || !area) net = readNetInfo(base.sumo);
  }
  if (!area) {
    area = net->boundary;
    if (config.area_size) area = centredArea(net->boundary, (*config.area_size)[0], (*config.area_size)[1]);
  }
  if (!area->valid()) throw ConfigError("", "area", where + ": the operating area is empty");

  std::vector<SumoTask> out;
  if (config.ground_users == GroundUsers::Synthetic) {
    std::vector<SyntheticTask> tasks;
    if (!config.tasks_file.empty() && fs::exists(config.tasks_file)) {
      tasks = readTasksFile(config.tasks_file);
      if (static_cast<int>(tasks.size()) < config.k)
        throw ConfigError(config.tasks_file, "tasks", "holds " + std::to_string(tasks.size()) + " tasks, the stream needs k = " +
                                                          std::to_string(config.k));
      tasks.resize(static_cast<std::size_t>(config.k));
    } else {
      SyntheticDemandConfig d = config.demand;
      d.area = area;
      // Route with one short simulation (closed again before any task runs).
      SumoTraffic router(netOnlyConfig(base.sumo));
      router.reset(0);
      const Router route = [&](const std::string& from, const std::string& to) { return router.findRoute(from, to, d.vtype); };
      tasks = generateSyntheticTasks(*net, route, d, config.k, config.seed);
      router.close();
      if (!config.tasks_file.empty()) writeTasksFile(config.tasks_file, tasks);
    }
    for (const auto& t : tasks) out.push_back({t, synthesizedTaskConfig(base, t)});
  } else {
    for (int i = 0; i < config.k; ++i) {
      SumoTask st;
      st.task.index = i;
      st.task.seed = deriveSeed(config.seed, static_cast<std::uint64_t>(i));
      st.task.area = *area;
      Rng rng(st.task.seed);
      st.task.uabs_start = {rng.uniform(area->x_min, area->x_max), rng.uniform(area->y_min, area->y_max)};
      const auto& d = config.demand;
      st.task.p_msg = d.p_msg_max > d.p_msg_min ? rng.uniform(d.p_msg_min, d.p_msg_max) : d.p_msg_min;
      st.traffic = base;
      st.traffic.area = *area;
      st.traffic.selection_seed = st.task.seed;
      st.traffic.name = where + " task " + std::to_string(i);
      out.push_back(std::move(st));
    }
  }
  return out;
}

SumoTrafficConfig synthesizedTaskConfig(const SumoTrafficConfig& base, const SyntheticTask& task) {
  SumoTrafficConfig c = base;
  c.demand = task.demand;
  c.area = task.area;
  c.selection_seed = task.seed;
  c.name = (base.name.empty() ? std::string("synthetic") : base.name) + " task " + std::to_string(task.index);
  return c;
}

}  // namespace uabs::traffic
