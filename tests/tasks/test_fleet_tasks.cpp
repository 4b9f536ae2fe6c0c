// The fleet of a task: UABS 1..U-1's starts drawn per task (inside the area, at least
// fleet.min_separation apart, from a seed of the task's own, UABS 0's start untouched),
// given starts checked, and the fleet section's one home in the configuration (the old
// task.uabs keys read only at their stored one-UABS values).

#include <gtest/gtest.h>

#include "support/test_util.hpp"
#include "uabs/core/error.hpp"
#include "uabs/runner/experiment_config.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/tasks/task_kinds.hpp"

using namespace uabs;
using namespace uabs::runner;
using namespace uabs::tasks;

namespace {

std::vector<TaskInstance> toyTasks(const std::vector<std::string>& overrides, int k = 4) {
  std::vector<std::string> o = overrides;
  o.push_back("experiment.tasks=" + std::to_string(k));
  const ExperimentConfig c = loadExperimentConfig("toy", o);
  const auto stream = makeTaskStream(c, test::freshDir("fleet-stream"));
  std::vector<TaskInstance> out;
  for (int i = 0; i < stream->size(); ++i) out.push_back(stream->task(i));
  return out;
}

std::vector<Vec2> startsOf(const TaskInstance& t) {
  std::vector<Vec2> all{t.params.uabs.startPosition()};
  for (const auto& s : t.params.fleet.starts) all.emplace_back(s[0], s[1]);
  return all;
}

}  // namespace

TEST(FleetTasks, OtherStartsAreDrawnPerTaskApartAndLeaveUabsZeroAlone) {
  const auto one = toyTasks({});
  const auto fleet = toyTasks({"fleet.size=3", "fleet.min_separation=12"});
  const auto again = toyTasks({"fleet.size=3", "fleet.min_separation=12"});
  ASSERT_EQ(one.size(), fleet.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    SCOPED_TRACE("task " + std::to_string(i));
    EXPECT_TRUE(one[i].params.fleet.starts.empty());  // U = 1: nothing drawn
    EXPECT_EQ(one[i].description().dump(), toyTasks({})[i].description().dump());
    EXPECT_FALSE(one[i].description().contains("fleet_starts"));
    EXPECT_EQ(fleet[i].params.uabs.start, one[i].params.uabs.start);  // UABS 0: the kind's start
    const auto s = startsOf(fleet[i]);
    ASSERT_EQ(s.size(), 3u);
    for (const auto& p : s) EXPECT_TRUE(fleet[i].params.area.contains(p));
    EXPECT_EQ(env::separationProblem(s, 12.0), "");
    EXPECT_EQ(fleet[i].params.fleet.starts, again[i].params.fleet.starts);  // a function of the task
    EXPECT_EQ(fleet[i].description()["fleet_starts"].size(), 2u);
  }
  // The toy's two tasks (clockwise, counter-clockwise) have their own draws.
  EXPECT_NE(fleet[0].params.fleet.starts, fleet[1].params.fleet.starts);
  EXPECT_EQ(fleet[0].params.fleet.starts, fleet[2].params.fleet.starts);
  EXPECT_EQ(fleetStartSeed(fleet[0]), fleetStartSeed(fleet[2]));
}

TEST(FleetTasks, GivenStartsAreKeptOrRejectedNamingTheKey) {
  const auto given = toyTasks({"fleet.size=2", "fleet.starts=[[-10, 30]]"}, 2);
  EXPECT_EQ(given[1].params.fleet.starts, (std::vector<std::array<double, 2>>{{-10.0, 30.0}}));
  try {
    toyTasks({"fleet.size=2", "fleet.starts=[[15, 0]]"}, 1);  // 5 m from UABS 0 at [20, 0]
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "fleet.starts") << e.what();
    EXPECT_NE(std::string(e.what()).find("closer than fleet.min_separation"), std::string::npos) << e.what();
  }
  try {
    toyTasks({"fleet.size=30", "fleet.min_separation=30"}, 1);  // thirty UABS 30 m apart in 40 m x 40 m
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "fleet.min_separation") << e.what();
  }
}

TEST(FleetTasks, ALoadedTaskFileGetsItsFleetToo) {
  ExperimentConfig config = loadExperimentConfig("toy", {"fleet.size=2"});
  const env::TaskParams params = taskParams(config, Command::Serve);
  EXPECT_EQ(params.fleet.size, 2);
  const auto dir = test::freshDir("fleet-taskfile");
  test::dropFile(dir, "t.json", R"({"kind": "toy", "clockwise": true})");
  TaskFileContext c;
  c.task = &params;
  c.scenario = &config.scenario;
  c.file = dir / "t.json";
  c.name = "t.json";
  c.folder = dir;
  c.work = dir / "work";
  const TaskInstance t = TaskKinds::standard().load(c);
  ASSERT_EQ(t.params.fleet.starts.size(), 1u);
  EXPECT_EQ(env::separationProblem(startsOf(t), config.fleet.min_separation), "");
}

TEST(FleetConfigHome, FleetIsOneSectionAndOldStateFoldersRestartUnchanged) {
  const ExperimentConfig c = loadExperimentConfig("toy", {});
  const config::Json resolved = resolvedJson(c);
  ASSERT_TRUE(resolved.contains("fleet"));
  EXPECT_EQ(resolved["fleet"]["size"], 1);
  EXPECT_FALSE(resolved["task"]["uabs"].contains("count"));
  // A configuration stored before the fleet section had task.uabs.count = 1 and
  // other_starts = []: read back it is this build's configuration exactly.
  config::Json stored = resolved;
  stored.erase("fleet");
  stored["task"]["uabs"]["count"] = 1;
  stored["task"]["uabs"]["other_starts"] = config::Json::array();
  EXPECT_EQ(config::firstDifference(storedConfigJson(stored, "service.json", "config"), resolved), "");
  try {
    loadExperimentConfig("toy", {"task.uabs.count=2"});
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("task.uabs.count: is now fleet.size"), std::string::npos) << e.what();
  }
}
