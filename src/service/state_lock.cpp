#include "uabs/service/state_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"

namespace uabs::service {

namespace fs = std::filesystem;

namespace {

/// "uabs live", "uabs serve", ...: the holder's program and command from its command
/// line (/proc/<pid>/cmdline), or "uabs" when it cannot be read.
std::string holderCommand(const std::string& pid) {
  std::ifstream in("/proc/" + pid + "/cmdline", std::ios::binary);
  std::vector<std::string> args;
  std::string arg;
  while (std::getline(in, arg, '\0')) args.push_back(arg);
  if (args.empty()) return "uabs";
  std::string command = fs::path(args[0]).filename().string();
  for (std::size_t k = 1; k < args.size(); ++k)
    if (!args[k].empty() && args[k][0] != '-') return command + " " + args[k];
  return command;
}

}  // namespace

StateLock::StateLock(const fs::path& state) {
  makeDirectories(state);
  const fs::path file = state / "lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(file.string() + ": cannot open lock file: " + std::strerror(errno));
  // A holder that is ending lets go a moment later (e.g. uabs live's worker, killed with
  // its parent by a kill -9): a busy lock is tried for 1 s before it counts as held.
  int err = 0;
  for (int k = 0; k < 50; ++k) {
    err = ::flock(fd_, LOCK_EX | LOCK_NB) == 0 ? 0 : errno;
    if (err != EWOULDBLOCK) break;
    ::usleep(20000);
  }
  if (err != 0) {
    char buf[32] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("?");
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    if (err == EWOULDBLOCK)
      throw Error(state.string() + ": state folder is in use by another " + holderCommand(holder) + " (pid " + holder +
                  "); one process per state folder");
    throw IoError(file.string() + ": flock failed: " + std::strerror(err));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t w = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

StateLock::~StateLock() {
  if (fd_ >= 0) {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
}

bool StateLock::held(const fs::path& state) {
  const fs::path file = state / "lock";
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool busy = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  return busy;
}

}  // namespace uabs::service
