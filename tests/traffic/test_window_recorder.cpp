// WindowRecorder (window_recorder.hpp): one continuous simulation seen window by window.
// The replay of each window's trace must give the positions the live loop saw in it, by
// name and in the same order, on scripted traffic and on real SUMO (the bundled scenario,
// and Bologna joined when present); the live source is never reset between windows.

#include <gtest/gtest.h>

#include "sumo_test_util.hpp"
#include "uabs/traffic/scripted_traffic.hpp"
#include "uabs/traffic/window_recorder.hpp"

namespace uabs::traffic {
namespace {

using namespace testing;

/// Flies `windows` windows of `steps` steps over `live` (already reset); per window, the
/// named frames the recorder yielded and its trace.
std::vector<std::pair<std::vector<NamedFrame>, Trace>> windows(TrafficSource& live, int windows, int steps,
                                                                std::optional<Area> clip = std::nullopt) {
  std::vector<std::pair<std::vector<NamedFrame>, Trace>> out;
  WindowRecorder recorder(live, clip);
  for (int w = 0; w < windows; ++w) {
    recorder.reset(0);
    std::vector<NamedFrame> frames{named(recorder)};
    for (int t = 0; t < steps; ++t) {
      recorder.step();
      frames.push_back(named(recorder));
    }
    out.emplace_back(std::move(frames), recorder.takeTrace("test", 0));
  }
  return out;
}

void expectReplayEqualsLive(const std::vector<std::pair<std::vector<NamedFrame>, Trace>>& ws) {
  for (std::size_t w = 0; w < ws.size(); ++w) {
    TraceReplay replay(std::make_shared<const Trace>(ws[w].second));
    const auto again = run(replay, 0, ws[w].second.steps());
    EXPECT_TRUE(sameFrames(ws[w].first, again)) << "window " << w;
  }
}

std::vector<ScriptedVehicle> scripted() {
  // Vehicles that enter and leave at different times, some across window boundaries.
  std::vector<ScriptedVehicle> v;
  const char* names[] = {"v0", "v1", "v2", "v3", "v4", "v5"};
  for (int k = 0; k < 6; ++k)
    v.push_back({names[k], {Vec2(0, 10.0 * k), Vec2(100, 10.0 * k)}, 2.0 + k, 1 + 7 * k});
  return v;
}

TEST(WindowRecorder, ConsecutiveWindowsShareTheirBoundaryFrameAndNeverResetTheSource) {
  ScriptedTraffic live(scripted());
  live.reset(0);
  WindowRecorder recorder(live);
  for (int t = 0; t < 10; ++t) recorder.step();
  const NamedFrame last = named(recorder);
  recorder.reset(0);  // a new window: the live source goes on from t = 10
  EXPECT_EQ(live.time(), 10);
  EXPECT_EQ(recorder.time(), 0);
  EXPECT_EQ(named(recorder), last);
  recorder.step();
  EXPECT_EQ(live.time(), 11);
}

TEST(WindowRecorder, ReplayOfEachWindowEqualsWhatTheLiveLoopSawScripted) {
  ScriptedTraffic live(scripted());
  live.reset(0);
  const auto ws = windows(live, 4, 15);
  expectReplayEqualsLive(ws);
  // Window-own ids: 0..n-1 in order of first appearance within the window.
  for (const auto& [frames, trace] : ws)
    for (const auto& f : trace.frames)
      for (const auto& v : f) EXPECT_LT(v.id, trace.names.size());
}

TEST(WindowRecorder, ClipKeepsOnlyTheVehiclesInsideTheArea) {
  ScriptedTraffic live(scripted());
  live.reset(0);
  const Area area{20, -1, 60, 100};
  for (const auto& [frames, trace] : windows(live, 3, 20, area))
    for (const auto& f : frames)
      for (const auto& [name, x, y] : f) EXPECT_TRUE(area.contains(Vec2(x, y))) << name;
}

/// 3 windows of 60 steps over a live SUMO source on `sumocfg`, clipped to `area` (null: the
/// net): each replays as seen, at least `min_steps` vehicle-steps in window `w_check`, and
/// the source ran on without a reload.
void replayEqualsLiveOn(const std::string& sumocfg, double rate, double warmup_s, std::optional<Area> area,
                        std::size_t w_check, std::size_t min_steps) {
  TempDir out;
  auto c = onScenario(sumocfg, out.str());
  c.penetration_rate = rate;
  c.sumo.warmup_s = warmup_s;
  SumoTraffic live(c);
  live.reset(0);
  const auto ws = windows(live, 3, 60, area ? *area : live.area());
  EXPECT_GT(vehicleSteps(ws[w_check].first), min_steps);
  expectReplayEqualsLive(ws);
  EXPECT_EQ(live.time(), 180);  // 3 x 60 steps after the warm-up
  EXPECT_EQ(live.reloads(), 0);
}

TEST(WindowRecorder, ReplayEqualsLiveOnTheBundledScenario) {
  replayEqualsLiveOn(defaultScenario(), 0.5, 120, std::nullopt, 2, 100);
}

TEST(WindowRecorder, ReplayEqualsLiveOnBolognaJoined) {
  UABS_REQUIRE_BOLOGNA();
  // The paper's 1500 m x 900 m in the middle of the joined net.
  replayEqualsLiveOn(bolognaJoined(), 0.2, 300, Area{332.0, 508.0, 1832.0, 1408.0}, 0, 500);
}

}  // namespace
}  // namespace uabs::traffic
