// Real-time pacing (pacer.hpp).
#include "uabs/runner/pacer.hpp"

#include <thread>

namespace uabs::runner {

Pacer::Pacer(double factor, double step_s) : period_(step_s / factor) {}

std::optional<double> Pacer::wait(long long n) {
  const auto due = start_ + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(period_ * static_cast<double>(n)));
  const auto now = Clock::now();
  if (now >= due) return std::chrono::duration<double>(now - due).count();
  std::this_thread::sleep_until(due);
  return std::nullopt;
}

}  // namespace uabs::runner
