#pragma once
// Internal to `uabs live`: what the live loop measures in a window: ground users in the
// area per step (and the abrupt-change test on them), step latency, pacing lateness.

#include <algorithm>
#include <cmath>
#include <vector>

#include "uabs/core/config_fields.hpp"

namespace uabs::live {

class WindowStats {
 public:
  /// One step: its wall time [s] and the ground users in the area after it.
  void step(double latency_s, int users) {
    latency_.push_back(latency_s);
    users_.push_back(users);
    sum_ += users;
  }
  /// Appends another window's steps (the run's statistics from its windows').
  void add(const WindowStats& other) {
    latency_.insert(latency_.end(), other.latency_.begin(), other.latency_.end());
    users_.insert(users_.end(), other.users_.begin(), other.users_.end());
    sum_ += other.sum_;
    late_steps_ += other.late_steps_;
    max_late_ = std::max(max_late_, other.max_late_);
  }
  /// The pacer found this step `s` seconds behind its due time.
  void late(double s) {
    ++late_steps_;
    max_late_ = std::max(max_late_, s);
  }
  /// True when the ground users of the last `recent` steps are, on average, more than
  /// `factor` times those of the window's earlier steps, or less than 1/factor of them,
  /// and the larger of the two means is at least `min_users` (a sustained jump, not a
  /// one-step fluctuation of a few vehicles).
  bool abrupt(double factor, int min_users, std::size_t recent = 30) const {
    if (users_.size() < 2 * recent) return false;
    double late = 0.0;
    for (std::size_t k = users_.size() - recent; k < users_.size(); ++k) late += users_[k];
    const double before = (sum_ - late) / static_cast<double>(users_.size() - recent);
    late /= static_cast<double>(recent);
    if (std::max(late, before) < min_users) return false;
    return late > factor * before || late * factor < before;
  }
  int lateSteps() const { return late_steps_; }
  double maxLate() const { return max_late_; }

  config::Json usersJson() const {
    if (users_.empty()) return config::Json{{"mean", 0}, {"min", 0}, {"max", 0}};
    const auto [lo, hi] = std::minmax_element(users_.begin(), users_.end());
    return config::Json{{"mean", std::round(1000.0 * sum_ / static_cast<double>(users_.size())) / 1000.0},
                        {"min", *lo},
                        {"max", *hi}};
  }
  /// Median and 99th percentile of the step wall times [ms].
  config::Json latencyJson() const {
    if (latency_.empty()) return nullptr;
    std::vector<double> v = latency_;
    std::sort(v.begin(), v.end());
    auto q = [&](double p) { return std::round(1e6 * v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))]) / 1000.0; };
    return config::Json{{"median", q(0.5)}, {"p99", q(0.99)}, {"max", std::round(1e6 * v.back()) / 1000.0}};
  }

 private:
  std::vector<double> latency_;
  std::vector<int> users_;
  double sum_ = 0.0;
  int late_steps_ = 0;
  double max_late_ = 0.0;
};

}  // namespace uabs::live
