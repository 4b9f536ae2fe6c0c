#pragma once
/// \file cpu_time.hpp
/// CPU seconds the calling thread has used (user + system), for costs that must not depend
/// on what else the machine runs: wall time under load counts the waits for a core, this
/// does not.

#include <ctime>

namespace uabs {

inline double threadCpuSeconds() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0.0;
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace uabs
