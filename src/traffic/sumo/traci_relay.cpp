// The checking relay between libtraci and a TraCI server (traci_relay.hpp).
#include "traci_relay.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

#include "internal.hpp"
#include "process.hpp"
#include "traci_frames.hpp"
#include "uabs/core/error.hpp"

namespace uabs::traffic::sumo_detail {

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kAttemptSeconds = 3.0;

void noDelay(int fd) {
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

std::string errnoText(int err) {
  if (err == ECONNREFUSED) return "connection refused (nothing listens there)";
  return std::strerror(err);
}

/// One connection attempt to `ai`, waiting up to kAttemptSeconds: a blocking socket, or -1
/// and why not.
int connectOnce(const addrinfo* ai, std::string& why) {
  const int fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, ai->ai_protocol);
  if (fd < 0) {
    why = std::strerror(errno);
    return -1;
  }
  int err = 0;
  if (::connect(fd, ai->ai_addr, ai->ai_addrlen) != 0) {
    err = errno;
    if (err == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      int n = 0;
      do {
        n = ::poll(&p, 1, static_cast<int>(kAttemptSeconds * 1000));
      } while (n < 0 && errno == EINTR);
      socklen_t len = sizeof err;
      err = n == 0 ? ETIMEDOUT : 0;
      if (n > 0 && ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) != 0) err = errno;
    }
  }
  if (err != 0) {
    why = err == ETIMEDOUT ? std::string("no TCP answer within ") + numberText(kAttemptSeconds) + " s" : errnoText(err);
    ::close(fd);
    return -1;
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  noDelay(fd);
  return fd;
}

/// One round of attempts over the addresses of host:port.
int connectRound(const std::string& host, int port, std::string& why) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int g = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found);
  if (g != 0) {
    why = "cannot resolve the host name \"" + host + "\": " + ::gai_strerror(g);
    return -1;
  }
  int fd = -1;
  for (const addrinfo* ai = found; ai != nullptr && fd < 0; ai = ai->ai_next) fd = connectOnce(ai, why);
  ::freeaddrinfo(found);
  return fd;
}

bool sendAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

/// The local TCP port of a socket, or -1.
int localPortOf(int fd) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) return -1;
  if (a.ss_family == AF_INET) return ntohs(reinterpret_cast<sockaddr_in*>(&a)->sin_port);
  return -1;
}

}  // namespace

TraciRelay::TraciRelay(const std::string& host, int port, double wait_s, const std::string& owner)
    : where_(host + ":" + std::to_string(port)) {
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_s));
  std::string why;
  while ((server_fd_ = connectRound(host, port, why)) < 0) {
    if (Clock::now() >= deadline) {
      const double tried = std::chrono::duration<double>(Clock::now() - start).count();
      throw SimulationError(owner + ": cannot connect to a TraCI server at " + where_ + ": " + why +
                            (wait_s > 0.0 ? " (tried for " + numberText(std::round(tried * 10.0) / 10.0) +
                                                " s: sumo.connect_timeout_s, uabs live --connect-timeout)"
                                          : std::string(" (one attempt; to wait for a server that is starting, give "
                                                        "uabs live --connect-timeout S or sumo.connect_timeout_s)")));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::listen(listen_fd_, 4) != 0 || (local_port_ = localPortOf(listen_fd_)) <= 0) {
    const std::string text = std::strerror(errno);
    ::close(server_fd_);
    if (listen_fd_ >= 0) ::close(listen_fd_);
    throw SimulationError(owner + ": cannot open the loopback port of the TraCI relay: " + text);
  }
  thread_ = std::thread([this] { run(); });
}

TraciRelay::~TraciRelay() {
  cut();
  if (thread_.joinable()) thread_.join();
  for (const int fd : {server_fd_, listen_fd_, client_fd_.load()})
    if (fd >= 0) ::close(fd);
}

void TraciRelay::cut() noexcept {
  stopping_.store(true);
  // shutdown (not close): the descriptors stay valid until the thread has ended.
  for (const int fd : {server_fd_, listen_fd_, client_fd_.load()})
    if (fd >= 0) ::shutdown(fd, SHUT_RDWR);
}

std::optional<std::string> TraciRelay::violation() const {
  std::lock_guard lock(mutex_);
  return violation_;
}

bool TraciRelay::serverClosed() const {
  std::lock_guard lock(mutex_);
  return server_closed_;
}

std::string TraciRelay::partialText() const {
  const long long have = partial_have_.load();
  if (have == 0) return {};
  const long long total = partial_total_.load();
  if (total == 0) return "; " + std::to_string(have) + " of the 4 bytes of an answer's length had come";
  return "; " + std::to_string(have) + " of the " + std::to_string(total) + " bytes of an answer had come";
}

void TraciRelay::run() noexcept {
  try {
    if (acceptClient()) pump();
  } catch (...) {
    fail("the relay failed (out of memory?)");
  }
}

/// Accepts libtraci's connection: one whose other end is a socket of this process.
bool TraciRelay::acceptClient() {
  while (!stopping_.load()) {
    sockaddr_in peer{};
    socklen_t len = sizeof peer;
    const int fd = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&peer), &len, SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    bool ours = false;
    for (const int own : socketFds())
      if (own != fd && localPortOf(own) == ntohs(peer.sin_port)) ours = true;
    if (!ours || stopping_.load()) {
      ::close(fd);
      continue;
    }
    noDelay(fd);
    client_fd_.store(fd);
    if (stopping_.load()) ::shutdown(fd, SHUT_RDWR);  // a cut() that came before the store
    return true;
  }
  return false;
}

void TraciRelay::pump() {
  std::string up, down;
  const int client = client_fd_.load();
  pollfd p[2] = {{server_fd_, POLLIN, 0}, {client, POLLIN, 0}};
  for (;;) {
    p[0].revents = p[1].revents = 0;
    if (::poll(p, 2, -1) < 0) {
      if (errno == EINTR) continue;
      fail(std::string("the relay's poll failed: ") + std::strerror(errno));
      return;
    }
    // The server's side first: its end is seen before a request that would go to it.
    if (p[0].revents != 0 && !fromServer(down)) return;
    if (p[1].revents != 0 && !fromClient(up)) return;
  }
}

/// The server went away: in the middle of an answer a protocol failure, else a close
/// (libtraci then sees its connection end). Returns false: the relay stops.
bool TraciRelay::serverGone(bool mid_answer) {
  if (mid_answer) {
    fail("the server closed the connection in the middle of an answer" + partialText());
    return false;
  }
  std::lock_guard lock(mutex_);
  server_closed_ = true;
  ::shutdown(client_fd_.load(), SHUT_RDWR);
  return false;
}

/// Requests go on at once; the relay notes the command each one must be answered for.
bool TraciRelay::fromClient(std::string& up) {
  char buf[65536];
  const ssize_t n = ::recv(client_fd_.load(), buf, sizeof buf, 0);
  if (n < 0 && errno == EINTR) return true;
  if (n <= 0) return false;  // libtraci closed (after close, or a cut)
  if (!sendAll(server_fd_, buf, static_cast<std::size_t>(n))) return serverGone(partial_have_.load() > 0);
  up.append(buf, static_cast<std::size_t>(n));
  while (up.size() >= 4) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(up.data());
    const std::int64_t total = messageLength(bytes);
    if (total < 6) {  // not libtraci's: answers are then checked against no command
      up.clear();
      break;
    }
    if (static_cast<std::int64_t>(up.size()) < total) break;
    due_.push_back(firstCommand(bytes + 4, static_cast<std::size_t>(total - 4)));
    up.erase(0, static_cast<std::size_t>(total));
  }
  return true;
}

/// Answers are held until they are whole and pass the checks.
bool TraciRelay::fromServer(std::string& down) {
  char buf[65536];
  const ssize_t n = ::recv(server_fd_, buf, sizeof buf, 0);
  if (n < 0 && errno == EINTR) return true;
  if (n <= 0) {
    if (stopping_.load()) return false;
    return serverGone(!down.empty());
  }
  down.append(buf, static_cast<std::size_t>(n));
  return forward(down);
}

/// Forwards the whole answers at the front of `down`; false once the relay has cut.
bool TraciRelay::forward(std::string& down) {
  while (down.size() >= 4) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(down.data());
    const std::int32_t total = messageLength(bytes);
    const std::string to = due_.empty() ? std::string("no request") : commandName(due_.front());
    if (auto problem = lengthProblem(total)) {
      fail("its answer to " + to + " has " + *problem);
      return false;
    }
    partial_total_.store(total);
    if (static_cast<std::int64_t>(down.size()) < total) break;
    if (due_.empty()) {
      fail("it sent an answer when no request was waiting for one");
      return false;
    }
    int status = -1;
    if (auto problem = answerProblem(due_.front(), bytes + 4, static_cast<std::size_t>(total) - 4, status)) {
      fail("its answer to " + to + " is no TraCI answer: " + *problem);
      return false;
    }
    due_.pop_front();
    last_status_.store(status, std::memory_order_release);
    if (!sendAll(client_fd_.load(), down.data(), static_cast<std::size_t>(total))) return false;
    down.erase(0, static_cast<std::size_t>(total));
    partial_total_.store(0);
  }
  partial_have_.store(static_cast<long long>(down.size()));
  return true;
}

void TraciRelay::fail(const std::string& text) {
  {
    std::lock_guard lock(mutex_);
    if (!violation_) violation_ = text;
  }
  cut();
}

}  // namespace uabs::traffic::sumo_detail
