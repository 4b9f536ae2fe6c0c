// `uabs live` in a watched child process (supervisor.hpp).
#include "uabs/live/supervisor.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <spdlog/spdlog.h>
#include <sstream>
#include <string>
#include <vector>

#include "live_lines.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/service/state_lock.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::live {

namespace fs = std::filesystem;
using config::Json;

namespace {

volatile sig_atomic_t g_child = 0;

void forwardSignal(int sig) {
  if (g_child > 0) ::kill(g_child, sig);
}

/// The JSON lines of `file` after its first `offset` bytes (the lines of the child's run).
std::vector<Json> linesAfter(const fs::path& file, std::uintmax_t offset) {
  std::vector<Json> out;
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  std::string line;
  while (std::getline(in, line)) {
    try {
      out.push_back(Json::parse(line));
    } catch (const Json::exception&) {
      // a torn line of the dead child
    }
  }
  return out;
}

/// The last lines embedded SUMO wrote while it started (libsumo's stderr is captured to
/// <state>/sumo/libsumo-stderr.log meanwhile), if it wrote them during the child's life.
std::string startStderr(const fs::path& state, fs::file_time_type since) {
  const fs::path file = state / "sumo" / "libsumo-stderr.log";
  std::error_code ec;
  if (!fs::exists(file, ec) || fs::last_write_time(file, ec) < since) return {};
  std::ifstream in(file);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) lines.push_back(line);
  std::string out;
  for (std::size_t k = lines.size() > 4 ? lines.size() - 4 : 0; k < lines.size(); ++k)
    out += (out.empty() ? "" : " | ") + lines[k];
  return out.empty() ? out : "; SUMO's stderr (" + file.string() + "): " + out;
}

/// What the child's run.jsonl lines say: whether it ended its run, started its
/// simulation, and runs it in its own process.
struct ChildRun {
  bool ended = false;
  bool started = false;
  bool embedded = false;
};

ChildRun childRun(const std::vector<Json>& lines) {
  ChildRun r;
  for (const Json& j : lines) {
    const std::string event = j.value("event", "");
    if (event == "end") r.ended = true;
    if (event == "start" && j.contains("sumo")) {
      r.started = true;
      r.embedded = j["sumo"].value("describe", "").rfind("libsumo", 0) == 0;
    }
  }
  return r;
}

/// The parent's part after a child that died by a signal (or by the hang watchdog).
int afterDeath(const fs::path& state, std::uintmax_t offset, fs::file_time_type since, pid_t child, int status) {
  const fs::path log = state / "live" / "run.jsonl";
  const bool hang = WIFEXITED(status);
  const int code = hang ? traffic::kEmbeddedHangExitStatus : 2;
  const std::string how = hang ? "was ended by the embedded hang watchdog (exit status " + std::to_string(code) +
                                     ": a libsumo call did not return within --step-timeout)"
                               : "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
                                     ::strsignal(WTERMSIG(status)) + ")";
  const ChildRun run = childRun(linesAfter(log, offset));
  const std::string worker = "uabs live's worker process (pid " + std::to_string(child) + ") ";
  if (run.ended) {
    spdlog::error("live: {}{} after it had ended its run", worker, how);
    return code;
  }
  const bool sumo = hang || !run.started || run.embedded;
  std::string message = worker + how + (run.started ? " during the run" : " while the simulation started");
  if (sumo && !hang)
    message += "; embedded SUMO (libsumo) runs in that process and SUMO 1.15 aborts on some inputs (its assertions); "
               "--backend traci runs the same SUMO as a server of its own";
  message += startStderr(state, since);
  const std::string cause = sumo ? "sumo_failed" : "crashed";
  try {
    const service::StateLock lock(state);
    JsonlWriter(log).write(startFailedLine(message, cause));
  } catch (const Error& e) {
    spdlog::error("live: no end line in {}: {}", log.string(), e.what());
  }
  spdlog::error("live: {}", message);
  std::cout << "live: ended: " << cause << "\n";
  return code;
}

}  // namespace

int superviseLive(const fs::path& state, const std::function<int()>& work) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const fs::path log = state / "live" / "run.jsonl";
  std::error_code ec;
  const std::uintmax_t offset = fs::exists(log, ec) ? fs::file_size(log, ec) : 0;
  const auto since = fs::file_time_type::clock::now();
  sigset_t stops, old;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  ::sigprocmask(SIG_BLOCK, &stops, &old);  // a signal during the fork reaches the child after it
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) {
    ::sigprocmask(SIG_SETMASK, &old, nullptr);
    spdlog::warn("live: cannot start the worker process ({}); running unwatched", std::strerror(errno));
    return work();
  }
  if (child == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(2);  // the parent is gone already
    ::sigprocmask(SIG_SETMASK, &old, nullptr);
    return work();
  }
  g_child = child;
  struct sigaction sa {};
  sa.sa_handler = forwardSignal;
  sa.sa_flags = SA_RESTART;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigprocmask(SIG_SETMASK, &old, nullptr);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) != traffic::kEmbeddedHangExitStatus) return WEXITSTATUS(status);
  return afterDeath(state, offset, since, child, status);
}

}  // namespace uabs::live
