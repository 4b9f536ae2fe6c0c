// The live loop (src/live/live.cpp) on scripted traffic, without SUMO: how windows are cut
// (length, abrupt, the simulation's end, a reload, a failure), a resumed stream, and a
// learner slower than the loop (docs/live.md). What tests/live/*.py check through SUMO.

#include <gtest/gtest.h>

#include <sstream>

#include "live_loop_support.hpp"

namespace uabs::live {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using traffic::ScriptedLiveConfig;

using support::checkpointTasks;
const Area& kArea = support::kToyArea;

/// The toy preset, T = 60, N = 2, no warm-up, synchronous, plus `extra`.
LiveOptions options(const fs::path& state, const ScriptedLiveConfig& traffic, std::vector<std::string> extra = {}) {
  std::vector<std::string> o{"live.window_steps=60", "live.min_window_steps=30", "live.episodes=2", "live.warmup_s=0",
                             "live.area_size=null",  "live.synchronous=true",    "comps.meta_iterations=20"};
  o.insert(o.end(), extra.begin(), extra.end());
  return support::scriptedOptions(state, std::move(o), 7, traffic);
}

/// `count` ground users on the road from pattern step `from` to `to`.
ScriptedLiveConfig crowd(int count, int from = 0, int to = 100000) {
  ScriptedLiveConfig c;
  c.area = kArea;
  c.seed = 1234;
  c.vehicles = traffic::scriptedCrowd("gue", count, kArea, from, to);
  return c;
}

std::vector<json> lines(const fs::path& state, const std::string& file) { return support::liveLines(state, file); }

std::vector<int> field(const std::vector<json>& lines, const std::string& key) {
  std::vector<int> out;
  for (const auto& l : lines) out.push_back(l.at(key).get<int>());
  return out;
}


TEST(LiveLoop, WindowsOfTStepsFollowEachOtherAndReplayExactly) {
  const auto state = test::freshDir("live_length");
  LiveOptions o = options(state, crowd(8));
  o.windows = 3;
  std::ostringstream progress;
  o.progress = &progress;
  const LiveResult r = runLive(o);
  EXPECT_NE(progress.str().find("live: window 2 (60 steps, length, sim 180 s)"), std::string::npos) << progress.str();
  EXPECT_EQ(r.end, "windows");
  EXPECT_EQ(r.windows_flown, 3);
  EXPECT_EQ(r.learned_total, 3);
  const auto windows = lines(state, "windows.jsonl");
  const auto tasks = lines(state, "tasks.jsonl");
  ASSERT_EQ(windows.size(), 3u);
  ASSERT_EQ(tasks.size(), 3u);
  for (int w = 0; w < 3; ++w) {
    const auto& line = windows[static_cast<std::size_t>(w)];
    EXPECT_EQ(line["window"], w);
    EXPECT_EQ(line["steps"], 60);
    EXPECT_EQ(line["cut"], "length");
    EXPECT_DOUBLE_EQ(line["sim_begin_s"].get<double>(), 60.0 * w);  // 1 s steps from 0 s
    EXPECT_DOUBLE_EQ(line["sim_end_s"].get<double>(), 60.0 * (w + 1));
    EXPECT_DOUBLE_EQ(line["elapsed_end_s"].get<double>(), 60.0 * (w + 1));
    EXPECT_EQ(line["ground_users"], json({{"mean", 8.0}, {"min", 8}, {"max", 8}}));
    EXPECT_EQ(line["policy"]["version"], w);  // synchronous: handed over after each window
    EXPECT_EQ(line["sumo"]["seed"], 1234);
    const auto& task = tasks[static_cast<std::size_t>(w)];
    EXPECT_EQ(task["window"], w);
    EXPECT_EQ(task["live_packets"], line["packets"]);
    EXPECT_EQ(task["methods"]["comps"]["packets"], line["packets"]);  // the replay is the traffic that happened
    EXPECT_EQ(task["checkpoint"], w + 1);
  }
  EXPECT_EQ(windows[1]["start"], windows[0]["end_position"]);  // the UABS does not jump
  EXPECT_TRUE(fs::is_empty(state / "windows"));                 // learned windows' traces are deleted
  const auto run = lines(state, "run.jsonl");
  ASSERT_EQ(run.size(), 2u);
  EXPECT_EQ(run[0]["sumo"]["describe"], "scripted live: 8 vehicles");
  EXPECT_EQ(run[0]["area"], json({{"x_min", -20.0}, {"y_min", 0.0}, {"x_max", 20.0}, {"y_max", 40.0}}));
  EXPECT_EQ(run[1]["cause"], "windows");
  EXPECT_DOUBLE_EQ(run[1]["simulated_s"].get<double>(), 180.0);
}

/// Window 0's steps when 15 ground users join 5 at pattern step 80 (the users after step k
/// are 5 for k < 80, 20 from k = 80 on). The test needs 60 steps (twice its recent span of
/// 30); the mean of the last 30 steps first exceeds twice the earlier mean (5) at k = 90:
/// (19 x 5 + 11 x 20) / 30 = 10.5 > 10 (k = 89: exactly 10, not above).
int abruptWindowSteps(int min_window_steps) {
  const auto state = test::freshDir("live_abrupt_" + std::to_string(min_window_steps));
  ScriptedLiveConfig c = crowd(5);
  for (auto& v : traffic::scriptedCrowd("late", 15, kArea, 80, 100000)) c.vehicles.push_back(v);
  LiveOptions o = options(state, c, {"live.window_steps=200", "live.min_window_steps=" + std::to_string(min_window_steps)});
  o.windows = 2;
  runLive(o);
  const auto windows = lines(state, "windows.jsonl");
  EXPECT_EQ(windows.at(0)["cut"], "abrupt");
  EXPECT_EQ(windows.at(1)["cut"], "length");  // 20 users throughout: no change
  EXPECT_EQ(windows.at(1)["steps"], 200);
  return windows.at(0)["steps"].get<int>();
}

TEST(LiveLoop, ASustainedJumpOfTheGroundUsersCutsTheWindowNotBeforeMinWindowSteps) {
  EXPECT_EQ(abruptWindowSteps(60), 90);
  EXPECT_EQ(abruptWindowSteps(100), 100);  // abrupt since step 90; cut at the earliest allowed step
}

TEST(LiveLoop, AnEmptySimulationFillingUpIsNoAbruptChangeButALaterJumpIs) {
  // Joined at t = 0: no user at first, 5 from step 10, 20 from step 80 (abruptWindowSteps'
  // jump, after an empty start); then 40 more from step 300, in window 1 (after step
  // 200 + j: 20 users for j < 100, 60 from j = 100; the mean of the last 30 first exceeds
  // 2 x 20 at j = 115: (14 x 20 + 16 x 60) / 30 = 41.3; at 114 it is 40, not above).
  const auto state = test::freshDir("live_filling");
  ScriptedLiveConfig c = crowd(5, 10);
  for (auto& v : traffic::scriptedCrowd("late", 15, kArea, 80, 100000)) c.vehicles.push_back(v);
  for (auto& v : traffic::scriptedCrowd("later", 40, kArea, 300, 100000)) c.vehicles.push_back(v);
  LiveOptions o = options(state, c, {"live.window_steps=200", "live.min_window_steps=60"});
  o.windows = 2;
  runLive(o);
  const auto windows = lines(state, "windows.jsonl");
  ASSERT_EQ(windows.size(), 2u);
  EXPECT_EQ(windows[0]["ground_users"]["min"], 0);
  EXPECT_EQ(windows[0]["cut"], "length");
  EXPECT_EQ(windows[0]["steps"], 200);
  EXPECT_EQ(windows[1]["cut"], "abrupt");
  EXPECT_EQ(windows[1]["steps"], 115);
}

TEST(LiveLoop, TheSimulationsEndTimeEndsTheLastWindow) {
  const auto state = test::freshDir("live_end_time");
  ScriptedLiveConfig c = crowd(6);
  c.end_s = 130.0;
  const LiveResult r = runLive(options(state, c));
  EXPECT_EQ(r.end, "simulation_end");
  const auto windows = lines(state, "windows.jsonl");
  ASSERT_EQ(windows.size(), 3u);
  EXPECT_EQ(windows[2]["cut"], "end");
  EXPECT_EQ(windows[2]["steps"], 10);  // 120 s -> 130 s
  EXPECT_EQ(windows[2]["task"], "too_short");
  EXPECT_EQ(field(lines(state, "tasks.jsonl"), "window"), (std::vector<int>{0, 1}));
  EXPECT_EQ(lines(state, "run.jsonl").back()["message"], "SUMO's end time");
}

TEST(LiveLoop, NoVehicleLeftEndsTheRun) {
  const auto state = test::freshDir("live_no_vehicles");
  const LiveResult r = runLive(options(state, crowd(6, 0, 75)));  // gone after pattern step 75
  EXPECT_EQ(r.end, "simulation_end");
  const auto windows = lines(state, "windows.jsonl");
  ASSERT_EQ(windows.size(), 2u);
  EXPECT_EQ(windows[1]["cut"], "end");
  EXPECT_EQ(windows[1]["steps"], 16);  // steps 61..76
  EXPECT_EQ(windows[1]["ground_users"]["min"], 0);
  EXPECT_EQ(lines(state, "run.jsonl").back()["message"], "no vehicle is left or expected");
}

TEST(LiveLoop, AReloadCutsTheWindowAndTheStreamGoesOn) {
  const auto state = test::freshDir("live_reload");
  ScriptedLiveConfig c = crowd(6);
  c.reload_at = 50;
  LiveOptions o = options(state, c);
  o.windows = 2;
  EXPECT_EQ(runLive(o).end, "windows");
  const auto windows = lines(state, "windows.jsonl");
  ASSERT_EQ(windows.size(), 2u);
  EXPECT_EQ(windows[0]["cut"], "reloaded");
  EXPECT_EQ(windows[0]["steps"], 50);
  EXPECT_DOUBLE_EQ(windows[0]["sim_end_s"].get<double>(), 0.0);  // the clock went back
  EXPECT_EQ(windows[1]["cut"], "length");
  EXPECT_DOUBLE_EQ(windows[1]["sim_begin_s"].get<double>(), 0.0);
  const auto tasks = lines(state, "tasks.jsonl");
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(tasks[0]["methods"]["comps"]["packets"], windows[0]["packets"]);
}

TEST(LiveLoop, AFailingSimulationEndsTheRunAfterTheLearnerDrains) {
  for (const bool connect : {false, true}) {
    const auto state = test::freshDir(connect ? "live_server_closed" : "live_failed");
    ScriptedLiveConfig c = crowd(6);
    c.fail_at = 70;
    LiveOptions o = options(state, c, {"live.synchronous=false"});
    if (connect) {
      o.sumocfg.clear();
      o.connect = "localhost:1";  // named in the logs; the scripted source is what runs
    }
    const std::string cause = "sumo_failed";  // SUMO's error, also on a joined server (a closed connection: server_closed)
    EXPECT_EQ(runLive(o).end, cause);
    const auto windows = lines(state, "windows.jsonl");
    ASSERT_EQ(windows.size(), 2u);
    EXPECT_EQ(windows[1]["cut"], cause);
    EXPECT_EQ(windows[1]["steps"], 9);  // steps 61..69; step 70 failed
    const auto end = lines(state, "run.jsonl").back();
    EXPECT_EQ(end["cause"], cause);
    EXPECT_EQ(end["message"], "scripted live traffic: the simulation failed at step 70");
    EXPECT_EQ(field(lines(state, "tasks.jsonl"), "window"), (std::vector<int>{0}));  // drained: window 0 learned
    EXPECT_EQ(checkpointTasks(state), 1);
  }
}

}  // namespace
}  // namespace uabs::live
