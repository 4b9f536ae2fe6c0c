// Trace format, replay and the record-once cache (SUMO-free: scripted traffic).

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>
#include <fstream>
#include <limits>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/traffic/scripted_traffic.hpp"
#include "uabs/traffic/trace.hpp"

namespace uabs::traffic {
namespace {

namespace fs = std::filesystem;

std::vector<ScriptedVehicle> pattern(double shift) {
  return {{"car_a", {{0.1, 0.2}, {100.0 / 3.0, 7.0}}, 1.3, 1},
          {"car_b", {{5, 5}, {5, 50 + shift}}, 2.0, 2},
          {"car_c", {{-1e-300, 1e300}, {3, 4}}, 0.7, 0}};
}

/// A source with seed-dependent traffic (for the record-once cache).
class SeededScripted final : public TrafficSource {
 public:
  void reset(std::uint64_t seed) override {
    s_ = std::make_unique<ScriptedTraffic>(pattern(static_cast<double>(seed)));
    ++resets;
  }
  void step() override { s_->step(); }
  int time() const override { return s_->time(); }
  const VehicleFrame& vehicles() const override { return s_->vehicles(); }
  const std::string& name(VehicleId id) const override { return s_->name(id); }
  std::string describe() const override { return "seeded scripted"; }
  int resets = 0;

 private:
  std::unique_ptr<ScriptedTraffic> s_;
};

class Factory final : public LiveFactory {
 public:
  std::unique_ptr<TrafficSource> make() const override {
    ++made;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // recording takes a while
    return std::make_unique<SeededScripted>();
  }
  std::uint64_t sumoSeed(std::uint64_t seed) const override { return fixed ? 5 : seed; }
  bool fixedSeed() const override { return fixed; }
  std::string describe() const override { return "factory"; }
  mutable std::atomic<int> made{0};
  bool fixed = false;
};

struct TempDir {
  TempDir() {
    std::string t = (fs::temp_directory_path() / "uabs-trace-XXXXXX").string();
    path = ::mkdtemp(t.data());
  }
  ~TempDir() { fs::remove_all(path); }
  fs::path path;
};

/// Same names and bit-identical positions at every step. (Ids are each source's own:
/// scripted traffic numbers its pattern, a replay numbers names as they first appear.)
void expectSame(TrafficSource& a, TrafficSource& b, std::uint64_t seed, int steps) {
  a.reset(seed);
  b.reset(seed);
  for (int t = 0;; ++t) {
    ASSERT_EQ(a.vehicles().size(), b.vehicles().size()) << "t=" << t;
    std::vector<std::pair<std::string, Vec2>> fa, fb;
    for (const auto& v : a.vehicles()) fa.emplace_back(a.name(v.id), v.position);
    for (const auto& v : b.vehicles()) fb.emplace_back(b.name(v.id), v.position);
    auto by_name = [](const auto& x, const auto& y) { return x.first < y.first; };
    std::sort(fa.begin(), fa.end(), by_name);
    std::sort(fb.begin(), fb.end(), by_name);
    for (std::size_t k = 0; k < fa.size(); ++k) {
      EXPECT_EQ(fa[k].first, fb[k].first) << "t=" << t;
      EXPECT_EQ(std::memcmp(fa[k].second.data(), fb[k].second.data(), 16), 0) << "t=" << t;
    }
    if (t == steps) break;
    a.step();
    b.step();
  }
}

TEST(Trace, RoundTripIsExact) {
  ScriptedTraffic s(pattern(0));
  Trace t = recordTrace(s, 0, 40, 1234, "key");
  EXPECT_EQ(t.steps(), 40);
  EXPECT_EQ(t.sumo_seed, 1234u);
  EXPECT_EQ(t.names, (std::vector<std::string>{"car_c", "car_a", "car_b"}));  // first appearance
  t.frames[3].push_back({0, Vec2(std::numeric_limits<double>::denorm_min(), -0.0)});
  const std::string bytes = encodeTrace(t);
  const Trace u = decodeTrace(bytes, "mem");
  EXPECT_EQ(encodeTrace(u), bytes);
  ASSERT_EQ(u.frames.size(), t.frames.size());
  EXPECT_TRUE(std::signbit(u.frames[3].back().position.y()));
  EXPECT_EQ(u.key, "key");
  EXPECT_EQ(u.source, "scripted: 3 vehicles");
}

TEST(Trace, FileErrorsNameTheFile) {
  TempDir dir;
  ScriptedTraffic s(pattern(0));
  const Trace t = recordTrace(s, 0, 10);
  const auto file = dir.path / "a.uabstrace";
  writeTrace(file, t);
  EXPECT_EQ(readTrace(file).frames.size(), 11u);
  std::string bytes = readFile(file);

  auto expectError = [&](const std::string& content, const std::string& needle) {
    const auto f = dir.path / "bad.uabstrace";
    writeFileAtomic(f, content);
    try {
      readTrace(f);
      ADD_FAILURE() << "expected an error with " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError("not a trace at all", "bad magic");
  std::string v2 = bytes;
  v2[8] = 2;
  expectError(v2, "version 2 is not supported");
  expectError(bytes.substr(0, bytes.size() - 30), "checksum");
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 1;
  expectError(flipped, "checksum");
  EXPECT_THROW(readTrace(dir.path / "missing.uabstrace"), IoError);
}

TEST(Trace, ReplayEqualsTheRecordedSource) {
  ScriptedTraffic live(pattern(0));
  auto trace = std::make_shared<Trace>(recordTrace(live, 0, 60));
  TraceReplay replay(trace);
  EXPECT_TRUE(replay.deterministic());
  ScriptedTraffic fresh(pattern(0));
  expectSame(fresh, replay, 0, 60);
  EXPECT_THROW(replay.step(), SimulationError);  // past the recorded horizon
}

TEST(Trace, RecordsEachSeedOnceAndReplaysAcrossRuns) {
  TempDir dir;
  auto factory = std::make_shared<Factory>();
  TraceCacheOptions o;
  o.store = std::make_shared<TraceStore>(dir.path);
  o.key = "test";
  o.steps = 30;
  auto cached = makeRecordReplay(factory, o);
  SeededScripted live;
  for (const std::uint64_t seed : {1, 2, 1}) expectSame(live, *cached, seed, 30);
  EXPECT_EQ(factory->made, 2) << "seed 1 was recorded once, then replayed";
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) files += e.path().extension() == ".uabstrace";
  EXPECT_EQ(files, 2u);

  // A later run (a new store on the same folder) finds the files and records nothing.
  auto factory2 = std::make_shared<Factory>();
  o.store = std::make_shared<TraceStore>(dir.path);
  auto again = makeRecordReplay(factory2, o);
  SeededScripted live2;
  expectSame(live2, *again, 2, 30);
  EXPECT_EQ(factory2->made, 0);

  // A file of another task (other key) is refused.
  const auto mine = dir.path / traceFileName("test", 2, 30);
  fs::copy_file(mine, dir.path / traceFileName("other", 2, 30));
  o.key = "other";
  o.store = std::make_shared<TraceStore>(dir.path);
  auto wrong = makeRecordReplay(std::make_shared<Factory>(), o);
  EXPECT_THROW(wrong->reset(2), Error);
}

TEST(Trace, ParallelSourcesShareOneRecordingPerSeed) {
  auto factory = std::make_shared<Factory>();
  TraceCacheOptions o;
  o.store = std::make_shared<TraceStore>();
  o.key = "parallel";
  o.steps = 20;
  std::vector<std::thread> threads;
  std::vector<std::size_t> seen(8, 0);
  for (int k = 0; k < 8; ++k) {
    threads.emplace_back([&, k] {
      auto source = makeRecordReplay(factory, o);  // each (seed, method) pair gets its own source
      for (const std::uint64_t seed : {3, 4, 3}) {
        source->reset(seed);
        for (int t = 0; t < 20; ++t) {
          source->step();
          seen[static_cast<std::size_t>(k)] += source->vehicles().size();
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(factory->made, 2) << "seeds 3 and 4, once each, whatever the threads";
  EXPECT_EQ(o.store->recorded(), 2u);
  for (const auto n : seen) EXPECT_EQ(n, seen.front());
}

TEST(Trace, FixedSeedFactoryRecordsOnce) {
  auto factory = std::make_shared<Factory>();
  factory->fixed = true;
  TraceCacheOptions o;
  o.key = "k";
  o.steps = 5;
  auto cached = makeRecordReplay(factory, o);
  EXPECT_TRUE(cached->deterministic());
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    cached->reset(seed);
    for (int k = 0; k < 5; ++k) cached->step();
  }
  EXPECT_EQ(factory->made, 1);
  EXPECT_NE(cached->describe().find("replay(factory)"), std::string::npos);
}

TEST(Trace, FileNameHashesTheKey) {
  EXPECT_EQ(traceFileName("a", 7, 300), traceFileName("a", 7, 300));
  EXPECT_NE(traceFileName("a", 7, 300), traceFileName("b", 7, 300));
  EXPECT_NE(traceFileName("a", 7, 300).find("-seed7-T300.uabstrace"), std::string::npos);
}

}  // namespace
}  // namespace uabs::traffic
