#pragma once
/// \file traci_relay.hpp (internal)
/// A relay between SUMO's TraCI client library and a server uabs connects to (TraCI
/// connect mode; SUMO-free). libtraci trusts what a server sends: a zero length prefix
/// makes it abort the process (an assertion in tcpip::Socket::receiveExact). So uabs
/// connects to the server itself and libtraci connects to this relay on the loopback
/// interface; a thread forwards the requests as they come and every answer only once it
/// is whole and passes traci_frames.hpp's checks. An answer that fails them cuts both
/// sides: libtraci's read ends like a closed connection and violation() says what the
/// server sent. The relay never changes a byte.

#include <atomic>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace uabs::traffic::sumo_detail {

class TraciRelay {
 public:
  /// Connects to the server at host:port; a refused (or unreachable, or unresolved)
  /// server is tried again every 0.1 s until `wait_s` has passed (0: one attempt; an
  /// attempt waits up to 3 s for the TCP handshake). Then listens on 127.0.0.1 for
  /// libtraci. Throws SimulationError (one line: what failed, and how long it was tried).
  TraciRelay(const std::string& host, int port, double wait_s, const std::string& owner);
  ~TraciRelay();
  TraciRelay(const TraciRelay&) = delete;
  TraciRelay& operator=(const TraciRelay&) = delete;

  /// The loopback port libtraci connects to (once).
  int localPort() const noexcept { return local_port_; }

  /// Shuts both sides down, so that a blocked libtraci read returns (the watchdog).
  void cut() noexcept;

  /// What the server sent that is no answer to the request ("its answer to simulationStep
  /// (0x02) has length prefix 0 ..."), once the relay has cut for it.
  std::optional<std::string> violation() const;
  /// The server closed the connection between two answers.
  bool serverClosed() const;
  /// "; 12 of 40 bytes of an answer had come" while an answer is incomplete, else "".
  std::string partialText() const;

  /// The status result of the last answer forwarded (0x00 ok, 0x01, 0xff), -1 after
  /// forgetStatus() until the next answer.
  int lastStatus() const noexcept { return last_status_.load(std::memory_order_acquire); }
  void forgetStatus() noexcept { last_status_.store(-1, std::memory_order_release); }

 private:
  void run() noexcept;
  bool acceptClient();
  void pump();
  bool fromClient(std::string& up);
  bool fromServer(std::string& down);
  bool serverGone(bool mid_answer);
  bool forward(std::string& down);
  void fail(const std::string& text);

  std::string where_;  ///< host:port
  int server_fd_ = -1;
  int listen_fd_ = -1;
  std::atomic<int> client_fd_{-1};
  int local_port_ = 0;
  std::atomic<bool> stopping_{false};
  std::atomic<int> last_status_{-1};
  std::atomic<long long> partial_have_{0};
  std::atomic<long long> partial_total_{0};
  /// The first command of each request not answered yet, oldest first (relay thread only).
  std::deque<int> due_;
  mutable std::mutex mutex_;
  std::optional<std::string> violation_;
  bool server_closed_ = false;
  std::thread thread_;
};

}  // namespace uabs::traffic::sumo_detail
