#include "uabs/core/progress.hpp"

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
    const double left = rate > 0 && total_ > done_ ? static_cast<double>(total_ - done_) / rate : 0.0;
    const double pct = total_ > 0 ? 100.0 * static_cast<double>(done_) / static_cast<double>(total_) : 100.0;
    std::snprintf(head, sizeof head, "[%s] %5.1f%% %llu/%llu  %.1f/s  ETA %s", label_.c_str(), pct,
                  static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_), rate,
                  formatDuration(left).c_str());
  }
  out_ << head;
  if (!detail.empty()) out_ << "  " << detail;
  out_ << '\n';
  out_.flush();
}

}  // namespace uabs
