#include "uabs/core/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace uabs {

using Clock = std::chrono::steady_clock;

Progress::Progress(std::string label, std::uint64_t total, std::ostream& out, double interval_s)
    : label_(std::move(label)), total_(total), out_(out), interval_s_(interval_s), start_(Clock::now()), last_print_(start_) {}

void Progress::advance(std::uint64_t units, const std::string& detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += units;
  const auto now = Clock::now();
  if (std::chrono::duration<double>(now - last_print_).count() >= interval_s_) {
    last_print_ = now;
    print(detail, false);
  }
}

void Progress::expect(const std::string& key, std::uint64_t tasks, std::uint64_t episodes_per_task, bool task_end_work) {
  std::lock_guard<std::mutex> lock(mutex_);
  Kind& k = kinds_[key];
  k.task_end_work = task_end_work;
  k.tasks_total += tasks;
  k.units_total += tasks * episodes_per_task;
  k.episodes_per_task = episodes_per_task;
}

void Progress::advance(const std::string& detail, const std::string& key, double gap_s, bool first_of_task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Kind& k = kinds_[key];
    k.units_done += 1;
    if (gap_s >= 0) {
      if (first_of_task) {
        // The gap holds this episode too: count that part as an episode.
        const double episode = k.episodes_timed > 0 ? k.episode_s / static_cast<double>(k.episodes_timed) : 0.0;
        k.task_end_s += std::max(0.0, gap_s - episode);
        k.episode_s += std::min(gap_s, episode);
        k.task_ends_timed += 1;
        if (k.episodes_timed > 0) k.episodes_timed += 1;
      } else {
        k.episode_s += gap_s;
        k.episodes_timed += 1;
      }
    }
  }
  advance(1, detail);
}

double Progress::secondsLeft(double elapsed_s, bool* lower_bound) const {
  if (lower_bound != nullptr) *lower_bound = false;
  const double rate = elapsed_s > 0 ? static_cast<double>(done_) / elapsed_s : 0.0;
  const double by_rate = rate > 0 && total_ > done_ ? static_cast<double>(total_ - done_) / rate : 0.0;
  bool expected = false;
  double worker_s = 0, episode_s = 0, end_s = 0;
  std::uint64_t episodes = 0, ends = 0;
  for (const auto& [key, k] : kinds_) {
    expected |= k.tasks_total > 0;
    worker_s += k.episode_s + k.task_end_s;
    episode_s += k.episode_s;
    episodes += k.episodes_timed;
    if (k.task_end_work) {  // the mean task end of the kinds with task-end work
      end_s += k.task_end_s;
      ends += k.task_ends_timed;
    }
  }
  if (!expected || worker_s <= 0 || episodes == 0) {
    if (lower_bound != nullptr) *lower_bound = expected && done_ < total_;
    return by_rate;
  }
  // Worker time left, per kind, at its own measured costs (else all kinds' mean).
  double left = 0;
  bool unknown = false;
  for (const auto& [key, k] : kinds_) {
    if (k.tasks_total == 0) continue;
    const double per_episode = k.episodes_timed > 0 ? k.episode_s / static_cast<double>(k.episodes_timed)
                                                    : episode_s / static_cast<double>(episodes);
    double per_end = 0;
    if (k.task_ends_timed > 0)
      per_end = k.task_end_s / static_cast<double>(k.task_ends_timed);
    else if (k.task_end_work && ends > 0)
      per_end = end_s / static_cast<double>(ends);  // as the other kinds' so far
    const std::uint64_t units_left = k.units_total > k.units_done ? k.units_total - k.units_done : 0;
    const std::uint64_t tasks_done = k.episodes_per_task > 0 ? k.units_done / k.episodes_per_task : 0;
    const std::uint64_t ends_left = k.tasks_total > tasks_done ? k.tasks_total - tasks_done : 0;
    left += static_cast<double>(units_left) * per_episode + static_cast<double>(ends_left) * per_end;
    unknown |= k.task_end_work && ends_left > 0 && k.task_ends_timed == 0 && ends == 0;
  }
  if (lower_bound != nullptr) *lower_bound = unknown;
  // Worker time to wall time: parallel workers (and time not measured) as so far.
  return left * (elapsed_s / worker_s);
}

void Progress::finish(const std::string& detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  print(detail, true);
}

std::uint64_t Progress::done() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_;
}

double Progress::elapsedSeconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

std::string Progress::formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60)
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%llds", s);
  return buf;
}

void Progress::print(const std::string& detail, bool final) {
  const double elapsed = elapsedSeconds();
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
  char head[160];
  if (final) {
    std::snprintf(head, sizeof head, "[%s] done %llu/%llu in %s (%.1f/s)", label_.c_str(),
                  static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_),
                  formatDuration(elapsed).c_str(), rate);
  } else {
    bool lower_bound = false;
    const double left = secondsLeft(elapsed, &lower_bound);
    const double pct = total_ > 0 ? 100.0 * static_cast<double>(done_) / static_cast<double>(total_) : 100.0;
    std::snprintf(head, sizeof head, "[%s] %5.1f%% %llu/%llu  %.1f/s  ETA %s%s", label_.c_str(), pct,
                  static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_), rate,
                  lower_bound ? ">" : "", formatDuration(left).c_str());
  }
  out_ << head;
  if (!detail.empty()) out_ << "  " << detail;
  out_ << '\n';
  out_.flush();
}

}  // namespace uabs
