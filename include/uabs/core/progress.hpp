#pragma once
/// \file progress.hpp
/// Progress of long work on stderr: what is running (task i of K, episode, packets), the
/// rate and the time left. Thread-safe; prints at most once per interval.

#include <chrono>
#include <cstdint>
#include <mutex>
#include <ostream>
#include <string>

namespace uabs {

class Progress {
 public:
  /// `total` counts the units of work (e.g. episodes over all tasks, seeds and methods).
  Progress(std::string label, std::uint64_t total, std::ostream& out, double interval_s = 2.0);

  /// Adds `units` done and, if the interval has passed, prints `detail` with rate and ETA.
  void advance(std::uint64_t units, const std::string& detail);
  /// Prints the final line (total time, mean rate).
  void finish(const std::string& detail = {});

  std::uint64_t done() const;
  double elapsedSeconds() const;

  /// "1h02m", "3m05s", "12s".
  static std::string formatDuration(double seconds);

 private:
  void print(const std::string& detail, bool final);

  std::string label_;
  std::uint64_t total_;
  std::uint64_t done_ = 0;
  std::ostream& out_;
  double interval_s_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  mutable std::mutex mutex_;
};

}  // namespace uabs
