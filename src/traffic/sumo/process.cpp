#include "process.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "uabs/core/error.hpp"

extern char** environ;

namespace uabs::traffic::sumo_detail {

namespace fs = std::filesystem;

namespace {

bool executable(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

std::string sumoHome() {
  if (const char* h = std::getenv("SUMO_HOME"); h != nullptr && *h != '\0') return h;
  std::error_code ec;
  if (fs::is_directory("/usr/share/sumo", ec)) return "/usr/share/sumo";
  return {};
}

bool listeningIn(const char* table, int port) {
  std::ifstream in(table);
  if (!in) return false;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string sl, local, remote, state;
    if (!(s >> sl >> local >> remote >> state)) continue;
    if (state != "0A") continue;  // TCP_LISTEN
    const auto colon = local.rfind(':');
    if (colon == std::string::npos) continue;
    if (std::strtol(local.c_str() + colon + 1, nullptr, 16) == port) return true;
  }
  return false;
}

}  // namespace

std::string findExecutable(const std::string& name) {
  if (name.empty()) return {};
  if (name.find('/') != std::string::npos) return executable(name) ? name : std::string();
  if (const char* path = std::getenv("PATH"); path != nullptr) {
    std::string p(path);
    std::size_t start = 0;
    while (start <= p.size()) {
      const std::size_t end = p.find(':', start);
      // (built by appending: GCC 12 warns falsely (-Wrestrict) on dir = "." and dir + "/" + name)
      std::string candidate = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (candidate.empty()) candidate.push_back('.');
      candidate.append(1, '/').append(name);
      if (executable(candidate)) return candidate;
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  for (const std::string& home : {sumoHome(), std::string("/usr/share/sumo")}) {
    if (home.empty()) continue;
    std::string candidate = home;
    candidate.append("/bin/").append(name);
    if (executable(candidate)) return candidate;
  }
  return {};
}

int freeTcpPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw SimulationError(std::string("cannot create a socket to find a free port: ") + std::strerror(errno));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw SimulationError("cannot find a free TCP port: " + why);
  }
  ::close(fd);
  return ntohs(addr.sin_port);
}

bool isListening(int port) { return listeningIn("/proc/net/tcp", port) || listeningIn("/proc/net/tcp6", port); }

std::set<int> socketFds() {
  std::set<int> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc/self/fd", ec)) {
    std::error_code ec2;
    const auto target = fs::read_symlink(entry.path(), ec2);
    if (ec2) continue;
    if (target.string().rfind("socket:", 0) == 0) {
      try {
        out.insert(std::stoi(entry.path().filename().string()));
      } catch (...) {
      }
    }
  }
  return out;
}

int peerPort(int fd) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return -1;
  if (addr.ss_family == AF_INET) return ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
  if (addr.ss_family == AF_INET6) return ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port);
  return -1;
}

void ignoreSigpipe() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction current {};
    if (::sigaction(SIGPIPE, nullptr, &current) == 0 && current.sa_handler == SIG_DFL) {
      struct sigaction ignore {};
      ignore.sa_handler = SIG_IGN;
      sigemptyset(&ignore.sa_mask);
      ::sigaction(SIGPIPE, &ignore, nullptr);
    }
  });
}

// --- ServerProcess --------------------------------------------------------------------

namespace {

/// Strings and the null-terminated pointer array execve() takes (seal() once the strings are final).
struct CStrings {
  std::vector<std::string> strings;
  std::vector<char*> pointers;

  void seal() {
    for (auto& s : strings) pointers.push_back(s.data());
    pointers.push_back(nullptr);
  }
};

/// This process's environment, with SUMO_HOME added when it is missing.
std::vector<std::string> childEnvironment() {
  std::vector<std::string> env;
  bool has_home = false;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    env.emplace_back(*e);
    if (env.back().rfind("SUMO_HOME=", 0) == 0) has_home = true;
  }
  if (!has_home) {
    const std::string home = sumoHome();
    if (!home.empty()) env.push_back("SUMO_HOME=" + home);
  }
  return env;
}

/// The child after fork(): only async-signal-safe calls. Writes errno to `err_fd` if exec fails.
[[noreturn]] void execChild(pid_t parent, int null_fd, int log_fd, int err_fd, const char* cwd, char* const* argv,
                            char* const* envp) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  ::dup2(null_fd, 0);
  ::dup2(log_fd, 1);
  ::dup2(log_fd, 2);
  int err = 0;
  if (*cwd != '\0' && ::chdir(cwd) != 0) {
    err = errno;
  } else {
    ::execve(argv[0], argv, envp);
    err = errno;
  }
  [[maybe_unused]] const ssize_t n = ::write(err_fd, &err, sizeof err);
  ::_exit(127);
}

}  // namespace

ServerProcess::ServerProcess(const std::string& binary, const std::vector<std::string>& args, const std::string& cwd,
                             const std::string& log)
    : log_(log) {
  // Everything the child needs is prepared before fork(): after it, only async-signal-safe calls.
  CStrings argv;
  argv.strings.push_back(binary);
  argv.strings.insert(argv.strings.end(), args.begin(), args.end());
  argv.seal();
  CStrings envp;
  envp.strings = childEnvironment();
  envp.seal();

  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) throw SimulationError(log + ": cannot create the SUMO server log: " + std::strerror(errno));
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  int pipe_fd[2] = {-1, -1};
  if (null_fd < 0 || ::pipe2(pipe_fd, O_CLOEXEC) != 0) {
    const std::string why = std::strerror(errno);
    ::close(log_fd);
    if (null_fd >= 0) ::close(null_fd);
    throw SimulationError("cannot prepare to start " + binary + ": " + why);
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const std::string why = std::strerror(errno);
    ::close(log_fd);
    ::close(null_fd);
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    throw SimulationError("cannot start " + binary + ": fork failed: " + why);
  }
  if (pid == 0) execChild(parent, null_fd, log_fd, pipe_fd[1], cwd.c_str(), argv.pointers.data(), envp.pointers.data());
  ::close(log_fd);
  ::close(null_fd);
  ::close(pipe_fd[1]);
  int err = 0;
  ssize_t n = 0;
  do {
    n = ::read(pipe_fd[0], &err, sizeof err);
  } while (n < 0 && errno == EINTR);
  ::close(pipe_fd[0]);
  pid_ = pid;
  if (n == static_cast<ssize_t>(sizeof err)) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    status_ = status;
    throw SimulationError("cannot execute " + binary + " (in folder " + cwd + "): " + std::strerror(err));
  }
}

ServerProcess::~ServerProcess() { stop(std::chrono::milliseconds(2000)); }

ServerProcess::ServerProcess(ServerProcess&& other) noexcept
    : pid_(other.pid_), status_(other.status_), log_(std::move(other.log_)) {
  other.pid_ = 0;
  other.status_.reset();
}

ServerProcess& ServerProcess::operator=(ServerProcess&& other) noexcept {
  if (this != &other) {
    stop(std::chrono::milliseconds(2000));
    pid_ = other.pid_;
    status_ = other.status_;
    log_ = std::move(other.log_);
    other.pid_ = 0;
    other.status_.reset();
  }
  return *this;
}

bool ServerProcess::alive() {
  if (pid_ <= 0 || status_) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    status_ = status;
    return false;
  }
  return r == 0;
}

void ServerProcess::kill() noexcept {
  // Not reaped yet (the reaping happens on this object's owner thread, after the kill), so
  // the pid cannot have been reused.
  if (pid_ > 0 && !status_) ::kill(pid_, SIGKILL);
}

void ServerProcess::stop(std::chrono::milliseconds timeout) noexcept {
  if (pid_ <= 0 || status_) return;
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (alive() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (!status_) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    status_ = status;
  }
}

std::string ServerProcess::exitText() {
  if (alive()) return "running";
  if (!status_) return "not started";
  const int s = *status_;
  if (WIFEXITED(s)) return "exited with status " + std::to_string(WEXITSTATUS(s));
  if (WIFSIGNALED(s)) return "killed by signal " + std::to_string(WTERMSIG(s)) + " (" + ::strsignal(WTERMSIG(s)) + ")";
  return "ended (status " + std::to_string(s) + ")";
}

std::string ServerProcess::logTail(std::size_t lines) const {
  std::ifstream in(log_);
  if (!in) return {};
  std::vector<std::string> all;
  std::string line;
  while (std::getline(in, line)) all.push_back(line);
  std::string out;
  const std::size_t from = all.size() > lines ? all.size() - lines : 0;
  for (std::size_t k = from; k < all.size(); ++k) out += (out.empty() ? "" : "\n") + all[k];
  return out;
}

// --- Watchdog --------------------------------------------------------------------------

Watchdog::Watchdog() : thread_([this] { loop(); }) {}

Watchdog::~Watchdog() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void Watchdog::arm(double seconds, std::function<void()> action, std::string what) {
  bool wake = false;
  {
    std::lock_guard lock(mutex_);
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
    action_ = std::move(action);
    what_ = std::move(what);
    seconds_ = seconds;
    fired_ = false;
    // The thread only needs waking when it would sleep past the new deadline; re-arming
    // every step with a later deadline (the usual case) then costs no thread switch.
    wake = *deadline_ < sleeping_until_;
  }
  if (wake) cv_.notify_all();
}

void Watchdog::disarm() {
  std::lock_guard lock(mutex_);
  deadline_.reset();
}

bool Watchdog::fired() const {
  std::lock_guard lock(mutex_);
  return fired_;
}

std::string Watchdog::what() const {
  std::lock_guard lock(mutex_);
  return what_;
}

double Watchdog::seconds() const {
  std::lock_guard lock(mutex_);
  return seconds_;
}

void Watchdog::loop() {
  std::unique_lock lock(mutex_);
  while (!quit_) {
    if (!deadline_) {
      sleeping_until_ = std::chrono::steady_clock::time_point::max();
      cv_.wait(lock);
      continue;
    }
    // A deadline moved later (disarm, arm again) is found when the earlier one passes.
    const auto deadline = *deadline_;
    sleeping_until_ = deadline;
    if (cv_.wait_until(lock, deadline) == std::cv_status::timeout && deadline_ && *deadline_ == deadline && !quit_) {
      deadline_.reset();
      fired_ = true;
      auto action = action_;
      lock.unlock();
      if (action) action();
      lock.lock();
    }
  }
}

}  // namespace uabs::traffic::sumo_detail
