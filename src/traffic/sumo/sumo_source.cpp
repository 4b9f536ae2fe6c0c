// The live SUMO source: SumoTraffic and its Impl (start, reset, step, the ground users' frames).
#include "uabs/traffic/sumo_traffic.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <thread>
#include <filesystem>
#include <spdlog/spdlog.h>
#include <unordered_map>
#include <unordered_set>

#include "api.hpp"
#include "gui_view.hpp"
#include "internal.hpp"
#include "process.hpp"
#include "run_dir.hpp"
#include "scenario.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/traffic/penetration.hpp"

namespace uabs::traffic {

namespace fs = std::filesystem;
using sumo_detail::Api;
using sumo_detail::Armed;
using sumo_detail::GuiView;
using sumo_detail::RunDir;

namespace {

std::atomic<int> g_source_counter{0};

}  // namespace

// --- the source ------------------------------------------------------------------------

struct SumoTraffic::Impl final : sumo_detail::GuiHost {
  SumoTrafficConfig cfg;
  std::string owner;  // names the task in messages
  std::unique_ptr<RunDir> run_dir;
  sumo_detail::Scenario scenario;
  sumo_detail::Connection conn;
  std::unique_ptr<Api> api;
  std::optional<sumo_detail::ServerProcess> left_running;  // a launched server close() left to its other clients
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
  double sim_time = 0.0;  // SUMO's clock after the last step
  int expected = -1;      // vehicles SUMO still expects
  int reloads = 0;        // times the clock went back (another TraCI client reloaded)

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

  // live view (GUI mode only)
  std::unique_ptr<GuiView> view;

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
    if (cfg.sumo.net_file.empty() && !cfg.sumo.osm_file.empty())
      cfg.sumo.net_file = sumo_detail::cachedOsmNet(cfg.sumo.osm_file, run_dir->path());
    if (gui && cfg.sumo.gui.settings_file.empty())
      cfg.sumo.gui.settings_file = sumo_detail::writeGuiSettings(cfg.sumo.gui, stem + "-gui.xml");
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
    if (gui) view = std::make_unique<GuiView>(*this, owner, cfg.sumo);  // creates the screenshot folder
  }

  ~Impl() override {
    close();
    stopLeftRunning();
  }

  void stopLeftRunning() noexcept {
    if (left_running) left_running->stop(std::chrono::milliseconds(5000));
    left_running.reset();
  }

  std::unique_ptr<Api> makeApi() const {
    return cfg.sumo.backend == SumoBackend::Embedded ? sumo_detail::makeEmbeddedApi(conn) : sumo_detail::makeTraciApi(conn);
  }

  bool shotPending() const { return view && view->shotPending(); }

  void close() noexcept {
    if (api && api->isOpen() && shotPending() && !broken) {
      try {
        Armed armed(*api, cfg.sumo.step_timeout_s, "the step that takes the last screenshot");
        api->step();
      } catch (...) {
      }
    }
    if (view) view->shotTaken();
    if (api) {
      api->close();
      if (auto server = api->takeServer()) {
        stopLeftRunning();
        left_running = std::move(server);
      }
    }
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
    stopLeftRunning();  // the server of the last episode, if its other clients kept it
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
        if (shotPending()) {
          Armed armed(*api, cfg.sumo.step_timeout_s, "the step that takes the last screenshot");
          api->step();
          view->shotTaken();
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
    if (view) view->newEpisode();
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
    api->clock(sim_time, expected);
    if (view) view->startClock();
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
      const double before = sim_time;
      api->clock(sim_time, expected);
      if (sim_time + 1e-9 < before) {  // another client reloaded: every vehicle we watched is gone
        ++reloads;
        spdlog::warn("{}: the simulation was reloaded by another client (clock {} s -> {} s)", owner, before, sim_time);
        active.clear();
      }
      fillFrame();
    } catch (...) {
      broken = true;
      ready = false;
      throw;
    }
  }

  // --- what the live view draws from (GuiHost) ---
  Api* episodeApi() override { return ready ? api.get() : nullptr; }
  int episodeIndex() const override { return episodes - 1; }
  int episodeStep() const override { return t; }
  const VehicleFrame& groundUsers() const override { return frame; }
  const std::string& vehicleName(VehicleId id) const override { return names[id]; }
  const Area& operatingArea() const override { return *area_; }
  void viewFailed() override {
    broken = true;
    ready = false;
  }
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
LiveView* SumoTraffic::liveView() const { return impl_->view.get(); }
void SumoTraffic::close() { impl_->close(); }
bool SumoTraffic::running() const { return impl_->api && impl_->api->isOpen(); }
std::uint32_t SumoTraffic::sumoSeed() const { return impl_->seed; }
std::uint32_t SumoTraffic::sumoSeedFor(std::uint64_t seed) const {
  return traffic::sumoSeedFor(impl_->cfg.seed_policy, impl_->cfg.sumo_seed, seed);
}
double SumoTraffic::simulationTime() const { return impl_->sim_time; }
int SumoTraffic::expectedVehicles() const { return impl_->expected; }
int SumoTraffic::reloads() const { return impl_->reloads; }
std::optional<double> SumoTraffic::endTime() {
  if (!running()) return std::nullopt;
  std::string e;
  {
    Armed armed(*impl_->api, impl_->cfg.sumo.step_timeout_s, "getOption end");
    e = impl_->api->option("end");
  }
  char* end = nullptr;
  const double v = std::strtod(e.c_str(), &end);
  if (end == e.c_str() || v < 0.0) return std::nullopt;  // no --end (SUMO reports -1)
  return v;
}
int SumoTraffic::serverLeftRunning() const {
  return impl_->left_running ? static_cast<int>(impl_->left_running->pid()) : 0;
}

bool SumoTraffic::awaitServer(const std::function<bool()>& give_up) {
  auto& server = impl_->left_running;
  if (!server) return true;
  while (server->alive()) {
    if (give_up()) {
      server->stop(std::chrono::milliseconds(0));
      server.reset();
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  server.reset();
  return true;
}

int SumoTraffic::port() const { return impl_->api ? impl_->api->port() : 0; }
int SumoTraffic::serverPid() const { return impl_->api ? impl_->api->pid() : 0; }
bool SumoTraffic::isDemandVehicle(VehicleId id) const { return impl_->from_demand.at(id); }
std::size_t SumoTraffic::scenarioVehiclesDeparted() const { return impl_->scenario_departed; }
std::size_t SumoTraffic::scenarioGroundUsersDeparted() const { return impl_->scenario_gues; }
const std::vector<std::string>& SumoTraffic::warnings() const { return impl_->warnings; }
const std::vector<std::string>& SumoTraffic::arguments() const { return impl_->args; }
const SumoTrafficConfig& SumoTraffic::config() const { return impl_->cfg; }

LiveFacts SumoTraffic::facts() const {
  LiveFacts f;
  f.trace_key = impl_->cfg.name;
  f.seed = sumoSeed();
  f.warmup_s = impl_->cfg.sumo.warmup_s;
  f.arguments = impl_->args;
  f.port = port();
  f.server_pid = serverPid();
  f.backend = impl_->cfg.sumo.backend == SumoBackend::Embedded ? "embedded" : "traci";
  return f;
}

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

}  // namespace uabs::traffic
