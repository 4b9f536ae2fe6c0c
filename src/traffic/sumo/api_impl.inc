// The one implementation of sumo_detail::Api (the SUMO calls), compiled twice:
//   api_libsumo.cpp  includes <libsumo/libsumo.h>  then this file -> makeEmbeddedApi()
//   api_libtraci.cpp includes <libsumo/libtraci.h> then this file -> makeTraciApi()
// `namespace S = LIBSUMO_NAMESPACE` is libsumo or libtraci; the few differences (the
// connection, how positions and departures are fetched) are under #ifdef LIBTRACI. What
// the TraCI side does besides SUMO calls (server launch, ports, sockets, watchdog) is in
// TraciConnection (traci_connection.hpp/.cpp, used by the libtraci build only); the
// TraCI-only members of ApiImpl (launch/connect, subscriptions) are defined in
// api_libtraci.cpp after it includes this file.
// Everything is in an anonymous namespace: the two compilations never meet at link time.

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <new>
#include <stdexcept>
#include <unordered_set>

#include "api.hpp"
#include "internal.hpp"
#include "uabs/core/error.hpp"
#ifdef LIBTRACI
#include "traci_connection.hpp"
#else
#include <unistd.h>

#include "process.hpp"
#include "stderr_capture.hpp"
#include "uabs/traffic/sumo_traffic.hpp"
#endif

namespace uabs::traffic::sumo_detail {

namespace {

namespace S = LIBSUMO_NAMESPACE;

libsumo::TraCIColor color(const std::array<int, 4>& c) { return libsumo::TraCIColor(c[0], c[1], c[2], c[3]); }

libsumo::TraCIPositionVector shapeOf(const std::vector<Vec2>& shape) {
  libsumo::TraCIPositionVector v;
  for (const auto& p : shape) {
    libsumo::TraCIPosition q;
    q.x = p.x();
    q.y = p.y();
    v.value.push_back(q);
  }
  return v;
}

Vec2 positionOf(const libsumo::TraCIPosition& p) {
  // SUMO reports a vehicle that is not on the road (teleporting, ...) with an invalid position.
  if (!(p.x > -1.0e6 && p.y > -1.0e6) || !std::isfinite(p.x) || !std::isfinite(p.y))
    return Vec2(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN());
  return Vec2(p.x, p.y);
}

#ifndef LIBTRACI
// libsumo holds one simulation per process: at most one embedded Api may be open.
std::mutex g_embedded_mutex;
const void* g_embedded_owner = nullptr;
std::string g_embedded_what;
#endif

class ApiImpl final : public Api {
 public:
#ifndef LIBTRACI
  explicit ApiImpl(const Connection& c) : c_(c) {}
#else
  explicit ApiImpl(const Connection& c) : traci_(c), c_(c) {}
#endif
  ~ApiImpl() override {
    close();
#ifndef LIBTRACI
    watchdog_.disarm();
    if (stderr_fd_ >= 0) ::close(stderr_fd_);
#endif
  }

  void open(const std::vector<std::string>& args) override {
#ifndef LIBTRACI
    {
      std::lock_guard lock(g_embedded_mutex);
      if (g_embedded_owner != nullptr && g_embedded_owner != this)
        throw SimulationError(c_.owner + ": libsumo (sumo.backend \"embedded\") runs one simulation per process and one is live (" +
                              g_embedded_what + "); close that source first (destroy it or call close()), or use sumo.backend \"traci\" to run several");
      g_embedded_owner = this;
      g_embedded_what = c_.owner;
    }
    std::vector<std::string> cmd{"sumo"};
    cmd.insert(cmd.end(), args.begin(), args.end());
    StderrCapture capture(c_.run_dir + "/libsumo-stderr.log");
    try {
      S::Simulation::start(cmd);
      capture.finish(true);
    } catch (...) {
      captured_ = capture.finish(false);
      try {
        S::Simulation::close();
      } catch (...) {
      }
      release();
      open_ = true;  // for rethrow's message
      try {
        rethrow("start");
      } catch (...) {
        open_ = false;
        captured_.clear();
        throw;
      }
    }
    open_ = true;
#else
    if (c_.config.server == SumoServer::Launch) {
      launch(args);
    } else {
      connect();
    }
    open_ = true;
    if (c_.config.server == SumoServer::Connect && !args.empty()) load(args);
    subscribeSimulation();
#endif
    loadEdges();
  }

  void load(const std::vector<std::string>& args) override {
#ifndef LIBTRACI
    StderrCapture capture(c_.run_dir + "/libsumo-stderr.log");
    try {
      call("reset (load)", [&] { S::Simulation::load(args); });
      capture.finish(true);
    } catch (const SimulationError& e) {
      const std::string errors = errorMessages(capture.finish(false));
      std::string text = e.what();
      if (!errors.empty()) text += " [SUMO: " + errors + "]";
      throw SimulationError(text);
    }
#else
    call("reset (load)", [&] { S::Simulation::load(args); });
    subscribeSimulation();
#endif
  }

  void close() noexcept override {
    if (!open_) return;
    open_ = false;
#ifndef LIBTRACI
    try {
      S::Simulation::close();
    } catch (...) {
    }
    release();
#else
    closeTraci();
#endif
  }

  std::optional<ServerProcess> takeServer() noexcept override;  // (api_libsumo.cpp, api_libtraci.cpp)

  bool isOpen() const override { return open_; }

  double time() override {
    double t = 0.0;
    call("getTime", [&] { t = S::Simulation::getTime(); });
    return t;
  }

  void step() override {
    call("the simulation step", [&] { S::Simulation::step(); });
  }

  void departedArrived(std::vector<std::string>& departed, std::vector<std::string>& arrived) override {
#ifndef LIBTRACI
    call("departed/arrived lists", [&] {
      departed = S::Simulation::getDepartedIDList();
      arrived = S::Simulation::getArrivedIDList();
    });
#else
    subscribedDepartures(departed, arrived);
#endif
  }

  void clock(double& time, int& expected) override {
#ifdef LIBTRACI
    if (sub_time_ >= 0.0 && sub_expected_ >= 0) {
      time = sub_time_;
      expected = sub_expected_;
      sub_seen_ = true;
      return;
    }
    if (sub_seen_) subscribeSimulation();  // results stopped coming: the subscription was dropped by a reload
#endif
    call("clock", [&] {
      time = S::Simulation::getTime();
      expected = S::Simulation::getMinExpectedNumber();
    });
  }

  void watch(const std::string& vehicle) override {
#ifdef LIBTRACI
    if (c_.context_positions) return;  // the context subscription covers every vehicle
    call("subscribe to vehicle " + vehicle, [&] { S::Vehicle::subscribe(vehicle, std::vector<int>{libsumo::VAR_POSITION}); });
#else
    (void)vehicle;
#endif
  }

  void positions(const std::vector<const std::string*>& vehicles, std::vector<Vec2>& out) override {
    out.resize(vehicles.size());
#ifndef LIBTRACI
    call("vehicle positions", [&] {
      for (std::size_t k = 0; k < vehicles.size(); ++k) {
        try {
          out[k] = positionOf(S::Vehicle::getPosition(*vehicles[k]));
        } catch (const libsumo::TraCIException&) {
          out[k] = Vec2(std::numeric_limits<double>::infinity(), 0.0);  // removed without arriving
        }
      }
    });
#else
    subscribedPositions(vehicles, out);
#endif
  }

  std::string option(const std::string& name) override {
    std::string v;
    call("getOption " + name, [&] { v = S::Simulation::getOption(name); });
    return v;
  }

  Area netBoundary() override {
    Area a;
    call("net boundary", [&] {
      const auto b = S::Simulation::getNetBoundary();
      if (b.value.size() >= 2) a = Area{b.value[0].x, b.value[0].y, b.value[1].x, b.value[1].y};
    });
    return a;
  }

  std::vector<NetEdge> edges() override {
    std::vector<NetEdge> out;
    call("net edges", [&] {
      for (const auto& id : S::Edge::getIDList()) {
        if (id.empty() || id[0] == ':') continue;  // internal junction edges
        NetEdge e;
        e.id = id;
        const int lanes = S::Edge::getLaneNumber(id);
        bool passenger = false;
        for (int l = 0; l < lanes; ++l) {
          const std::string lane = id + "_" + std::to_string(l);
          const auto allowed = S::Lane::getAllowed(lane);
          if (allowed.empty() || std::find(allowed.begin(), allowed.end(), "passenger") != allowed.end()) passenger = true;
          if (l == 0) {
            e.length_m = S::Lane::getLength(lane);
            const auto shape = S::Lane::getShape(lane);
            if (!shape.value.empty()) {
              e.start = Vec2(shape.value.front().x, shape.value.front().y);
              e.end = Vec2(shape.value.back().x, shape.value.back().y);
            }
          }
        }
        e.passenger = passenger;
        out.push_back(std::move(e));
      }
    });
    return out;
  }

  bool hasEdge(const std::string& edge) override { return edges_.count(edge) != 0; }

  RouteFound findRoute(const std::string& from, const std::string& to, const std::string& vtype, double depart) override {
    RouteFound r;
    try {
      select();
      const auto stage = S::Simulation::findRoute(from, to, vtype, depart, 0);
      r.edges = stage.edges;
      r.length_m = stage.length;
    } catch (const libsumo::TraCIException&) {
      // SUMO reports "no route" as an error for some inputs (e.g. an edge that forbids the vClass).
      r.edges.clear();
    } catch (...) {
      rethrow("findRoute " + from + " -> " + to);
    }
    return r;
  }

  void addRoute(const std::string& id, const std::vector<std::string>& edges) override {
    call("add route " + id, [&] { S::Route::add(id, edges); });
  }

  void addVehicle(const std::string& id, const std::string& route, const std::string& vtype, double depart,
                  double max_speed) override {
    bool valid = true;
    call("add vehicle " + id, [&] {
      S::Vehicle::add(id, route, vtype.empty() ? std::string("DEFAULT_VEHTYPE") : vtype, numberText(depart), "best", "base", "max");
      valid = S::Vehicle::isRouteValid(id);
      if (valid) {
        S::Vehicle::setMaxSpeed(id, max_speed);
      } else {
        S::Vehicle::remove(id);
      }
    });
    if (!valid) throw SimulationError("SUMO finds its route invalid (consecutive edges not connected, or closed to its vClass)");
  }

  bool hasGui() override {
    bool g = false;
    call("hasGUI", [&] { g = S::Simulation::hasGUI(); });
    return g;
  }

  void addPoi(const std::string& id, const Vec2& p, const std::array<int, 4>& rgba, double size) override {
    call("add POI " + id, [&] { S::POI::add(id, p.x(), p.y(), color(rgba), "uabs", 120, "", size, size); });
  }
  void movePoi(const std::string& id, const Vec2& p) override {
    call("move POI " + id, [&] { S::POI::setPosition(id, p.x(), p.y()); });
  }
  void addPolygon(const std::string& id, const std::vector<Vec2>& shape, const std::array<int, 4>& rgba, int layer) override {
    call("add polygon " + id, [&] { S::Polygon::add(id, shapeOf(shape), color(rgba), true, "uabs", layer); });
  }
  void setPolygon(const std::string& id, const std::vector<Vec2>& shape) override {
    call("move polygon " + id, [&] { S::Polygon::setShape(id, shapeOf(shape)); });
  }
  void setVehicleColor(const std::string& id, const std::array<int, 4>& rgba) override {
    call("colour vehicle " + id, [&] { S::Vehicle::setColor(id, color(rgba)); });
  }
  void setView(const std::string& view, const Area& a) override {
    call("set GUI view", [&] { S::GUI::setBoundary(view, a.x_min, a.y_min, a.x_max, a.y_max); });
  }
  void screenshot(const std::string& view, const std::string& file, int width, int height) override {
    call("screenshot " + file, [&] { S::GUI::screenshot(view, file, width, height); });
  }

  void arm(double seconds, const std::string& what) override {
#ifdef LIBTRACI
    traci_.arm(seconds, what);
#else
    // libsumo runs on the caller's thread and a call into it cannot be interrupted: a call
    // that does not return in time ends the process (hangExit), which leaves its state as a
    // kill -9 would (every uabs state folder survives that, and a restart resumes). Armed
    // every step: nothing is built here but what the watchdog keeps.
    if (stderr_fd_ < 0) stderr_fd_ = ::dup(STDERR_FILENO);  // fd 2 is SUMO's capture during a start
    watchdog_.arm(seconds, [this] { hangExit(); }, what);
#endif
  }
  void disarm() override {
#ifdef LIBTRACI
    traci_.disarm();
#else
    watchdog_.disarm();
#endif
  }

  int port() const override {
#ifdef LIBTRACI
    return traci_.port();
#else
    return 0;
#endif
  }
  int pid() const override {
#ifdef LIBTRACI
    return traci_.pid();
#else
    return 0;
#endif
  }

  std::string describe() const override {
#ifndef LIBTRACI
    return "libsumo";
#else
    return traci_.describe();
#endif
  }

 private:
  void select() {
#ifdef LIBTRACI
    if (traci_.dead()) throw TraciError(traci_.fault(), traci_.deadText());
    traci_.beginCall();
    S::Simulation::switchConnection(traci_.label());
#endif
  }

  template <class F>
  void call(const std::string& what, F&& f) {
    if (!open_) throw SimulationError(c_.owner + ": " + describe() + ": " + what + ": the simulation is not running");
    try {
      select();
      f();
    } catch (const SimulationError&) {
      throw;
    } catch (...) {
      rethrow(what);
    }
  }

  /// Turns the exception in flight into a SimulationError that says what failed and why
  /// (TraCI: a TraciError once the connection is dead).
  [[noreturn]] void rethrow(const std::string& what) {
    std::string message;
    bool fatal = true;
    bool malformed = false;  // libtraci could not read an answer
    try {
      throw;
    } catch (const libsumo::TraCIException& e) {
      message = e.what();
#ifdef LIBTRACI
      malformed = traci_.answeredOk();  // libtraci refused the content of an answer the server called ok
#endif
      fatal = malformed;
    } catch (const libsumo::FatalTraCIError& e) {
      message = e.what();
    } catch (const std::logic_error& e) {  // tcpip::Storage read past an answer's end, a size read from it
      message = e.what();
      malformed = true;
    } catch (const std::bad_alloc& e) {
      message = e.what();
      malformed = true;
    } catch (const std::exception& e) {
      message = e.what();
    } catch (...) {
      message = "unknown error";
    }
    std::string text = c_.owner + ": " + describe() + ": " + what + " failed: " + message;
#ifdef LIBTRACI
    if (fatal) {
      text = traci_.lost(what, message, malformed);
      throw TraciError(traci_.fault(), withErrors(text));
    }
#else
    (void)fatal;
    (void)malformed;
#endif
    throw SimulationError(withErrors(text));
  }

  /// `text` and SUMO's error messages (its captured stderr, else its error log).
  std::string withErrors(std::string text) const {
    std::string errors = errorMessages(captured_);
    if (errors.empty()) errors = errorMessages(fileText(c_.error_log));
    if (!errors.empty() && text.find(errors) == std::string::npos) text += " [SUMO: " + errors + "]";
    return text;
  }

  void loadEdges() {
    edges_.clear();
    call("edge list", [&] {
      for (const auto& id : S::Edge::getIDList())
        if (!id.empty() && id[0] != ':') edges_.insert(id);
    });
  }

#ifndef LIBTRACI
  void release() {
    std::lock_guard lock(g_embedded_mutex);
    if (g_embedded_owner == this) {
      g_embedded_owner = nullptr;
      g_embedded_what.clear();
    }
  }
  /// The watchdog's action, on its own thread (defined in api_libsumo.cpp).
  void hangExit() const;

  Watchdog watchdog_;   ///< ends the process when a libsumo call hangs (arm())
  int stderr_fd_ = -1;  ///< a copy of the process's stderr, for the watchdog's message
#else
  // The TraCI-only members, defined in api_libtraci.cpp.
  void subscribeSimulation();
  void subscribedDepartures(std::vector<std::string>& departed, std::vector<std::string>& arrived);
  void subscribedPositions(const std::vector<const std::string*>& vehicles, std::vector<Vec2>& out);
  void launch(const std::vector<std::string>& args);
  void connect();
  void closeTraci() noexcept;

  TraciConnection traci_;
  std::optional<ServerProcess> released_;  ///< a launched server left to its other clients by close()
  std::string context_junction_;
  double sub_time_ = -1.0;  ///< VAR_TIME of the last subscription results (-1: none)
  int sub_expected_ = -1;   ///< VAR_MIN_EXPECTED_VEHICLES of the last results (-1: none)
  bool sub_seen_ = false;   ///< clock values have come from the subscription before
#endif
  Connection c_;
  bool open_ = false;
  std::string captured_;  // SUMO's stderr of a failed embedded start
  std::unordered_set<std::string> edges_;
};

}  // namespace

}  // namespace uabs::traffic::sumo_detail
