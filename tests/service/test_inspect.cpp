// inspect: summary of a state folder, lines of aborted attempts dropped, CSV export;
// and the service run in process (batch mode).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/test_util.hpp"
#include "uabs/core/error.hpp"
#include "uabs/service/inspect.hpp"
#include "uabs/service/serve.hpp"

namespace fs = std::filesystem;
using namespace uabs;
using namespace uabs::service;

namespace {

ServeOptions batch(const fs::path& state) {
  ServeOptions o;
  o.state = state;
  o.config_source = "toy";
  o.overrides = {"task.horizon_steps=20", "comps.meta_iterations=2"};
  o.episodes = 3;
  o.settle_s = 0;
  o.exit_when_idle = true;
  return o;
}

}  // namespace

TEST(Inspect, DropsLinesOfAbortedAttemptsAndExportsCsv) {
  const auto state = test::freshDir("inspect");
  fs::create_directories(state / "spool");
  test::dropFile(state / "spool", "a.json", test::scriptedTask("a", 2));
  test::dropFile(state / "spool", "b.json", test::scriptedTask("b", 4));
  test::dropFile(state / "spool", "c.json", R"({"kind":"scripted"})");
  const auto r = runService(batch(state));
  EXPECT_EQ(r.done, 2);
  EXPECT_EQ(r.failed, 1);
  EXPECT_FALSE(r.stopped);

  // Lines an aborted attempt of task 0 would have left behind.
  {
    std::ofstream e(state / "logs" / "episodes.jsonl", std::ios::app);
    e << R"({"method":"comps","seed":0,"attempt":"0.7","task":0,"task_id":"a","episode":0,"packets":99})" << "\n";
    std::ofstream t(state / "logs" / "tasks.jsonl", std::ios::app);
    t << R"({"method":"comps","seed":0,"attempt":"0.7","task":0,"task_id":"a","packets":[99],"mean_packets":99})" << "\n";
  }
  const auto d = inspect(state);
  EXPECT_EQ(d.tasks.size(), 2u);
  EXPECT_EQ(d.episodes.size(), 6u);
  EXPECT_EQ(d.dropped_task_lines, 1);
  EXPECT_EQ(d.dropped_episode_lines, 1);
  EXPECT_EQ(d.summary["tasks"]["done"], 2);
  EXPECT_EQ(d.summary["tasks"]["failed"], 1);
  ASSERT_EQ(d.summary["failed"].size(), 1u);
  EXPECT_EQ(d.summary["failed"][0]["field"], "vehicles");
  EXPECT_EQ(d.summary["checkpoint"]["tasks_done"], 2);
  const std::string text = formatSummary(d);
  EXPECT_NE(text.find("2 done, 1 failed"), std::string::npos) << text;
  EXPECT_NE(text.find("trend of the adaptation speed"), std::string::npos) << text;

  writeTasksCsv(d, state / "tasks.csv");
  writeEpisodesCsv(d, state / "episodes.csv");
  std::ifstream csv(state / "tasks.csv");
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("task,seq,attempt,task_id", 0), 0u);
  int rows = 0;
  while (std::getline(csv, row)) ++rows;
  EXPECT_EQ(rows, 2);

  // A bare log folder (no journal): the last attempt of each task wins.
  const auto bare = test::freshDir("inspect_bare");
  fs::copy_file(state / "logs" / "tasks.jsonl", bare / "tasks.jsonl");
  fs::copy_file(state / "logs" / "episodes.jsonl", bare / "episodes.jsonl");
  const auto b = inspect(bare / "tasks.jsonl");
  EXPECT_EQ(b.tasks.size(), 2u);
  EXPECT_EQ(b.dropped_task_lines, 1);  // "0.1" loses to the later "0.7" ... which is the fake one
  EXPECT_THROW(inspect(bare / "nothing"), IoError);
}

TEST(Serve, SettingsOfAStateFolderAreKept) {
  const auto state = test::freshDir("serve_settings");
  runService(batch(state));
  auto o = batch(state);
  o.method = std::string("transfer");
  try {
    runService(o);
    FAIL() << "a state folder of comps accepted transfer";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "method") << e.what();
  }
  ServeOptions same;  // no settings: read from service.json
  same.state = state;
  same.exit_when_idle = true;
  EXPECT_NO_THROW(runService(same));
  const auto s = loadStoredService(state);
  EXPECT_EQ(s.config.experiment.episodes, 3);
  EXPECT_EQ(s.method, std::string("comps"));
}

TEST(Serve, GeneratorTasksAndTheMethodSetting) {
  for (auto kind : {std::string("comps"), std::string("transfer"), std::string("conventional")}) {
    const auto state = test::freshDir("serve_generator_" + kind);
    auto o = batch(state);
    o.generate = 3;
    o.method = kind;
    const auto r = runService(o);
    EXPECT_EQ(r.done, 3);
    EXPECT_EQ(r.tasks_done_total, 3);
    const auto lines = test::readJsonl(state / "logs" / "tasks.jsonl");
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[0]["method"], kind);
    EXPECT_EQ(lines[2]["source"], "generator");
    EXPECT_NO_THROW(loadServiceMethod(state));
    // Running again: the generator is exhausted, nothing to do.
    EXPECT_EQ(runService(o).done, 0);
  }
}

// The crash windows of the service, made deterministically: the state a kill between two
// writes leaves, then a restart.

#include "uabs/service/checkpoint.hpp"
#include "uabs/service/journal.hpp"
#include "uabs/service/spool.hpp"

namespace {

std::vector<std::string> journalLines(const fs::path& state) {
  std::ifstream in(state / "journal.jsonl");
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

void writeLines(const fs::path& file, const std::vector<std::string>& lines) {
  std::ofstream out(file, std::ios::trunc);
  for (const auto& l : lines) out << l << "\n";
}

}  // namespace

TEST(ServeRecovery, CheckpointWrittenButJournalNotYet) {
  const auto state = test::freshDir("recover_commit");
  fs::create_directories(state / "spool");
  test::dropFile(state / "spool", "a.json", test::scriptedTask("a", 2));
  ASSERT_EQ(runService(batch(state)).done, 1);
  // Killed after the checkpoint, before the journal's "done" and the file's move.
  auto lines = journalLines(state);
  while (!lines.empty() && lines.back().find("\"event\":\"done\"") == std::string::npos) lines.pop_back();
  ASSERT_FALSE(lines.empty());
  lines.pop_back();
  writeLines(state / "journal.jsonl", lines);
  fs::rename(state / "tasks" / "000000-a.json", state / "spool" / takenName(0, "a.json"));
  const auto r = runService(batch(state));
  EXPECT_EQ(r.done, 0);  // not run again
  const auto j = replayJournal(state / "journal.jsonl");
  EXPECT_EQ(j.at(0).status, TaskStatus::Done);
  EXPECT_EQ(j.at(0).completed_attempt, "0.1");
  EXPECT_TRUE(fs::exists(state / "tasks" / "000000-a.json"));
  EXPECT_EQ(inspect(state).tasks.size(), 1u);
}

TEST(ServeRecovery, FileTakenButNotJournaled) {
  const auto state = test::freshDir("recover_taken");
  fs::create_directories(state / "spool");
  test::dropFile(state / "spool", takenName(0, "a.json"), test::scriptedTask("a", 2));
  const auto r = runService(batch(state));
  EXPECT_EQ(r.done, 1);
  const auto j = replayJournal(state / "journal.jsonl");
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j.at(0).name, "a.json");
  EXPECT_EQ(j.at(0).status, TaskStatus::Done);
}

TEST(ServeRecovery, FailureReasonWrittenButNotJournaled) {
  const auto state = test::freshDir("recover_failed");
  fs::create_directories(state / "spool");
  test::dropFile(state / "spool", "bad.json", R"({"kind": "scripted"})");
  ASSERT_EQ(runService(batch(state)).failed, 1);
  // Killed after the reason file and the move, before the journal's "failed".
  auto lines = journalLines(state);
  while (!lines.empty() && lines.back().find("\"event\":\"failed\"") == std::string::npos) lines.pop_back();
  lines.pop_back();
  writeLines(state / "journal.jsonl", lines);
  const auto r = runService(batch(state));
  EXPECT_EQ(r.failed, 0);
  const auto j = replayJournal(state / "journal.jsonl");
  EXPECT_EQ(j.at(0).status, TaskStatus::Failed);
  EXPECT_EQ(j.at(0).failure.value("field", ""), "vehicles");  // the original reason, not "file gone"
  EXPECT_TRUE(fs::exists(state / "failed" / "000000-bad.json"));
}
