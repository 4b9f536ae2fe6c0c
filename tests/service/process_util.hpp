#pragma once
// Starting `uabs` as a child process (fork + execv, an argument vector, no shell) with its
// output in a file, waiting for it, and polling for conditions.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace uabs::test {

struct Child {
  pid_t pid = -1;
  std::filesystem::path log;
  std::string output() const {
    std::ifstream in(log);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
};

/// The built uabs binary.
inline std::string uabsBinary() { return std::string(UABS_BINARY_DIR) + "/uabs"; }

/// Starts `argv[0]` (a path, or a name looked up in PATH) with `argv`.
inline Child spawnProgram(const std::vector<std::string>& argv, const std::filesystem::path& log) {
  Child c;
  c.log = log;
  c.pid = ::fork();
  if (c.pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  return c;
}

inline Child spawnUabs(const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<std::string> argv{uabsBinary()};
  argv.insert(argv.end(), args.begin(), args.end());
  return spawnProgram(argv, log);
}

/// Exit code, 128 + signal if killed, -1 on timeout (the child is then killed).
inline int waitExit(const Child& c, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (std::chrono::steady_clock::now() > until) {
      ::kill(c.pid, SIGKILL);
      ::waitpid(c.pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

inline bool waitUntil(const std::function<bool()>& condition, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return condition();
}

}  // namespace uabs::test
