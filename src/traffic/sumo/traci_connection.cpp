// The TraCI connection outside the SUMO calls: server launch, ports, sockets, watchdog, lost-connection text.
#include "traci_connection.hpp"

#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include "internal.hpp"
#include "uabs/core/error.hpp"

namespace uabs::traffic::sumo_detail {

namespace {
std::atomic<int> g_label_counter{0};
}  // namespace

TraciConnection::TraciConnection(const Connection& c) : c_(c) {
  label_ = "uabs-" + std::to_string(++g_label_counter);
  ignoreSigpipe();
}

void TraciConnection::startServer(const std::vector<std::string>& args) {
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
}

int TraciConnection::openRelay() {
  const SumoConfig& cfg = c_.config;
  port_ = cfg.port;
  relay_ = std::make_unique<TraciRelay>(cfg.host, cfg.port, cfg.connect_timeout_s, c_.owner);
  return relay_->localPort();
}

void TraciConnection::beginHandshake(int port, double seconds, const std::string& what) {
  if (!relay_) port_ = port;
  before_ = socketFds();
  arm(seconds, what);
}

void TraciConnection::findSocket() {
  for (const int fd : socketFds())
    if (before_.count(fd) == 0 && peerPort(fd) == port_) sock_fd_ = fd;
}

void TraciConnection::arm(double seconds, const std::string& what) { watchdog_.arm(seconds, [this] { cut(); }, what); }

void TraciConnection::disarm() { watchdog_.disarm(); }

void TraciConnection::cut() {
  if (relay_) relay_->cut();
  if (server_) {
    server_->kill();
  } else if (relay_) {
    // the relay's cut makes libtraci's read return
  } else if (sock_fd_ >= 0) {
    ::shutdown(sock_fd_, SHUT_RDWR);
  } else {
    // Connecting: shut down the sockets that appeared since the connect began.
    for (const int fd : socketFds())
      if (before_.count(fd) == 0) ::shutdown(fd, SHUT_RDWR);
  }
}

std::string TraciConnection::lost(const std::string& what, const std::string& message, bool malformed) {
  dead_ = true;
  // A killed server resets the connection a moment before it can be reaped.
  if (server_ && !watchdog_.fired())
    for (int k = 0; k < 100 && server_->alive(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const std::string head = c_.owner + ": " + describe() + ": ";
  const auto violation = relay_ ? relay_->violation() : std::nullopt;
  std::string text;
  fault_ = TraciFault::Lost;
  if (violation) {
    fault_ = TraciFault::Protocol;
    text = head + "the server broke the TraCI protocol during " + what + ": " + *violation + "; uabs cut the connection";
  } else if (watchdog_.fired()) {
    fault_ = TraciFault::NoAnswer;
    text = head + "no answer to " + watchdog_.what() + " within " + numberText(watchdog_.seconds()) +
           " s (sumo.step_timeout_s / connect_timeout_s; uabs live --step-timeout)" +
           (relay_ ? relay_->partialText() : std::string()) + "; " +
           (server_ ? std::string("the server was killed") : std::string("the connection was shut down"));
    if (watchdog_.what().find("handshake") != std::string::npos)
      text += " (a SUMO server answers once all of its --num-clients clients have connected)";
  } else if (malformed) {
    fault_ = TraciFault::Protocol;
    text = head + "the server's answer to " + what + " is malformed: " + message + "; uabs cut the connection";
    if (relay_) relay_->cut();
  } else if (server_ && !server_->alive()) {
    text = c_.owner + ": " + describe() + " died during " + what + " (" + server_->exitText() + ")";
  } else if (relay_ && relay_->serverClosed()) {
    text = head + "the server closed the connection during " + what;
  } else {
    text = head + "connection lost during " + what + ": " + message;
  }
  if (server_) {
    const std::string tail = server_->logTail(6);
    if (!tail.empty()) text += "; last lines of " + c_.server_log + ":\n" + tail;
  }
  dead_text_ = text;
  return text;
}

void TraciConnection::stopServer() noexcept {
  if (server_) {
    if (c_.config.gui.enabled && c_.config.gui.keep_open) {
      server_.reset();
    } else {
      server_->stop(std::chrono::milliseconds(5000));
      server_.reset();
    }
  }
  relay_.reset();
  sock_fd_ = -1;
}

std::optional<ServerProcess> TraciConnection::releaseServer() noexcept {
  std::optional<ServerProcess> out = std::move(server_);
  server_.reset();
  relay_.reset();
  sock_fd_ = -1;
  return out;
}

int TraciConnection::pid() const { return server_ ? static_cast<int>(server_->pid()) : 0; }

std::string TraciConnection::describe() const {
  std::string s = "traci ";
  if (c_.config.server == SumoServer::Launch) {
    s += std::filesystem::path(c_.binary_path).filename().string() + "@localhost:" + std::to_string(port_);
    if (server_) s += " (pid " + std::to_string(server_->pid()) + ")";
  } else {
    s += "server " + c_.config.host + ":" + std::to_string(c_.config.port);
  }
  return s;
}

}  // namespace uabs::traffic::sumo_detail
