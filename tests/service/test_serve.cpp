// `uabs serve` as a process: kill -9 in the middle of a task and restart (one UABS and a
// fleet), SIGTERM during an episode, a second service on the same state folder.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "service/process_util.hpp"
#include "support/test_util.hpp"
#include "uabs/core/binary_io.hpp"
#include "uabs/service/checkpoint.hpp"
#include "uabs/service/inspect.hpp"
#include "uabs/service/journal.hpp"
#include "uabs/service/serve.hpp"

namespace fs = std::filesystem;
using namespace uabs;
using namespace uabs::service;
using nlohmann::json;

namespace {

// Small tasks: T = 20 steps, N episodes, 2 meta-iterations.
const std::vector<std::string> kSettings = {"--set", "task.horizon_steps=20", "--set", "comps.meta_iterations=2"};

std::vector<std::string> serveArgs(const fs::path& state, const fs::path& spool, int episodes, double realtime,
                                   bool exit_when_idle) {
  std::vector<std::string> a = {"serve", "toy", "--state", state.string(), "--spool", spool.string(), "-N",
                                std::to_string(episodes), "--settle", "0", "--poll", "0.05"};
  a.insert(a.end(), kSettings.begin(), kSettings.end());
  if (realtime > 0) a.insert(a.end(), {"--realtime", std::to_string(realtime)});
  if (exit_when_idle) a.push_back("--exit-when-idle");
  return a;
}

int countEpisodeLines(const fs::path& state, const std::string& attempt) {
  const fs::path f = state / "logs" / "episodes.jsonl";
  if (!fs::exists(f)) return 0;
  int n = 0;
  for (const auto& j : test::readJsonl(f)) n += j.value("attempt", "") == attempt ? 1 : 0;
  return n;
}

bool journalHas(const fs::path& state, const std::string& event, int seq) {
  const fs::path f = state / "journal.jsonl";
  if (!fs::exists(f)) return false;
  for (const auto& j : test::readJsonl(f))
    if (j.value("event", "") == event && j.value("seq", -1) == seq) return true;
  return false;
}

void expectAllLogsParse(const fs::path& state) {
  for (const auto& f : {state / "journal.jsonl", state / "logs" / "tasks.jsonl", state / "logs" / "episodes.jsonl"}) {
    std::string bad;
    EXPECT_TRUE(test::everyLineParses(f, &bad)) << bad;
  }
}

}  // namespace

TEST(ServeProcess, KillNineDuringTheSecondTaskThenRestartRunsEveryTaskOnce) {
  const auto root = test::freshDir("kill9");
  const fs::path state = root / "state", spool = root / "spool";
  fs::create_directories(spool);
  // Three valid tasks and two broken ones, in this order (seq 0..4).
  const std::map<std::string, std::string> files = {
      {"1-valid.json", test::scriptedTask("first", 3)},
      {"2-broken.json", R"({"kind": "scripted", "vehicles": [{"path": [[0,0],[5,5]], "speed_mps": -2}]})"},
      {"3-valid.json", R"({"kind": "toy", "clockwise": false, "id": "second"})"},
      {"4-broken.json", "{\"kind\": \"scripted\", \"vehicles\": [ "},
      {"5-valid.json", test::scriptedTask("third", 5, 2.0)},
  };
  for (const auto& [name, text] : files) {
    test::dropFile(spool, name, text);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // distinct arrival times
  }
  // ~0.1 s per episode (20 steps at 200 x real time), 6 episodes per task.
  auto first = test::spawnUabs(serveArgs(state, spool, 6, 200.0, false), root / "run1.log");
  // The second valid task is seq 2: kill it after two of its episodes.
  const bool mid = test::waitUntil([&] { return countEpisodeLines(state, "2.1") >= 2; }, 60.0);
  ::kill(first.pid, SIGKILL);
  EXPECT_EQ(test::waitExit(first, 10.0), 128 + SIGKILL);
  ASSERT_TRUE(mid) << first.output();
  EXPECT_FALSE(journalHas(state, "done", 2)) << "the second task finished before the kill";
  EXPECT_TRUE(journalHas(state, "done", 0));

  auto second = test::spawnUabs(serveArgs(state, spool, 6, 0.0, true), root / "run2.log");
  ASSERT_EQ(test::waitExit(second, 120.0), 0) << second.output();

  // Every valid task done exactly once, the broken ones failed with reasons.
  std::map<int, int> done_events;
  for (const auto& j : test::readJsonl(state / "journal.jsonl"))
    if (j.value("event", "") == "done") ++done_events[j.value("seq", -1)];
  EXPECT_EQ(done_events, (std::map<int, int>{{0, 1}, {2, 1}, {4, 1}}));
  const auto journal = replayJournal(state / "journal.jsonl");
  ASSERT_EQ(journal.size(), 5u);
  EXPECT_EQ(journal.at(2).completed_attempt, "2.2");
  EXPECT_EQ(journal.at(1).status, TaskStatus::Failed);
  EXPECT_EQ(journal.at(3).status, TaskStatus::Failed);
  const json r1 = json::parse(readFile(state / "failed" / "000001-2-broken.json.reason.json"));
  EXPECT_EQ(r1["field"], "vehicles[0].speed_mps");
  EXPECT_EQ(r1["file"], (spool / "2-broken.json").string());
  EXPECT_TRUE(fs::exists(state / "failed" / "000001-2-broken.json"));
  const json r3 = json::parse(readFile(state / "failed" / "000003-4-broken.json.reason.json"));
  EXPECT_NE(r3["message"].get<std::string>().find("not valid JSON"), std::string::npos) << r3.dump();
  EXPECT_TRUE(fs::exists(state / "failed" / "000003-4-broken.json"));
  for (const char* done : {"000000-1-valid.json", "000002-3-valid.json", "000004-5-valid.json"})
    EXPECT_TRUE(fs::exists(state / "tasks" / done)) << done;
  for (const auto& e : fs::directory_iterator(spool)) ADD_FAILURE() << "left in the spool: " << e.path();

  // Every line parses; the aborted attempt's lines are there and recognisable.
  expectAllLogsParse(state);
  EXPECT_GE(countEpisodeLines(state, "2.1"), 2);
  EXPECT_EQ(countEpisodeLines(state, "2.2"), 6);
  const auto data = inspect(state);
  ASSERT_EQ(data.tasks.size(), 3u);
  EXPECT_GE(data.dropped_episode_lines, 2);
  std::vector<std::string> ids;
  for (const auto& t : data.tasks) ids.push_back(t["task_id"]);
  EXPECT_EQ(ids, (std::vector<std::string>{"first", "second", "third"}));

  // The final checkpoint loads; it holds three tasks.
  const auto ckpt = currentCheckpoint(state);
  ASSERT_TRUE(ckpt);
  EXPECT_EQ(ckpt->tasks_done, 3);
  EXPECT_EQ(ckpt->store_files, 3);
  EXPECT_NO_THROW(verifyCheckpoint(*ckpt));
  EXPECT_NO_THROW(loadServiceMethod(state));

  // Nothing was counted twice: the results equal those of an uninterrupted service.
  const fs::path ref_state = root / "ref_state", ref_spool = root / "ref_spool";
  fs::create_directories(ref_spool);
  for (const auto& [name, text] : files) {
    test::dropFile(ref_spool, name, text);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  auto ref = test::spawnUabs(serveArgs(ref_state, ref_spool, 6, 0.0, true), root / "ref.log");
  ASSERT_EQ(test::waitExit(ref, 120.0), 0) << ref.output();
  const auto ref_data = inspect(ref_state);
  ASSERT_EQ(ref_data.tasks.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(data.tasks[k]["packets"], ref_data.tasks[k]["packets"]) << "task " << k;
    EXPECT_EQ(data.tasks[k]["returns"], ref_data.tasks[k]["returns"]) << "task " << k;
  }
  EXPECT_EQ(*checkpointInitialisation(*ckpt), *checkpointInitialisation(*currentCheckpoint(ref_state)));
}

TEST(ServeProcess, KillNineOfAFleetThenRestartRunsEveryTaskOnce) {
  const auto root = test::freshDir("kill9_fleet");
  const fs::path state = root / "state", spool = root / "spool";
  const std::vector<std::string> fleet = {"--generate", "3", "--set", "fleet.size=2", "--set", "fleet.min_separation=5"};
  auto args = [&](const fs::path& s, double realtime, bool exit_when_idle) {
    auto a = serveArgs(s, spool, 6, realtime, exit_when_idle);
    a.insert(a.end(), fleet.begin(), fleet.end());
    return a;
  };
  // ~0.1 s per episode (20 steps at 200 x real time, paced for the fleet too): kill task 1
  // after two of its episodes.
  auto first = test::spawnUabs(args(state, 200.0, false), root / "run1.log");
  const bool mid = test::waitUntil([&] { return countEpisodeLines(state, "1.1") >= 2; }, 60.0);
  ::kill(first.pid, SIGKILL);
  EXPECT_EQ(test::waitExit(first, 10.0), 128 + SIGKILL);
  ASSERT_TRUE(mid) << first.output();
  EXPECT_TRUE(journalHas(state, "done", 0));
  EXPECT_FALSE(journalHas(state, "done", 1)) << "the second task finished before the kill";

  auto second = test::spawnUabs(args(state, 0.0, true), root / "run2.log");
  ASSERT_EQ(test::waitExit(second, 120.0), 0) << second.output();
  std::map<int, int> done_events;
  for (const auto& j : test::readJsonl(state / "journal.jsonl"))
    if (j.value("event", "") == "done") ++done_events[j.value("seq", -1)];
  EXPECT_EQ(done_events, (std::map<int, int>{{0, 1}, {1, 1}, {2, 1}}));
  EXPECT_EQ(replayJournal(state / "journal.jsonl").at(1).completed_attempt, "1.2");
  expectAllLogsParse(state);
  EXPECT_EQ(countEpisodeLines(state, "1.2"), 6);

  // The results equal an uninterrupted fleet's, UABS by UABS.
  const fs::path ref_state = root / "ref_state";
  auto ref = test::spawnUabs(args(ref_state, 0.0, true), root / "ref.log");
  ASSERT_EQ(test::waitExit(ref, 120.0), 0) << ref.output();
  const auto data = inspect(state), ref_data = inspect(ref_state);
  ASSERT_EQ(data.tasks.size(), 3u);
  ASSERT_EQ(ref_data.tasks.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(data.tasks[k]["packets"], ref_data.tasks[k]["packets"]) << "task " << k;
    ASSERT_EQ(data.tasks[k]["uabs"].size(), 2u);
    EXPECT_EQ(data.tasks[k]["uabs"], ref_data.tasks[k]["uabs"]) << "task " << k;
  }
  const auto ckpt = currentCheckpoint(state), ref_ckpt = currentCheckpoint(ref_state);
  EXPECT_EQ(ckpt->store_files, 6);
  for (const char* f : {"method/theta0_0.vec", "method/theta0_1.vec"})
    EXPECT_EQ(readVectorFile(ckpt->folder / f), readVectorFile(ref_ckpt->folder / f)) << f;
  EXPECT_NO_THROW(loadServiceMethod(state));
}

TEST(ServeProcess, SigtermDuringAnEpisodeCheckpointsAndExitsZero) {
  const auto root = test::freshDir("sigterm");
  const fs::path state = root / "state", spool = root / "spool";
  fs::create_directories(spool);
  // Task a is short (2 steps per episode); task b has ~0.2 s episodes, 20 of them, and is
  // mid-way when SIGTERM arrives.
  json a = json::parse(test::scriptedTask("a", 2));
  a["task"] = {{"horizon_steps", 2}};
  test::dropFile(spool, "a.json", a.dump());
  test::dropFile(spool, "b.json", test::scriptedTask("b", 3));
  auto child = test::spawnUabs(serveArgs(state, spool, 20, 100.0, false), root / "run.log");
  ASSERT_TRUE(test::waitUntil([&] { return countEpisodeLines(state, "1.1") >= 1; }, 60.0)) << child.output();
  ::kill(child.pid, SIGTERM);
  ASSERT_EQ(test::waitExit(child, 30.0), 0) << child.output();
  const int partial = countEpisodeLines(state, "1.1");
  EXPECT_GE(partial, 1);
  EXPECT_LT(partial, 20);
  const auto journal = replayJournal(state / "journal.jsonl");
  EXPECT_EQ(journal.at(0).status, TaskStatus::Done);
  EXPECT_EQ(journal.at(1).status, TaskStatus::Queued);  // runs again on restart
  bool signal_abort = false;
  for (const auto& j : test::readJsonl(state / "journal.jsonl"))
    signal_abort |= j.value("event", "") == "aborted" && j.value("cause", "") == "signal";
  EXPECT_TRUE(signal_abort);
  expectAllLogsParse(state);
  const auto ckpt = currentCheckpoint(state);
  ASSERT_TRUE(ckpt);
  EXPECT_EQ(ckpt->tasks_done, 1);
  EXPECT_NO_THROW(verifyCheckpoint(*ckpt));
  EXPECT_NO_THROW(loadServiceMethod(state));

  auto again = test::spawnUabs(serveArgs(state, spool, 20, 0.0, true), root / "run2.log");
  ASSERT_EQ(test::waitExit(again, 60.0), 0) << again.output();
  const auto after = replayJournal(state / "journal.jsonl");
  EXPECT_EQ(after.at(1).status, TaskStatus::Done);
  EXPECT_EQ(after.at(1).completed_attempt, "1.2");
  EXPECT_EQ(currentCheckpoint(state)->tasks_done, 2);
}

TEST(ServeProcess, SecondServiceOnTheSameStateFolderRefuses) {
  const auto root = test::freshDir("twice");
  const fs::path state = root / "state", spool = root / "spool";
  auto first = test::spawnUabs(serveArgs(state, spool, 2, 0.0, false), root / "first.log");
  ASSERT_TRUE(test::waitUntil([&] { return first.output().find("idle") != std::string::npos; }, 30.0)) << first.output();
  auto second = test::spawnUabs(serveArgs(state, spool, 2, 0.0, true), root / "second.log");
  EXPECT_EQ(test::waitExit(second, 30.0), 1);
  EXPECT_NE(second.output().find("in use by another uabs serve (pid " + std::to_string(first.pid) + ")"),
            std::string::npos)
      << second.output();
  ::kill(first.pid, SIGINT);
  EXPECT_EQ(test::waitExit(first, 30.0), 0) << first.output();
  // Once the first is gone, a new one starts.
  auto third = test::spawnUabs(serveArgs(state, spool, 2, 0.0, true), root / "third.log");
  EXPECT_EQ(test::waitExit(third, 30.0), 0) << third.output();
}
