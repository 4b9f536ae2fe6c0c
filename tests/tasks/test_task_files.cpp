// Task files: each kind loads, errors name the file and the field, kinds by file name. The
// service's settings around a file come from the toy preset (the runner's).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/test_util.hpp"
#include "uabs/core/error.hpp"
#include "uabs/runner/experiment_config.hpp"
#include "uabs/tasks/task_kinds.hpp"

namespace fs = std::filesystem;
using namespace uabs;
using namespace uabs::runner;
using namespace uabs::tasks;

namespace {

ExperimentConfig toyConfig() { return loadExperimentConfig("toy", {}); }

tasks::TaskInstance loadText(const std::string& name, const std::string& text) {
  static const ExperimentConfig config = toyConfig();
  const auto dir = test::freshDir("taskfile");
  test::dropFile(dir, name, text);
  TaskFileContext c;
  c.task = &config.task;
  c.scenario = &config.scenario;
  c.file = dir / name;
  c.name = name;
  c.folder = dir;
  c.work = dir / "work";
  return TaskKinds::standard().load(c);
}

void expectError(const std::string& text, const std::string& field, const std::string& words) {
  try {
    loadText("bad.json", text);
    FAIL() << "accepted: " << text;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "bad.json") << e.what();
    EXPECT_EQ(e.key(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(TaskFiles, ScriptedAndToyTasksLoad) {
  const auto t = loadText("a.json", test::scriptedTask("three", 3));
  EXPECT_EQ(t.id, "three");
  EXPECT_EQ(t.description()["G"], 3);
  const auto traffic = t.traffic->make();
  traffic->reset(0);
  for (int k = 0; k < 3; ++k) traffic->step();
  EXPECT_EQ(traffic->vehicles().size(), 3u);

  const auto toy = loadText("t.json", R"({"kind":"toy","clockwise":false,"task":{"uabs":{"start":[0,20]}}})");
  EXPECT_EQ(toy.id, "t.json");
  EXPECT_EQ(toy.description()["direction"], "counterclockwise");
  EXPECT_DOUBLE_EQ(toy.params.uabs.start[0], 0.0);
  EXPECT_DOUBLE_EQ(toy.params.uabs.start[1], 20.0);
  EXPECT_EQ(toy.params.horizon_steps, 60);  // the rest from the service's configuration
}

TEST(TaskFiles, BadFilesNameTheFileAndTheField) {
  expectError("{\"kind\": \"scripted\", ", "", "not valid JSON");
  expectError("[1, 2]", "", "JSON object");
  expectError(R"({"vehicles": []})", "kind", "missing");
  expectError(R"({"kind": "teleport"})", "kind", "unknown task kind");
  expectError(R"({"kind": "scripted", "vehicle": []})", "vehicle", "unknown key");
  expectError(R"({"kind": "scripted", "vehicles": []})", "vehicles", "at least one");
  expectError(R"({"kind": "scripted", "vehicles": [{"path": [[0,0],[1,1]], "speed_mps": -3}]})",
              "vehicles[0].speed_mps", "must be > 0");
  expectError(R"({"kind": "scripted", "vehicles": [{"path": [[0,0]]}]})", "vehicles[0].path", "two points");
  expectError(R"({"kind": "scripted", "vehicles": [{"path": [[0,0],[1,1]], "start_step": 999}]})",
              "vehicles[0].start_step", "horizon_steps");
  expectError(R"({"kind": "toy", "task": {"uabs": {"start": [500, 0]}}})", "task.uabs", "outside the area");
  expectError(R"({"kind": "toy", "task": {"horizon_steps": 0}})", "task.horizon_steps", "must be in");
}

TEST(TaskFiles, KindsByFileName) {
  const auto& k = TaskKinds::standard();
  EXPECT_EQ(k.kindOfFile("a.json").value_or(""), "json");
  EXPECT_EQ(k.kindOfFile("A.JSON").value_or(""), "json");
  EXPECT_FALSE(k.kindOfFile("notes.txt"));
  EXPECT_TRUE(TaskKinds::isScenarioData("net.net.xml.gz"));
  EXPECT_TRUE(TaskKinds::isScenarioData("routes.rou.xml"));
  EXPECT_FALSE(TaskKinds::isScenarioData("city.osm.xml"));
  EXPECT_FALSE(TaskKinds::isScenarioData("city.osm.xml.gz"));
  EXPECT_NE(k.find("toy"), nullptr);
  EXPECT_NE(k.find("scripted"), nullptr);
}
