#pragma once
/// \file api.hpp (internal)
/// The calls SumoTraffic makes to SUMO, as one abstract interface with two
/// implementations generated from ONE source (api_impl.inc): compiled once against
/// <libsumo/libsumo.h> (embedded) and once against <libsumo/libtraci.h> (TraCI client).
/// This header is SUMO-free; so is everything that uses it.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "process.hpp"
#include "uabs/core/geometry.hpp"
#include "uabs/traffic/sumo_config.hpp"
#include "uabs/traffic/synthetic_demand.hpp"

namespace uabs::traffic::sumo_detail {

/// Where the server's files go and how it is reached (TraCI only).
struct Connection {
  std::string owner;                  ///< names the task / source in messages
  SumoConfig config;                  ///< backend, server mode, host, port, clients, timeouts
  std::string error_log;              ///< SUMO's --error-log (read back to explain failures)
  bool context_positions = false;     ///< TraCI: positions by one context subscription (not per vehicle)
  std::string binary_path;            ///< launch: resolved executable
  std::string run_dir;                ///< log folder (launch: also the server's working directory)
  std::string server_log;             ///< launch: the server's stdout/stderr
};

/// One SUMO simulation: embedded or over one TraCI connection. Every method throws
/// SimulationError with the SUMO message on failure.
class Api {
 public:
  virtual ~Api() = default;

  /// Starts (embedded: Simulation::start; TraCI: launch or connect + SetOrder) with SUMO
  /// arguments (without the binary). TraCI connect: `args` may be empty (adopt the
  /// server's simulation).
  virtual void open(const std::vector<std::string>& args) = 0;
  /// Reloads with new arguments (Simulation::load): the episode reset.
  virtual void load(const std::vector<std::string>& args) = 0;
  /// Ends the simulation (and a launched server, unless it has other clients and the
  /// connection closed cleanly: takeServer() then gives it). Never throws.
  virtual void close() noexcept = 0;
  /// TraCI launch with sumo.num_clients > 1, after a clean close(): the server, still
  /// running for its other clients (its owner stops it: ServerProcess::stop). Else none.
  virtual std::optional<ServerProcess> takeServer() noexcept = 0;
  virtual bool isOpen() const = 0;

  virtual double time() = 0;
  /// One simulation step (step_length_s).
  virtual void step() = 0;
  /// Vehicles that departed / arrived in the last step.
  virtual void departedArrived(std::vector<std::string>& departed, std::vector<std::string>& arrived) = 0;
  /// SUMO's clock after the last step [s] and the vehicles it still expects (running or
  /// waiting to depart: 0 once the demand is exhausted). TraCI: from the simulation
  /// subscription (no extra round trip); if the subscription is gone (another client
  /// reloaded the simulation) it is renewed and the values asked for directly.
  virtual void clock(double& time, int& expected) = 0;
  /// Starts watching a vehicle's position (TraCI: a subscription; embedded: nothing).
  virtual void watch(const std::string& vehicle) = 0;
  /// Positions of watched vehicles; a vehicle off the road this step (teleporting) gets
  /// NaN, a vehicle SUMO no longer knows (removed without arriving) gets +infinity.
  virtual void positions(const std::vector<const std::string*>& vehicles, std::vector<Vec2>& out) = 0;

  virtual std::string option(const std::string& name) = 0;
  virtual Area netBoundary() = 0;
  virtual std::vector<NetEdge> edges() = 0;
  virtual bool hasEdge(const std::string& edge) = 0;
  virtual RouteFound findRoute(const std::string& from, const std::string& to, const std::string& vtype, double depart) = 0;
  virtual void addRoute(const std::string& id, const std::vector<std::string>& edges) = 0;
  virtual void addVehicle(const std::string& id, const std::string& route, const std::string& vtype, double depart,
                          double max_speed) = 0;

  // --- live view (TraCI + sumo-gui) ---
  virtual bool hasGui() = 0;
  virtual void addPoi(const std::string& id, const Vec2& p, const std::array<int, 4>& rgba, double size) = 0;
  virtual void movePoi(const std::string& id, const Vec2& p) = 0;
  /// A filled polygon; `layer` < 0 draws it under the roads.
  virtual void addPolygon(const std::string& id, const std::vector<Vec2>& shape, const std::array<int, 4>& rgba, int layer) = 0;
  virtual void setPolygon(const std::string& id, const std::vector<Vec2>& shape) = 0;
  virtual void setVehicleColor(const std::string& id, const std::array<int, 4>& rgba) = 0;
  virtual void setView(const std::string& view, const Area& area) = 0;
  virtual void screenshot(const std::string& view, const std::string& file, int width, int height) = 0;

  // --- hang protection (TraCI; no-ops when embedded) ---
  /// Arms the watchdog: if disarm() is not called within `seconds`, the server is killed
  /// (launched) or the connection is shut down (connected), so a blocked read returns.
  virtual void arm(double seconds, const std::string& what) = 0;
  virtual void disarm() = 0;

  /// TraCI: port and server pid (0 if none).
  virtual int port() const = 0;
  virtual int pid() const = 0;
  /// "libsumo" or "traci sumo-gui@localhost:4711 (pid 1234)".
  virtual std::string describe() const = 0;
};

std::unique_ptr<Api> makeEmbeddedApi(const Connection& connection);
std::unique_ptr<Api> makeTraciApi(const Connection& connection);

}  // namespace uabs::traffic::sumo_detail
