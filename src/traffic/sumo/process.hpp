#pragma once
/// \file process.hpp (internal)
/// Starting and watching a SUMO server process, without a shell: fork + execve with an
/// argument vector, so no task field ever reaches a shell. SUMO-free.

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace uabs::traffic::sumo_detail {

/// Finds an executable: a name with a slash is taken as a path; otherwise PATH is
/// searched, then $SUMO_HOME/bin and /usr/share/sumo/bin. Empty if not found.
std::string findExecutable(const std::string& name);

/// A TCP port that is free on this host right now (bound to port 0, then released).
int freeTcpPort();

/// True when some socket listens on TCP `port` (from /proc/net/tcp and tcp6).
bool isListening(int port);

/// The socket file descriptors of this process (from /proc/self/fd).
std::set<int> socketFds();
/// The TCP peer port of a socket, or -1.
int peerPort(int fd);

/// A child process that runs a SUMO server. The child dies with the thread that started
/// it (PR_SET_PDEATHSIG), so a crashed client leaves no server behind.
class ServerProcess {
 public:
  ServerProcess() = default;
  /// Starts `binary` with `args` (argv[1..]) in folder `cwd`, stdout and stderr to `log`.
  /// Throws SimulationError if the binary cannot be executed.
  ServerProcess(const std::string& binary, const std::vector<std::string>& args, const std::string& cwd,
                const std::string& log);
  ~ServerProcess();
  ServerProcess(ServerProcess&& other) noexcept;
  ServerProcess& operator=(ServerProcess&& other) noexcept;
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  pid_t pid() const noexcept { return pid_; }
  /// True while the process runs (reaps it once it has ended).
  bool alive();
  /// Sends SIGKILL (safe from another thread).
  void kill() noexcept;
  /// Waits up to `timeout` for the process to end, then kills it. Never throws.
  void stop(std::chrono::milliseconds timeout) noexcept;
  /// "exited with status 1", "killed by signal 9", "running".
  std::string exitText();
  /// The last `lines` lines of the log.
  std::string logTail(std::size_t lines = 12) const;

 private:
  pid_t pid_ = 0;
  std::optional<int> status_;
  std::string log_;
};

/// Runs `action` on a helper thread when an armed deadline passes before disarm().
class Watchdog {
 public:
  Watchdog();
  ~Watchdog();
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  void arm(double seconds, std::function<void()> action, std::string what);
  void disarm();
  /// True if the action ran since the last arm(); and what was armed.
  bool fired() const;
  std::string what() const;
  double seconds() const;

 private:
  void loop();
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  std::function<void()> action_;
  std::string what_;
  double seconds_ = 0.0;
  bool fired_ = false;
  bool quit_ = false;
  /// When the thread wakes by itself next (max: not before a notify).
  std::chrono::steady_clock::time_point sleeping_until_ = std::chrono::steady_clock::time_point::max();
  std::thread thread_;
};

/// Makes writes to a closed socket return EPIPE instead of killing the process with
/// SIGPIPE (installs SIG_IGN once, only if SIGPIPE still has its default action).
void ignoreSigpipe();

}  // namespace uabs::traffic::sumo_detail
