#pragma once
/// \file sumo_traffic.hpp
/// Live SUMO traffic behind the TrafficSource interface (library uabs_sumo).
///
/// One implementation over two SUMO APIs: embedded libsumo (SumoBackend::Embedded, the
/// default and the fastest) and a TraCI client (SumoBackend::Traci) that launches a
/// `sumo` / `sumo-gui` server on a free port or connects to one already running, as one
/// client among several. For the same configuration and SUMO seed both give the same
/// positions, bit for bit.
///
/// What the env does with a source (any TrafficSource):
/// \code
///   auto source = uabs::traffic::makeSumoTraffic(config, T);   // nothing runs yet
///   for each episode n:
///     source->reset(seed_n);            // (re)loads SUMO with an explicit --seed
///     [gui] source->liveView()->show(p_u[0], radius, covered);
///     for t = 1..T:
///       source->step();
///       frame = source->vehicles();     // ground users on the road, sorted by id
///       [gui] source->liveView()->show(p_u[t], radius, covered);
///   source.reset();                     // closes SUMO (and its server)
/// \endcode
///
/// Limits (docs/sumo.md): libsumo holds one simulation per process and is not thread
/// safe: a second embedded source that starts while one is live throws SimulationError
/// (use backend traci for several simulations at once). libtraci is not thread safe
/// either: use all TraCI sources of a process from one thread at a time.
///
/// The task streams over a scenario (makeSumoTaskStream, ...) are declared in
/// sumo_task_stream.hpp, included here.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uabs/core/error.hpp"
#include "uabs/traffic/live_traffic.hpp"
#include "uabs/traffic/live_view.hpp"
#include "uabs/traffic/sumo_config.hpp"
#include "uabs/traffic/sumo_task_stream.hpp"
#include "uabs/traffic/synthetic_demand.hpp"
#include "uabs/traffic/trace.hpp"
#include "uabs/traffic/traffic_factory.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::traffic {

/// Exit status of a process whose embedded SUMO (libsumo) call did not return within
/// sumo.step_timeout_s (the start: connect_timeout_s): libsumo cannot be interrupted, so the
/// watchdog ends the process (docs/sumo.md, "Hangs"). TraCI sources fail the call instead.
inline constexpr int kEmbeddedHangExitStatus = 4;

/// How a TraCI connection ended badly (the fault of a TraciError).
enum class TraciFault {
  Lost,      ///< the server closed the connection, died, or the network failed
  NoAnswer,  ///< no answer within the timeout: the watchdog cut the connection
  Protocol,  ///< the server sent bytes that are no TraCI answer to the request
};

/// A SimulationError of a TraCI connection that is dead from now on, and why.
class TraciError : public SimulationError {
 public:
  TraciError(TraciFault fault, const std::string& what) : SimulationError(what), fault_(fault) {}
  TraciFault fault() const noexcept { return fault_; }

 private:
  TraciFault fault_;
};

/// Live SUMO traffic. The ground users are the scenario's own vehicles selected by the
/// penetration rate plus the demand's vehicles; every other vehicle is background
/// traffic. Time t = 0 is `warmup_s` after the scenario's begin; each step() advances
/// SUMO by `step_length_s`.
class SumoTraffic final : public LiveTraffic {
 public:
  /// Checks the configuration and the scenario files (a missing or malformed file is a
  /// ConfigError / SimulationError naming it); SUMO starts at the first reset().
  explicit SumoTraffic(SumoTrafficConfig config);
  ~SumoTraffic() override;
  SumoTraffic(const SumoTraffic&) = delete;
  SumoTraffic& operator=(const SumoTraffic&) = delete;

  void reset(std::uint64_t seed) override;
  void step() override;
  int time() const override;
  const VehicleFrame& vehicles() const override;
  const std::string& name(VehicleId id) const override;
  double stepLength() const override;
  bool deterministic() const override;
  std::string describe() const override;
  LiveView* liveView() const override;

  /// Ends the simulation (and a launched server); frees the embedded slot. A later
  /// reset() starts SUMO again. A launched server with other TraCI clients
  /// (sumo.num_clients > 1) goes on with them when uabs's connection closed cleanly:
  /// serverLeftRunning(), awaitServer(); the next reset() or the destructor stops it (5 s).
  void close() override;
  /// The pid of a launched server close() left running for its other clients; 0 if none.
  int serverLeftRunning() const;
  /// Waits until that server ends by itself (its other clients step it to its end, or
  /// leave), polling `give_up` every 50 ms; when it returns true the server is killed.
  /// True when it ended by itself (or there was none).
  bool awaitServer(const std::function<bool()>& give_up);
  bool running() const;

  /// The SUMO --seed of the current episode, and the one episode seed `seed` maps to.
  std::uint32_t sumoSeed() const;
  std::uint32_t sumoSeedFor(std::uint64_t seed) const;

  /// SUMO's clock at the current step [s] (t = 0 is warmup_s after the scenario's begin).
  double simulationTime() const override;
  /// Vehicles SUMO still expects (running or waiting to depart); 0: the demand is exhausted.
  int expectedVehicles() const override;
  /// Times SUMO's clock went back during this source's life: another TraCI client reloaded
  /// the simulation (every watched vehicle is then dropped and the stream goes on).
  int reloads() const override;
  /// SUMO's --end [s], or none when the simulation has no end time.
  std::optional<double> endTime() override;

  /// TraCI: the server's port (to connect further clients to a launched server); 0 for embedded.
  int port() const;
  /// TraCI launch: the server's process id; 0 otherwise.
  int serverPid() const;

  /// The operating area: the configured one, else the net boundary (needs a started
  /// simulation for the latter: call after reset()).
  Area area() const override;
  /// The live loop's facts: the trace key (config().name), SUMO seed, warm-up, arguments,
  /// port and server pid.
  LiveFacts facts() const override;
  /// The net as the synthetic generator sees it (needs a started simulation).
  NetInfo netInfo();
  /// Routes between two edges as SUMO would (needs a started simulation); empty if none.
  RouteFound findRoute(const std::string& from, const std::string& to, const std::string& vtype = {});

  /// Whether a vehicle (by this source's id) came from the demand / the scenario.
  bool isDemandVehicle(VehicleId id) const;
  /// Scenario vehicles seen departing this episode, and how many were made ground users.
  std::size_t scenarioVehiclesDeparted() const;
  std::size_t scenarioGroundUsersDeparted() const;

  /// Warnings of the last reset (skipped ground users, dropped additional files, ...).
  const std::vector<std::string>& warnings() const;
  /// The SUMO arguments of the last start/load (without the binary).
  const std::vector<std::string>& arguments() const;
  const SumoTrafficConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The factory the env calls for a SUMO task: a live SumoTraffic (mode live, or GUI), or a
/// record-once/replay source (mode replay) that records `horizon_steps` steps per SUMO
/// seed. GUI mode forces backend traci, server launch, the sumo-gui binary and live mode.
std::unique_ptr<TrafficSource> makeSumoTraffic(const SumoTrafficConfig& config, int horizon_steps);

/// The same as a reusable, thread-safe factory: make() may be called concurrently (e.g.
/// one source per (seed, method) pair running in parallel). In replay mode all sources of
/// the process that share a trace_dir share one TraceStore, so a (task, SUMO seed) is
/// recorded once whatever the number of sources and threads; the trace key is computed
/// once, here. In live mode each make() is a new SumoTraffic (embedded: one live at a time).
class SumoTrafficFactory final : public TrafficFactory {
 public:
  SumoTrafficFactory(SumoTrafficConfig config, int horizon_steps);
  std::unique_ptr<TrafficSource> make() const override;
  const SumoTrafficConfig& config() const noexcept { return config_; }
  /// The SUMO seed a source from this factory uses for episode seed `seed`.
  std::uint32_t sumoSeedFor(std::uint64_t seed) const;

 private:
  SumoTrafficConfig config_;
  int horizon_steps_;
  std::string key_;
  std::shared_ptr<TraceStore> store_;
};

/// The configuration the factory actually runs (GUI overrides applied); for logs.
SumoTrafficConfig effectiveConfig(const SumoTrafficConfig& config);

/// A stable identity of a task's traffic (everything that changes the positions; not
/// the backend, timeouts, GUI or output folder): the key of its traces.
std::string trafficKey(const SumoTrafficConfig& config);

/// One input file of a scenario and the FNV-1a 64 digest of its bytes (of none if unreadable).
struct InputDigest {
  std::string file;  ///< absolute path
  std::uint64_t fnv1a64 = 0;
  std::string hex() const;  ///< 16 hex digits
};
/// The files a SUMO configuration reads, with digests: its .sumocfg and the net, route and
/// additional files that names, then the configuration's own net, route and additional files.
std::vector<InputDigest> scenarioDigests(const SumoConfig& config);

/// Makes a SUMO net from an OpenStreetMap extract with netconvert (argument vector, no
/// shell): passenger roads, ramps and traffic lights guessed, junctions joined, isolated
/// edges removed (docs/sumo.md). Writes `net_file` (.net.xml or .net.xml.gz); its log goes
/// next to it (<net_file>.log). Throws SimulationError with netconvert's errors, or after
/// `timeout_s`.
void convertOsm(const std::string& osm_file, const std::string& net_file, double timeout_s = 300.0);

}  // namespace uabs::traffic
