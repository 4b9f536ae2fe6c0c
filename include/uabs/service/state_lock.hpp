#pragma once
/// \file state_lock.hpp
/// One service per state folder: an exclusive flock(2) on `<state>/lock`, held for the
/// lifetime of the StateLock. The kernel drops it when the process dies (kill -9
/// included), so a crashed service never leaves a stale lock behind. The file holds the
/// pid of the holder, for the message a second service prints.

#include <filesystem>
#include <string>

namespace uabs::service {

class StateLock {
 public:
  /// Takes the lock (a busy one is tried for 1 s: a holder that is ending lets go) or
  /// throws Error ("... is in use by another uabs live (pid 123)": the holder's command).
  explicit StateLock(const std::filesystem::path& state);
  ~StateLock();
  StateLock(const StateLock&) = delete;
  StateLock& operator=(const StateLock&) = delete;

  /// True if some process holds the lock of `state` now (does not take it).
  static bool held(const std::filesystem::path& state);

 private:
  int fd_ = -1;
};

}  // namespace uabs::service
