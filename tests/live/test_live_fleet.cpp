// The live loop with a fleet (fleet.size = U > 1) on scripted traffic: every window line
// carries every UABS, the fleet's totals are the sums of its columns, separation holds,
// each UABS flies on from where it ended, the learners' replay is the traffic that
// happened, a restarted fleet flies on as if it had not stopped, `uabs inspect` shows every
// UABS, and the step log shows every UABS. What Live.Fleet checks through SUMO.

#include <gtest/gtest.h>

#include <cmath>

#include "live_loop_support.hpp"
#include "support/fleet_steps.hpp"
#include "uabs/core/error.hpp"
#include "uabs/service/inspect.hpp"

namespace uabs::live {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using traffic::ScriptedLiveConfig;

/// The toy preset with a fleet of `U` UABS at least 8 m apart, T = 60, N = 2, plus `extra`.
LiveOptions fleetOptions(const fs::path& state, int U, std::vector<std::string> extra = {}) {
  std::vector<std::string> o{"live.window_steps=60", "live.min_window_steps=30", "live.episodes=2",
                             "live.warmup_s=0",      "live.area_size=null",      "live.synchronous=true",
                             "comps.meta_iterations=20", "fleet.size=" + std::to_string(U), "fleet.min_separation=8"};
  o.insert(o.end(), extra.begin(), extra.end());
  ScriptedLiveConfig c;
  c.area = support::kToyArea;
  c.seed = 99;
  c.vehicles = traffic::scriptedCrowd("gue", 12, support::kToyArea, 0, 100000);
  return support::scriptedOptions(state, std::move(o), 5, c);
}

std::vector<json> lines(const fs::path& state, const std::string& file) { return support::liveLines(state, file); }

double distance(const json& a, const json& b) {
  return std::hypot(a[0].get<double>() - b[0].get<double>(), a[1].get<double>() - b[1].get<double>());
}

TEST(LiveFleet, EveryWindowCarriesEveryUabsAndItsTotalsAreTheSums) {
  const auto state = test::freshDir("live_fleet_windows");
  LiveOptions o = fleetOptions(state, 3);
  o.windows = 3;
  const LiveResult r = runLive(o);
  EXPECT_EQ(r.end, "windows");
  EXPECT_EQ(r.learned_total, 3);
  const auto windows = lines(state, "windows.jsonl");
  const auto tasks = lines(state, "tasks.jsonl");
  ASSERT_EQ(windows.size(), 3u);
  ASSERT_EQ(tasks.size(), 3u);
  for (std::size_t w = 0; w < 3; ++w) {
    const json& line = windows[w];
    ASSERT_EQ(line["fleet_size"], 3);
    ASSERT_EQ(line["uabs"].size(), 3u);
    double packets = 0.0, served = 0.0;
    for (const auto& u : line["uabs"]) {
      packets += u["packets"].get<double>();
      served += u["served"].get<double>();
      EXPECT_LE(u["served"].get<double>(), u["coverage"].get<double>() + 1e-9);  // served users are covered
    }
    EXPECT_DOUBLE_EQ(line["packets"].get<double>(), packets);
    EXPECT_NEAR(line["served"].get<double>(), served, 2e-3);  // rounded columns
    EXPECT_EQ(line["start"], line["uabs"][0]["start"]);
    EXPECT_EQ(line["end_position"], line["uabs"][0]["end_position"]);
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b) {
        EXPECT_GE(distance(line["uabs"][a]["start"], line["uabs"][b]["start"]), 8.0 - 1e-9);
        EXPECT_GE(distance(line["uabs"][a]["end_position"], line["uabs"][b]["end_position"]), 8.0 - 1e-9);
      }
    if (w > 0) {
      for (int u = 0; u < 3; ++u) EXPECT_EQ(line["uabs"][u]["start"], windows[w - 1]["uabs"][u]["end_position"]);  // no UABS jumps
    }
    const json& task = tasks[w];
    EXPECT_EQ(task["live_packets"], line["packets"]);
    const json& deployed = task["methods"]["comps"];
    EXPECT_EQ(deployed["packets"], line["packets"]);  // the replay is the traffic that happened
    for (int u = 0; u < 3; ++u) EXPECT_EQ(deployed["uabs"][u], line["uabs"][u]["packets"]);
    for (const char* m : {"transfer", "conventional", "comps"}) EXPECT_TRUE(task["methods"][m].contains("learned")) << m;
    for (const char* m : {"greedy", "hover", "random", "centroid"}) {
      EXPECT_FALSE(task["methods"][m].contains("learned")) << m;
      EXPECT_EQ(task["methods"][m]["uabs"].size(), 3u) << m;
    }
  }
  // Independent learners: one initialisation per UABS in the checkpoint.
  const fs::path method = state / "checkpoints" / "000003" / "method";
  for (int u = 0; u < 3; ++u) {
    EXPECT_TRUE(fs::exists(method / "comps" / ("theta0_" + std::to_string(u) + ".vec"))) << u;
    EXPECT_TRUE(fs::exists(method / "comps" / ("flying_" + std::to_string(u) + ".vec"))) << u;
    EXPECT_FALSE(fs::is_empty(state / "store" / ("uabs_" + std::to_string(u)))) << u;
  }
}

TEST(LiveFleet, APooledFleetSharesOneInitialisationAndOneStore) {
  const auto state = test::freshDir("live_fleet_pooled");
  LiveOptions o = fleetOptions(state, 2, {"fleet.learning=pooled", "live.shadows=[\"hover\"]"});
  o.windows = 2;
  ASSERT_EQ(runLive(o).learned_total, 2);
  const fs::path method = state / "checkpoints" / "000002" / "method" / "comps";
  EXPECT_TRUE(fs::exists(method / "theta0_0.vec"));
  EXPECT_FALSE(fs::exists(method / "theta0_1.vec"));
  EXPECT_FALSE(fs::is_empty(state / "store" / "fleet"));
  EXPECT_FALSE(fs::exists(state / "store" / "uabs_0"));
}

TEST(LiveFleet, ARestartedFleetFliesOnAsIfItHadNotStopped) {
  const std::vector<std::string> methods{"live.deployed=transfer", "live.shadows=[\"greedy\", \"hover\"]"};
  const auto whole = test::freshDir("live_fleet_whole");
  LiveOptions o = fleetOptions(whole, 3, methods);
  o.windows = 4;
  runLive(o);
  const auto parts = test::freshDir("live_fleet_parts");
  for (int run = 0; run < 2; ++run) {
    LiveOptions p = fleetOptions(parts, 3, methods);
    p.windows = 2;
    runLive(p);
  }
  const auto a = lines(whole, "windows.jsonl");
  const auto b = lines(parts, "windows.jsonl");
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  for (std::size_t w = 0; w < 4; ++w) {
    EXPECT_EQ(a[w]["sim_begin_s"], b[w]["sim_begin_s"]) << w;
    EXPECT_EQ(a[w]["packets"], b[w]["packets"]) << w;
    for (int u = 0; u < 3; ++u) {
      EXPECT_EQ(a[w]["uabs"][u]["start"], b[w]["uabs"][u]["start"]) << w << " " << u;
      EXPECT_EQ(a[w]["uabs"][u]["packets"], b[w]["uabs"][u]["packets"]) << w << " " << u;
    }
  }
  EXPECT_EQ(support::checkpointTasks(parts), 4);
}

TEST(LiveFleet, InspectShowsEveryUabsAndOneUabsNoFleet) {
  const auto state = test::freshDir("live_fleet_inspect");
  LiveOptions o = fleetOptions(state, 2, {"live.shadows=[\"hover\"]"});
  o.windows = 2;
  ASSERT_EQ(runLive(o).learned_total, 2);
  const auto windows = lines(state, "windows.jsonl");
  ASSERT_EQ(windows.size(), 2u);
  const auto d = service::inspect(state);
  const json& l = d.summary["live"];
  EXPECT_EQ(l["deployed"], "comps");
  EXPECT_EQ(l["windows"], 2);
  EXPECT_EQ(l["learned"], 2);
  EXPECT_EQ(l["last_packets"], windows.back()["packets"]);
  EXPECT_EQ(l["end_position"], windows.back()["end_position"]);
  EXPECT_EQ(d.summary["checkpoint"]["tasks_done"], 2);
  const json& f = d.summary["fleet"];
  EXPECT_EQ(f["size"], 2);
  EXPECT_EQ(f["learning"], "independent");
  ASSERT_EQ(f["uabs"].size(), 2u);
  for (std::size_t u = 0; u < 2; ++u) {
    double packets = 0.0, served = 0.0;
    for (const auto& w : windows) {
      packets += w["uabs"][u]["packets"].get<double>() / 2.0;
      served += w["uabs"][u]["served"].get<double>() / 2.0;
    }
    EXPECT_NEAR(f["uabs"][u]["mean_packets"].get<double>(), packets, 1e-3) << u;
    EXPECT_NEAR(f["uabs"][u]["served"].get<double>(), served, 1e-3) << u;
    EXPECT_EQ(f["uabs"][u]["last_packets"], windows.back()["uabs"][u]["packets"]) << u;
    EXPECT_EQ(f["uabs"][u]["end_position"], windows.back()["uabs"][u]["end_position"]) << u;
  }
  EXPECT_NE(f["uabs"][0]["end_position"], f["uabs"][1]["end_position"]);
  const std::string text = service::formatSummary(d);
  EXPECT_NE(text.find("windows: 2 flown, 2 learned"), std::string::npos) << text;
  EXPECT_NE(text.find("fleet: 2 UABS (independent)"), std::string::npos) << text;
  EXPECT_NE(text.find("last end position"), std::string::npos) << text;

  const auto one = test::freshDir("live_one_inspect");
  LiveOptions p = fleetOptions(one, 1, {"live.shadows=[\"hover\"]"});
  p.windows = 1;
  ASSERT_EQ(runLive(p).learned_total, 1);
  const auto d1 = service::inspect(one);
  EXPECT_EQ(d1.summary["live"]["windows"], 1);
  EXPECT_FALSE(d1.summary.contains("fleet"));
  EXPECT_EQ(service::formatSummary(d1).find("fleet"), std::string::npos) << service::formatSummary(d1);
}

TEST(LiveFleet, TheStepLogShowsEveryUabsOfEveryLiveStep) {
  const auto state = test::freshDir("live_fleet_steps");
  LiveOptions o = fleetOptions(state, 2, {"log.steps=true", "task.c_max=3"});
  o.windows = 2;
  ASSERT_EQ(runLive(o).learned_total, 2);
  const auto windows = lines(state, "windows.jsonl");
  const auto steps = lines(state, "steps.jsonl");
  ASSERT_EQ(windows.size(), 2u);
  std::size_t k = 0;
  for (const auto& w : windows) {
    double packets = 0.0;
    for (int t = 1; t <= w["steps"].get<int>(); ++t, ++k) {
      ASSERT_LT(k, steps.size());
      EXPECT_EQ(steps[k]["task"], w["window"]) << "a live step line names its window";
      EXPECT_EQ(steps[k]["t"], t);
      test::expectFleetStepLine(steps[k], 2, 3, 8.0);
      packets += steps[k]["reward"].get<double>();
    }
    EXPECT_EQ(packets, w["packets"].get<double>()) << "the live steps' rewards sum to the window's packets";
  }
  EXPECT_EQ(k, steps.size()) << "one line per live step, none for the learners' episodes";
}

}  // namespace
}  // namespace uabs::live
