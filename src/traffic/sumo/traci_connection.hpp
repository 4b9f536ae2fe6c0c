#pragma once
/// \file traci_connection.hpp (internal)
/// The TraCI side of a connection to SUMO that is not a SUMO call (SUMO-free): launching a
/// sumo / sumo-gui server on a free port and waiting until it listens, the connection's
/// label and socket, the watchdog that cuts a hung read, stopping the server, and the
/// text that explains a lost connection. Connect mode goes through a checking relay
/// (traci_relay.hpp). Used by the libtraci Api only (api_impl.inc).

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "api.hpp"
#include "process.hpp"
#include "traci_relay.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::traffic::sumo_detail {

class TraciConnection {
 public:
  /// A fresh libtraci label ("uabs-<n>"); SIGPIPE ignored from now on.
  explicit TraciConnection(const Connection& c);
  TraciConnection(const TraciConnection&) = delete;
  TraciConnection& operator=(const TraciConnection&) = delete;

  /// libtraci's name of this connection (Simulation::init / switchConnection).
  const std::string& label() const noexcept { return label_; }

  /// Launch: starts the server with `args` + its remote port and client count, and waits
  /// until it listens (connect_timeout_s). A lost race for a free port is retried with
  /// another one. Throws SimulationError with the server's errors and log tail.
  void startServer(const std::vector<std::string>& args);

  /// Connect mode: connects to the configured server through a relay (trying a refused
  /// server for sumo.connect_timeout_s) and returns the relay's loopback port, which
  /// libtraci connects to. Throws SimulationError.
  int openRelay();

  /// Before the TraCI handshake with the server on `port`: notes the sockets open now (the
  /// connection is the one that appears) and arms the watchdog for `seconds`.
  void beginHandshake(int port, double seconds, const std::string& what);
  /// After a successful handshake: finds the connection's socket (the watchdog shuts it
  /// down if the server hangs).
  void findSocket();

  /// The watchdog: if disarm() is not called within `seconds`, cut().
  void arm(double seconds, const std::string& what);
  void disarm();

  /// The connection is dead (a fatal error or a cut): every further call fails with deadText().
  bool dead() const noexcept { return dead_; }
  void markDead() noexcept { dead_ = true; }
  const std::string& deadText() const noexcept { return dead_text_; }
  /// After a fatal error during `what` (`message` from libtraci; `malformed`: libtraci
  /// could not read an answer): marks the connection dead and returns the explanation
  /// (the relay refused an answer, the watchdog fired, the server died or closed, with the
  /// server log's last lines), which deadText() repeats from now on; fault() says which.
  std::string lost(const std::string& what, const std::string& message, bool malformed);
  TraciFault fault() const noexcept { return fault_; }

  /// Before each call: forgets the status of the relay's last answer.
  void beginCall() noexcept {
    if (relay_) relay_->forgetStatus();
  }
  /// The server answered the current call with status ok (so a TraCIException of
  /// libtraci's during the call is its refusal of the answer's content).
  bool answeredOk() const noexcept { return relay_ && relay_->lastStatus() == 0; }

  /// Stops a launched server (or leaves a sumo-gui window open if configured); forgets
  /// the socket. Never throws.
  void stopServer() noexcept;
  /// A launched server as it runs, not stopped (its other clients go on); forgets it and
  /// the socket. None when there is none.
  std::optional<ServerProcess> releaseServer() noexcept;

  int port() const noexcept { return port_; }
  int pid() const;
  /// "traci sumo-gui@localhost:4711 (pid 1234)" or "traci server host:port".
  std::string describe() const;

 private:
  /// The watchdog's action: make the blocked read return.
  void cut();

  Connection c_;
  std::string label_;
  std::optional<ServerProcess> server_;
  std::unique_ptr<TraciRelay> relay_;
  Watchdog watchdog_;
  int port_ = 0;
  int sock_fd_ = -1;
  std::set<int> before_;
  bool dead_ = false;
  std::string dead_text_;
  TraciFault fault_ = TraciFault::Lost;
};

}  // namespace uabs::traffic::sumo_detail
