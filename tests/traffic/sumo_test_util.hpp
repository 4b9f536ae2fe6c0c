#pragma once
// Helpers shared by the SUMO tests.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "uabs/traffic/sumo_traffic.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::traffic::testing {

namespace fs = std::filesystem;

inline std::string defaultScenario() { return std::string(UABS_SOURCE_DIR) + "/sumo_scenarios/default/default.sumocfg"; }

/// ../shared/scenarios/bologna (or $UABS_BOLOGNA_DIR, as tools/fetch_bologna.sh suggests).
inline std::string bolognaDir() {
  if (const char* d = std::getenv("UABS_BOLOGNA_DIR"); d != nullptr && *d != '\0') return d;
  return std::string(UABS_SOURCE_DIR) + "/../shared/scenarios/bologna";
}
inline std::string bolognaJoined() { return bolognaDir() + "/joined/run.sumocfg"; }

#define UABS_REQUIRE_BOLOGNA()                                                                              \
  do {                                                                                                      \
    if (!std::filesystem::exists(::uabs::traffic::testing::bolognaJoined()))                                \
      GTEST_SKIP() << "Bologna scenario not found at " << ::uabs::traffic::testing::bolognaJoined()         \
                   << " (it lives in ../shared/scenarios; or run tools/fetch_bologna.sh and set UABS_BOLOGNA_DIR)"; \
  } while (0)

/// A fresh temporary folder, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string t = (fs::temp_directory_path() / "uabs-test-XXXXXX").string();
    if (::mkdtemp(t.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = t;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

/// Every entry of a folder tree with its size and modification time.
inline std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> snapshot(const fs::path& dir) {
  std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const auto size = e.is_regular_file() ? e.file_size() : 0;
    out[e.path().string()] = {size, e.last_write_time()};
  }
  return out;
}

/// One step of a source by name: (name, x, y) sorted as the source gives them.
using NamedFrame = std::vector<std::tuple<std::string, double, double>>;

inline NamedFrame named(const TrafficSource& s) {
  NamedFrame f;
  f.reserve(s.vehicles().size());
  for (const auto& v : s.vehicles()) f.emplace_back(s.name(v.id), v.position.x(), v.position.y());
  return f;
}

/// reset(seed) then `steps` steps; the named frames t = 0..steps.
inline std::vector<NamedFrame> run(TrafficSource& s, std::uint64_t seed, int steps) {
  std::vector<NamedFrame> out;
  s.reset(seed);
  out.push_back(named(s));
  for (int k = 0; k < steps; ++k) {
    s.step();
    out.push_back(named(s));
  }
  return out;
}

/// Exact equality, with a readable first difference.
inline ::testing::AssertionResult sameFrames(const std::vector<NamedFrame>& a, const std::vector<NamedFrame>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "frame counts differ: " << a.size() << " vs " << b.size();
  for (std::size_t t = 0; t < a.size(); ++t) {
    if (a[t].size() != b[t].size())
      return ::testing::AssertionFailure() << "t=" << t << ": " << a[t].size() << " vs " << b[t].size() << " vehicles";
    for (std::size_t k = 0; k < a[t].size(); ++k) {
      if (a[t][k] != b[t][k]) {
        const auto& [na, xa, ya] = a[t][k];
        const auto& [nb, xb, yb] = b[t][k];
        return ::testing::AssertionFailure() << "t=" << t << " #" << k << ": " << na << " (" << xa << ", " << ya << ") vs " << nb
                                             << " (" << xb << ", " << yb << ")";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

inline std::size_t vehicleSteps(const std::vector<NamedFrame>& frames) {
  std::size_t n = 0;
  for (const auto& f : frames) n += f.size();
  return n;
}

/// A SumoTrafficConfig on a scenario with logs in `out`.
inline SumoTrafficConfig onScenario(const std::string& sumocfg, const std::string& out, SumoBackend backend = SumoBackend::Embedded) {
  SumoTrafficConfig c;
  c.sumo.sumocfg = sumocfg;
  c.sumo.backend = backend;
  c.sumo.output_dir = out;
  c.sumo.connect_timeout_s = 20.0;
  c.sumo.step_timeout_s = 20.0;
  return c;
}

}  // namespace uabs::traffic::testing
