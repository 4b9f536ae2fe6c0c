// `uabs serve` with a fleet (fleet.size = U > 1), in process on the toy preset: every task
// line carries every UABS and the fleet's totals are their sums, the UABS start apart,
// the checkpoint holds each UABS's initialisation and store, a restarted service goes on
// as if it had not stopped, a pooled fleet keeps one store, what a fleet cannot do is
// refused, and `uabs inspect` shows every UABS.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "support/fleet_steps.hpp"
#include "support/test_util.hpp"
#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/learn/fleet_method.hpp"
#include "uabs/service/checkpoint.hpp"
#include "uabs/service/inspect.hpp"
#include "uabs/service/journal.hpp"
#include "uabs/service/serve.hpp"

namespace fs = std::filesystem;
using namespace uabs;
using namespace uabs::service;
using nlohmann::json;

namespace {

/// The toy preset (T = 60) with a fleet of 2 at least 10 m apart, N = 4, K generator tasks.
ServeOptions fleetBatch(const fs::path& state, const std::string& method, int tasks,
                        std::vector<std::string> extra = {}) {
  ServeOptions o;
  o.state = state;
  o.config_source = "toy";
  o.overrides = {"comps.meta_iterations=2", "fleet.size=2", "fleet.min_separation=10"};
  o.overrides.insert(o.overrides.end(), extra.begin(), extra.end());
  o.method = method;
  o.episodes = 4;
  o.generate = tasks;
  o.settle_s = 0;
  o.exit_when_idle = true;
  return o;
}

double distance(const json& a, const json& b) {
  return std::hypot(a[0].get<double>() - b[0].get<double>(), a[1].get<double>() - b[1].get<double>());
}

std::vector<json> taskLines(const fs::path& state) { return test::readJsonl(state / "logs" / "tasks.jsonl"); }

fs::path methodFolder(const fs::path& state) { return currentCheckpoint(state)->folder / "method"; }

}  // namespace

TEST(ServeFleet, EveryTaskLineCarriesEveryUabsAndTheCheckpointEachUabssState) {
  const auto state = test::freshDir("serve_fleet");
  const ServeResult r = runService(fleetBatch(state, "comps", 3));
  EXPECT_EQ(r.done, 3);
  const auto lines = taskLines(state);
  ASSERT_EQ(lines.size(), 3u);
  const auto journal = replayJournal(state / "journal.jsonl");
  bool second_uabs_collected = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const json& t = lines[i];
    ASSERT_EQ(t["uabs"].size(), 2u) << t.dump();
    ASSERT_EQ(t["packets"].size(), 4u);
    for (std::size_t n = 0; n < 4; ++n) {
      double sum = 0.0;
      for (const auto& u : t["uabs"]) sum += u["packets"][n].get<double>();
      EXPECT_DOUBLE_EQ(t["packets"][n].get<double>(), sum) << "task " << i << " episode " << n;
    }
    second_uabs_collected |= t["uabs"][1]["mean_packets"].get<double>() > 0.0;
    // Serve's own keys, of the fleet's totals; uabs_start is UABS 0's.
    EXPECT_EQ(t["seq"], static_cast<int>(i));
    EXPECT_EQ(t["source"], "generator");
    EXPECT_EQ(t["first_episode_packets"], t["packets"][0]);
    EXPECT_EQ(t["uabs_start"], t["uabs"][0]["start"]);
    for (const char* key : {"G", "episodes_to_90pct", "wall_seconds", "bytes_exchanged", "meta_update"})
      EXPECT_TRUE(t.contains(key)) << key;
    EXPECT_EQ(t["meta_update"].size(), 2u);  // independent: one meta-update per UABS
    // The UABS start apart, UABS 1 where placeFleet drew it for this task.
    EXPECT_NE(t["uabs"][0]["start"], t["uabs"][1]["start"]);
    EXPECT_GE(distance(t["uabs"][0]["start"], t["uabs"][1]["start"]), 10.0 - 1e-9) << t["uabs"].dump();
    EXPECT_NEAR(t["uabs"][1]["start"][0].get<double>(), t["description"]["fleet_starts"][0][0].get<double>(), 1e-3);
    // The journal's result is the fleet's mean.
    EXPECT_EQ(journal.at(static_cast<int>(i)).status, TaskStatus::Done);
  }
  EXPECT_TRUE(second_uabs_collected) << "UABS 1 served nobody: the sums test nothing";
  for (const auto& e : test::readJsonl(state / "logs" / "episodes.jsonl")) EXPECT_EQ(e["uabs"].size(), 2u);
  for (const auto& j : test::readJsonl(state / "journal.jsonl")) {
    if (j.value("event", "") != "done") continue;
    EXPECT_EQ(j["result"]["mean_packets"], lines[static_cast<std::size_t>(j["seq"].get<int>())]["mean_packets"]) << j;
  }

  // Independent: one initialisation and one store per UABS.
  const auto ckpt = currentCheckpoint(state);
  ASSERT_TRUE(ckpt);
  EXPECT_EQ(ckpt->tasks_done, 3);
  EXPECT_EQ(ckpt->store_files, 6);
  const fs::path method = methodFolder(state);
  ASSERT_TRUE(fs::exists(method / "theta0_0.vec"));
  ASSERT_TRUE(fs::exists(method / "theta0_1.vec"));
  EXPECT_NE(readVectorFile(method / "theta0_0.vec"), readVectorFile(method / "theta0_1.vec"));
  EXPECT_EQ(*checkpointInitialisation(*ckpt), readVectorFile(method / "theta0_0.vec"));
  for (const char* store : {"uabs_0", "uabs_1"}) {
    EXPECT_TRUE(fs::exists(ckpt->folder / "store" / store / "task_000002.exp")) << store;
    EXPECT_TRUE(fs::exists(state / "store" / store / "task_000002.exp")) << store;
  }
  EXPECT_NO_THROW(verifyCheckpoint(*ckpt));
  const auto loaded = loadServiceMethod(state);
  const auto* fleet = dynamic_cast<const learn::FleetMethod*>(loaded.get());
  ASSERT_NE(fleet, nullptr);
  EXPECT_EQ(fleet->fleet().fleetSize(), 2);
  EXPECT_EQ(fleet->fleet().nextInitialisation(1), readVectorFile(method / "theta0_1.vec"));

  // uabs inspect: the fleet and every UABS's packets, coverage and start.
  const auto d = inspect(state);
  ASSERT_TRUE(d.summary.contains("fleet")) << d.summary.dump();
  const json& f = d.summary["fleet"];
  EXPECT_EQ(f["size"], 2);
  EXPECT_EQ(f["learning"], "independent");
  ASSERT_EQ(f["uabs"].size(), 2u);
  for (std::size_t u = 0; u < 2; ++u) {
    double mean = 0.0, coverage = 0.0;
    for (const auto& t : lines) {
      mean += t["uabs"][u]["mean_packets"].get<double>() / 3.0;
      for (const auto& c : t["uabs"][u]["coverage"]) coverage += c.get<double>() / 12.0;
    }
    EXPECT_NEAR(f["uabs"][u]["mean_packets"].get<double>(), mean, 1e-3) << u;
    EXPECT_NEAR(f["uabs"][u]["coverage"].get<double>(), coverage, 1e-3) << u;
    EXPECT_EQ(f["uabs"][u]["last_packets"], lines.back()["uabs"][u]["mean_packets"]) << u;
    EXPECT_EQ(f["uabs"][u]["start"], lines.back()["uabs"][u]["start"]) << u;
    EXPECT_LE(f["uabs"][u]["served"].get<double>(), f["uabs"][u]["coverage"].get<double>() + 1e-9) << u;
  }
  const std::string text = formatSummary(d);
  EXPECT_NE(text.find("fleet: 2 UABS (independent)"), std::string::npos) << text;
  EXPECT_NE(text.find("start in the last task"), std::string::npos) << text;
}

TEST(ServeFleet, ARestartAfterTwoTasksGoesOnAsIfItHadNotStopped) {
  // CoMPS's meta-optimizer starts afresh at every task's meta-update (for one UABS too),
  // so every learner's state between tasks is in the checkpoint: all three must restart exactly.
  for (const std::string method : {"comps", "transfer", "conventional"}) {
    const auto whole = test::freshDir("serve_fleet_whole_" + method);
    ASSERT_EQ(runService(fleetBatch(whole, method, 3)).done, 3);
    const auto parts = test::freshDir("serve_fleet_parts_" + method);
    auto first = fleetBatch(parts, method, 3);
    first.max_tasks = 2;
    ASSERT_EQ(runService(first).done, 2);
    ASSERT_EQ(runService(fleetBatch(parts, method, 3)).done, 1);
    const auto a = taskLines(whole), b = taskLines(parts);
    ASSERT_EQ(a.size(), 3u);
    ASSERT_EQ(b.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(a[i]["packets"], b[i]["packets"]) << method << " task " << i;
      for (std::size_t u = 0; u < 2; ++u) EXPECT_EQ(a[i]["uabs"][u], b[i]["uabs"][u]) << method << " task " << i;
    }
    for (const char* file : {"theta0_0.vec", "theta0_1.vec", "adapted_1.vec"}) {
      const fs::path x = methodFolder(whole) / file, y = methodFolder(parts) / file;
      ASSERT_EQ(fs::exists(x), fs::exists(y)) << method << " " << file;
      if (fs::exists(x)) {
        EXPECT_EQ(readVectorFile(x), readVectorFile(y)) << method << " " << file;
      }
    }
  }
}

TEST(ServeFleet, APooledFleetKeepsOneStoreAndOneInitialisation) {
  const auto state = test::freshDir("serve_fleet_pooled");
  ASSERT_EQ(runService(fleetBatch(state, "comps", 2, {"fleet.learning=pooled"})).done, 2);
  const auto ckpt = currentCheckpoint(state);
  EXPECT_EQ(ckpt->store_files, 4);  // task i's UABS u under key i U + u
  EXPECT_TRUE(fs::exists(state / "store" / "fleet" / "task_000003.exp"));
  EXPECT_FALSE(fs::exists(state / "store" / "uabs_0"));
  EXPECT_TRUE(fs::exists(methodFolder(state) / "theta0_0.vec"));
  EXPECT_FALSE(fs::exists(methodFolder(state) / "theta0_1.vec"));
  for (const auto& t : taskLines(state)) EXPECT_EQ(t["meta_update"].size(), 1u);
  EXPECT_EQ(inspect(state).summary["fleet"]["learning"], "pooled");
}

TEST(ServeFleet, ASpoolTaskFileGetsItsFleetToo) {
  const auto state = test::freshDir("serve_fleet_spool");
  fs::create_directories(state / "spool");
  test::dropFile(state / "spool", "crowd.json", test::scriptedTask("crowd", 6));
  ASSERT_EQ(runService(fleetBatch(state, "transfer", 0)).done, 1);
  const auto lines = taskLines(state);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]["source"], "spool");
  EXPECT_EQ(lines[0]["task_id"], "crowd");
  ASSERT_EQ(lines[0]["uabs"].size(), 2u);
  EXPECT_GE(distance(lines[0]["uabs"][0]["start"], lines[0]["uabs"][1]["start"]), 10.0 - 1e-9);
}

TEST(ServeFleet, TheStepLogShowsEveryUabsOfEveryEpisode) {
  const auto state = test::freshDir("serve_fleet_steps");
  auto o = fleetBatch(state, "comps", 1, {"task.c_max=2"});
  o.log_steps = true;
  EXPECT_EQ(runService(o).done, 1);
  const auto steps = test::readJsonl(state / "logs" / "steps.jsonl");
  const auto task = taskLines(state).at(0);
  const auto config = json::parse(std::ifstream(state / "service.json"))["config"];
  const int T = config["task"]["horizon_steps"];
  ASSERT_EQ(steps.size(), 4u * static_cast<std::size_t>(T)) << "N = 4 episodes of T steps";
  for (std::size_t k = 0; k < steps.size(); ++k) {
    test::expectFleetStepLine(steps[k], 2, 2, 10.0);
    EXPECT_EQ(steps[k]["episode"], static_cast<int>(k) / T);
  }
  double packets = 0.0;  // episode 0's, from its steps
  for (int t = 0; t < T; ++t) packets += steps[static_cast<std::size_t>(t)]["reward"].get<double>();
  EXPECT_EQ(packets, task["packets"][0].get<double>());
}

TEST(ServeFleet, AReferenceMethodIsRefused) {
  const auto state = test::freshDir("serve_fleet_reference");
  try {
    runService(fleetBatch(state, "greedy", 1));
    FAIL() << "the service ran a reference method";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "--method") << e.what();
  }
}

TEST(ServeFleet, OneUabsInspectHasNoFleet) {
  const auto state = test::freshDir("serve_one_inspect");
  auto o = fleetBatch(state, "transfer", 1);
  o.overrides = {"task.horizon_steps=20"};
  ASSERT_EQ(runService(o).done, 1);
  EXPECT_FALSE(taskLines(state)[0].contains("uabs"));
  const auto d = inspect(state);
  EXPECT_FALSE(d.summary.contains("fleet"));
  EXPECT_EQ(formatSummary(d).find("fleet"), std::string::npos);
}
