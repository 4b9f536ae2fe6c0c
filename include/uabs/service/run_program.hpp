#pragma once
/// \file run_program.hpp
/// Runs an external program (netconvert, ...) from an argument vector, never through a
/// shell: posix_spawnp, stdout and stderr to a log file, a time limit, and the stop flag
/// of the service honoured (the child is killed).

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

namespace uabs::service {

struct ProgramResult {
  int exit_code = -1;     ///< exit status; 128 + signal when killed by one
  bool timed_out = false;
  bool stopped = false;   ///< killed because the stop flag was set
  bool not_found = false; ///< the program could not be started
  std::string log_tail;   ///< last lines of its output (for error messages)
  bool ok() const noexcept { return exit_code == 0 && !timed_out && !stopped && !not_found; }
};

/// Runs argv[0] (looked up in PATH) with `argv`, output appended to `log`, waiting at
/// most `timeout_s` seconds.
ProgramResult runProgram(const std::vector<std::string>& argv, const std::filesystem::path& log, double timeout_s,
                         const std::atomic<bool>* stop = nullptr);

}  // namespace uabs::service
