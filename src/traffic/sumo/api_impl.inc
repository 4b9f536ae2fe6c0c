// The one implementation of sumo_detail::Api, compiled twice:
//   api_libsumo.cpp  includes <libsumo/libsumo.h>  then this file -> makeEmbeddedApi()
//   api_libtraci.cpp includes <libsumo/libtraci.h> then this file -> makeTraciApi()
// `namespace S = LIBSUMO_NAMESPACE` is libsumo or libtraci; the few differences (the
// connection, how positions and departures are fetched) are under #ifdef LIBTRACI.
// Everything is in an anonymous namespace: the two compilations never meet at link time.

#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <unordered_set>

#include "api.hpp"
#include "process.hpp"
#include "uabs/core/error.hpp"

namespace uabs::traffic::sumo_detail {

namespace {

namespace S = LIBSUMO_NAMESPACE;

/// SUMO's "Error: ..." messages (with their indented continuation lines) in `text`,
/// the last `count` of them joined by " | ".
std::string errorMessages(const std::string& text, std::size_t count = 4) {
  std::vector<std::string> errors;
  std::istringstream in(text);
  std::string line;
  bool in_error = false;
  while (std::getline(in, line)) {
    if (line.rfind("Error:", 0) == 0) {
      errors.push_back(line);
      in_error = true;
    } else if (in_error && !line.empty() && line[0] == ' ') {
      errors.back() += line;
    } else {
      in_error = false;
    }
  }
  std::string out;
  const std::size_t from = errors.size() > count ? errors.size() - count : 0;
  for (std::size_t k = from; k < errors.size(); ++k) out += (out.empty() ? "" : " | ") + errors[k];
  return out;
}

std::string fileText(const std::string& file) {
  if (file.empty()) return {};
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

#ifndef LIBTRACI
/// libsumo prints its errors to stderr and may not flush its --error-log when a start
/// fails: while libsumo loads, stderr goes to a file, which is then read (and echoed).
class StderrCapture {
 public:
  explicit StderrCapture(const std::string& file) : file_(file) {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (saved_ >= 0 && fd >= 0) ::dup2(fd, 2);
    if (fd >= 0) ::close(fd);
  }
  /// Restores stderr; returns what was written meanwhile and echoes it unless `silent`.
  std::string finish(bool echo) {
    if (saved_ < 0) return {};
    std::fflush(stderr);
    std::cerr.flush();
    ::dup2(saved_, 2);
    ::close(saved_);
    saved_ = -1;
    std::string text = fileText(file_);
    if (echo && !text.empty()) {
      [[maybe_unused]] const ssize_t n = ::write(2, text.data(), text.size());
    }
    return text;
  }
  ~StderrCapture() { finish(true); }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

 private:
  std::string file_;
  int saved_ = -1;
};
#endif

std::string numberText(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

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
#else
std::atomic<int> g_label_counter{0};
#endif

class ApiImpl final : public Api {
 public:
  explicit ApiImpl(const Connection& c) : c_(c) {
#ifdef LIBTRACI
    label_ = "uabs-" + std::to_string(++g_label_counter);
    ignoreSigpipe();
#endif
  }
  ~ApiImpl() override { close(); }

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
    if (!dead_) {
      try {
        watchdog_.arm(5.0, [this] { cut(); }, "close");
        S::Simulation::switchConnection(label_);
        S::Simulation::close();
      } catch (...) {
      }
      watchdog_.disarm();
    }
    if (server_) {
      if (c_.config.gui.enabled && c_.config.gui.keep_open) {
        server_.reset();
      } else {
        server_->stop(std::chrono::milliseconds(5000));
        server_.reset();
      }
    }
    sock_fd_ = -1;
#endif
  }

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
    call("departed/arrived lists", [&] {
      departed.clear();
      arrived.clear();
      const auto results = S::Simulation::getSubscriptionResults();
      for (const auto& [var, value] : results) {
        const auto* list = dynamic_cast<const libsumo::TraCIStringList*>(value.get());
        if (!list) continue;
        if (var == libsumo::VAR_DEPARTED_VEHICLES_IDS) departed = list->value;
        if (var == libsumo::VAR_ARRIVED_VEHICLES_IDS) arrived = list->value;
      }
    });
#endif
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
    if (c_.context_positions) {
      call("vehicle positions (context subscription)", [&] {
        const auto all = S::Junction::getContextSubscriptionResults(context_junction_);
        for (std::size_t k = 0; k < vehicles.size(); ++k) {
          // Not in range: not on the road this step (the range covers the whole net).
          out[k] = Vec2(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN());
          const auto it = all.find(*vehicles[k]);
          if (it == all.end()) continue;
          const auto var = it->second.find(libsumo::VAR_POSITION);
          if (var == it->second.end()) continue;
          if (const auto* p = dynamic_cast<const libsumo::TraCIPosition*>(var->second.get())) out[k] = positionOf(*p);
        }
      });
      return;
    }
    call("vehicle positions", [&] {
      const auto all = S::Vehicle::getAllSubscriptionResults();
      for (std::size_t k = 0; k < vehicles.size(); ++k) {
        out[k] = Vec2(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN());
        const auto it = all.find(*vehicles[k]);
        if (it == all.end()) {
          out[k] = Vec2(std::numeric_limits<double>::infinity(), 0.0);  // the subscription ended: the vehicle is gone
          continue;
        }
        const auto var = it->second.find(libsumo::VAR_POSITION);
        if (var == it->second.end()) continue;
        if (const auto* p = dynamic_cast<const libsumo::TraCIPosition*>(var->second.get())) out[k] = positionOf(*p);
      }
    });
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
    watchdog_.arm(seconds, [this] { cut(); }, what);
#else
    (void)seconds;
    (void)what;
#endif
  }
  void disarm() override {
#ifdef LIBTRACI
    watchdog_.disarm();
#endif
  }

  int port() const override {
#ifdef LIBTRACI
    return port_;
#else
    return 0;
#endif
  }
  int pid() const override {
#ifdef LIBTRACI
    return server_ ? static_cast<int>(server_->pid()) : 0;
#else
    return 0;
#endif
  }

  std::string describe() const override {
#ifndef LIBTRACI
    return "libsumo";
#else
    std::string s = "traci ";
    if (c_.config.server == SumoServer::Launch) {
      s += std::filesystem::path(c_.binary_path).filename().string() + "@localhost:" + std::to_string(port_);
      if (server_) s += " (pid " + std::to_string(server_->pid()) + ")";
    } else {
      s += "server " + c_.config.host + ":" + std::to_string(c_.config.port);
    }
    return s;
#endif
  }

 private:
  void select() {
#ifdef LIBTRACI
    if (dead_) throw SimulationError(dead_text_);
    S::Simulation::switchConnection(label_);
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

  /// Turns the exception in flight into a SimulationError that says what failed and why.
  [[noreturn]] void rethrow(const std::string& what) {
    std::string message;
    bool fatal = false;
    try {
      throw;
    } catch (const libsumo::TraCIException& e) {
      message = e.what();
    } catch (const libsumo::FatalTraCIError& e) {
      message = e.what();
      fatal = true;
    } catch (const std::exception& e) {
      message = e.what();
      fatal = true;
    } catch (...) {
      message = "unknown error";
      fatal = true;
    }
    std::string text = c_.owner + ": " + describe() + ": " + what + " failed: " + message;
#ifdef LIBTRACI
    if (fatal) {
      dead_ = true;
      // A killed server resets the connection a moment before it can be reaped.
      if (server_ && !watchdog_.fired())
        for (int k = 0; k < 100 && server_->alive(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (watchdog_.fired()) {
        text = c_.owner + ": " + describe() + ": no answer to " + watchdog_.what() + " within " + numberText(watchdog_.seconds()) +
               " s (sumo.step_timeout_s / connect_timeout_s); " +
               (server_ ? std::string("the server was killed") : std::string("the connection was shut down"));
      } else if (server_ && !server_->alive()) {
        text = c_.owner + ": " + describe() + " died during " + what + " (" + server_->exitText() + ")";
      } else {
        text = c_.owner + ": " + describe() + ": connection lost during " + what + ": " + message;
      }
      if (server_) {
        const std::string tail = server_->logTail(6);
        if (!tail.empty()) text += "; last lines of " + c_.server_log + ":\n" + tail;
      }
      dead_text_ = text;
    }
#else
    (void)fatal;
#endif
    std::string errors = errorMessages(captured_);
    if (errors.empty()) errors = errorMessages(fileText(c_.error_log));
    if (!errors.empty() && text.find(errors) == std::string::npos) text += " [SUMO: " + errors + "]";
    throw SimulationError(text);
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
#else
  void subscribeSimulation() {
    call("subscribe to departures", [&] {
      S::Simulation::subscribe(std::vector<int>{libsumo::VAR_DEPARTED_VEHICLES_IDS, libsumo::VAR_ARRIVED_VEHICLES_IDS});
    });
    if (c_.context_positions) {
      call("context subscription", [&] {
        const auto junctions = S::Junction::getIDList();
        if (junctions.empty()) throw SimulationError(c_.owner + ": the net has no junction for the context subscription");
        context_junction_ = junctions.front();
        const auto b = S::Simulation::getNetBoundary();
        const double reach = 2.0 * std::hypot(b.value[1].x - b.value[0].x, b.value[1].y - b.value[0].y) + 1000.0;
        S::Junction::subscribeContext(context_junction_, libsumo::CMD_GET_VEHICLE_VARIABLE, reach,
                                      std::vector<int>{libsumo::VAR_POSITION});
      });
    }
  }

  /// The watchdog's action: make the blocked read return.
  void cut() {
    if (server_) {
      server_->kill();
    } else if (sock_fd_ >= 0) {
      ::shutdown(sock_fd_, SHUT_RDWR);
    } else {
      // Connecting: shut down the sockets that appeared since the connect began.
      for (const int fd : socketFds())
        if (before_.count(fd) == 0) ::shutdown(fd, SHUT_RDWR);
    }
  }

  void findSocket(int peer) {
    for (const int fd : socketFds())
      if (before_.count(fd) == 0 && peerPort(fd) == peer) sock_fd_ = fd;
  }

  void launch(const std::vector<std::string>& args) {
    const SumoConfig& cfg = c_.config;
    const auto deadline_after = std::chrono::duration<double>(cfg.connect_timeout_s);
    for (int attempt = 0;; ++attempt) {
      port_ = cfg.port != 0 ? cfg.port : freeTcpPort();
      std::vector<std::string> full = args;
      full.insert(full.end(), {"--remote-port", std::to_string(port_), "--num-clients", std::to_string(cfg.num_clients)});
      server_.emplace(c_.binary_path, full, c_.run_dir, c_.server_log);
      const auto deadline = std::chrono::steady_clock::now() + deadline_after;
      bool listening = false;
      while (!listening) {
        if (isListening(port_)) {
          listening = true;
          break;
        }
        if (!server_->alive()) break;
        if (std::chrono::steady_clock::now() > deadline) {
          server_->kill();
          server_->stop(std::chrono::milliseconds(1000));
          const std::string tail = server_->logTail(6);
          server_.reset();
          throw SimulationError(c_.owner + ": " + c_.binary_path + " did not listen on port " + std::to_string(port_) + " within " +
                                numberText(cfg.connect_timeout_s) + " s (sumo.connect_timeout_s); it was killed" +
                                (tail.empty() ? std::string() : "; last lines of " + c_.server_log + ":\n" + tail));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(3));
      }
      if (listening) break;
      const std::string tail = server_->logTail(8);
      const std::string exit_text = server_->exitText();
      server_.reset();
      const bool port_taken = tail.find("ddress already in use") != std::string::npos || tail.find("bind") != std::string::npos;
      if (port_taken && cfg.port == 0 && attempt < 3) continue;  // lost a race for the free port: try another
      std::string text = c_.owner + ": " + c_.binary_path + " ended before accepting a connection (" + exit_text + ")";
      const std::string errors = errorMessages(fileText(c_.server_log));
      if (!errors.empty()) text += " [SUMO: " + errors + "]";
      if (!tail.empty()) text += "; last lines of " + c_.server_log + ":\n" + tail;
      throw SimulationError(text);
    }
    before_ = socketFds();
    watchdog_.arm(cfg.connect_timeout_s, [this] { cut(); }, "the TraCI handshake");
    try {
      S::Simulation::init(port_, 3, "localhost", label_);
      watchdog_.disarm();
    } catch (...) {
      watchdog_.disarm();
      open_ = true;  // so that rethrow's message is complete; close() below cleans up
      dead_ = true;
      try {
        rethrow("connect to port " + std::to_string(port_));
      } catch (...) {
        close();
        throw;
      }
    }
    findSocket(port_);
    if (cfg.num_clients > 1) {
      open_ = true;
      call("SetOrder", [&] { S::Simulation::setOrder(cfg.client_order); });
    }
  }

  void connect() {
    const SumoConfig& cfg = c_.config;
    port_ = cfg.port;
    before_ = socketFds();
    const int retries = std::max(0, static_cast<int>(std::ceil(cfg.connect_timeout_s)) - 1);
    watchdog_.arm(cfg.connect_timeout_s + 2.0, [this] { cut(); }, "the connection to " + cfg.host + ":" + std::to_string(port_));
    try {
      S::Simulation::init(port_, retries, cfg.host, label_);
      watchdog_.disarm();
    } catch (const std::exception& e) {
      watchdog_.disarm();
      throw SimulationError(c_.owner + ": cannot connect to a SUMO TraCI server at " + cfg.host + ":" + std::to_string(port_) +
                            " within " + numberText(cfg.connect_timeout_s) + " s (sumo.connect_timeout_s): " + e.what());
    }
    findSocket(port_);
    open_ = true;
    call("SetOrder", [&] { S::Simulation::setOrder(cfg.client_order); });
  }

  std::string label_;
  std::optional<ServerProcess> server_;
  Watchdog watchdog_;
  int port_ = 0;
  int sock_fd_ = -1;
  std::set<int> before_;
  std::string context_junction_;
  bool dead_ = false;
  std::string dead_text_;
#endif

  Connection c_;
  bool open_ = false;
  std::string captured_;  // SUMO's stderr of a failed embedded start
  std::unordered_set<std::string> edges_;
};

}  // namespace

}  // namespace uabs::traffic::sumo_detail
