// `uabs serve` on SUMO: the end-to-end test of issue 5 on the default scenario (and on
// Bologna `joined` when ../shared/scenarios is there): three valid tasks (a task JSON on
// the scenario, an OSM extract turned into a net by netconvert, a .sumocfg) and two broken
// ones (a field out of range, an OSM file netconvert rejects); kill -9 during the second
// valid task; restart; every valid task done exactly once, both broken ones in failed/
// with reasons, every log line parses, the final checkpoint loads.

#include <gtest/gtest.h>

#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "service/process_util.hpp"
#include "support/test_util.hpp"
#include "uabs/core/files.hpp"
#include "uabs/service/checkpoint.hpp"
#include "uabs/service/inspect.hpp"
#include "uabs/service/journal.hpp"
#include "uabs/service/serve.hpp"

namespace fs = std::filesystem;
using namespace uabs;
using namespace uabs::service;
using nlohmann::json;

namespace {

const fs::path kSource = UABS_SOURCE_DIR;
const fs::path kDefault = kSource / "sumo_scenarios" / "default" / "default.sumocfg";
const fs::path kShared = kSource / ".." / "shared" / "scenarios";

std::vector<std::string> serveArgs(const fs::path& state, const fs::path& spool, double realtime, bool exit_when_idle) {
  std::vector<std::string> a = {"serve", "--state", state.string(), "--spool", spool.string(), "-N", "4", "--settle",
                                "0", "--poll", "0.05", "--set", "task.horizon_steps=30", "--set",
                                "comps.meta_iterations=2", "--set", "task.uabs.altitude_m=50", "--set",
                                "task.uabs.speed_mps=15"};
  if (realtime > 0) a.insert(a.end(), {"--realtime", std::to_string(realtime)});
  if (exit_when_idle) a.push_back("--exit-when-idle");
  return a;
}

int episodeLines(const fs::path& state, const std::string& attempt) {
  const fs::path f = state / "logs" / "episodes.jsonl";
  if (!fs::exists(f)) return 0;
  int n = 0;
  for (const auto& j : test::readJsonl(f)) n += j.value("attempt", "") == attempt ? 1 : 0;
  return n;
}

/// A small OpenStreetMap extract: a 3 x 3 grid of residential streets (~400 m).
std::string smallOsm() {
  std::string s = "<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6' generator='uabs-test'>\n";
  int id = 1;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      s += "<node id='" + std::to_string(id++) + "' lat='" + std::to_string(50.8700 + 0.0018 * r) + "' lon='" +
           std::to_string(9.7000 + 0.0028 * c) + "' version='1'/>\n";
  int way = 100;
  auto street = [&](std::initializer_list<int> nodes) {
    s += "<way id='" + std::to_string(way++) + "' version='1'>";
    for (int n : nodes) s += "<nd ref='" + std::to_string(n) + "'/>";
    s += "<tag k='highway' v='residential'/></way>\n";
  };
  street({1, 2, 3});
  street({4, 5, 6});
  street({7, 8, 9});
  street({1, 4, 7});
  street({2, 5, 8});
  street({3, 6, 9});
  return s + "</osm>\n";
}

struct Scenario {
  std::string name;
  fs::path sumocfg;
};

void endToEnd(const Scenario& sc) {
  const auto root = test::freshDir("sumo_e2e_" + sc.name);
  const fs::path state = root / "state", spool = root / "spool";
  fs::create_directories(spool);
  // Task 1: a task JSON on the scenario (synthetic demand of 5-8 ground users departing early).
  const json valid1 = {{"kind", "sumo"},
                       {"id", "json-task"},
                       {"scenario", sc.sumocfg.string()},
                       {"demand", {{"g_min", 5}, {"g_max", 8}, {"depart_max_step", 5}}}};
  // Broken: a field out of range.
  const json broken1 = {{"kind", "sumo"}, {"scenario", sc.sumocfg.string()}, {"demand", {{"g_min", 0}}}};
  // Task 2: an OSM extract (the shared Bad Hersfeld one, else our small grid).
  const fs::path shared_osm = kShared / "osm" / "badhersfeld_bbox.osm.xml.gz";
  // Broken: OSM that netconvert rejects.
  const std::string broken2 = "<?xml version='1.0'?><osm version='0.6'><node id='1' lat='x'";
  // Task 3: a .sumocfg dropped as is, next to its net and routes (scenario data stays put).
  const fs::path cfg_folder = sc.sumocfg.parent_path();

  test::dropFile(spool, "1-task.json", valid1.dump());
  test::dropFile(spool, "2-broken.json", broken1.dump());
  if (fs::exists(shared_osm)) {
    fs::copy_file(shared_osm, spool / ".3-city.osm.xml.gz.part");
    fs::rename(spool / ".3-city.osm.xml.gz.part", spool / "3-city.osm.xml.gz");
  } else {
    test::dropFile(spool, "3-city.osm", smallOsm());
  }
  test::dropFile(spool, "4-broken.osm", broken2);
  // The .sumocfg: as a task JSON naming it would be, but dropped directly; its files are
  // absolute (the scenario folder may be read only).
  std::string cfg = readFile(sc.sumocfg);
  for (const auto& e : fs::directory_iterator(cfg_folder)) {
    const std::string n = e.path().filename().string();
    for (std::size_t pos = 0; (pos = cfg.find("\"" + n, pos)) != std::string::npos; pos += n.size())
      cfg.replace(pos + 1, n.size(), e.path().string());
    for (std::size_t pos = 0; (pos = cfg.find("," + n, pos)) != std::string::npos; pos += n.size())
      cfg.replace(pos + 1, n.size(), e.path().string());
  }
  test::dropFile(spool, "5-scenario.sumocfg", cfg);

  auto first = test::spawnUabs(serveArgs(state, spool, 100.0, false), root / "run1.log");
  const bool mid = test::waitUntil([&] { return episodeLines(state, "2.1") >= 1; }, 240.0);
  ::kill(first.pid, SIGKILL);
  EXPECT_EQ(test::waitExit(first, 20.0), 128 + SIGKILL);
  ASSERT_TRUE(mid) << first.output();
  auto second = test::spawnUabs(serveArgs(state, spool, 0.0, true), root / "run2.log");
  ASSERT_EQ(test::waitExit(second, 600.0), 0) << second.output();

  std::map<int, int> done;
  for (const auto& j : test::readJsonl(state / "journal.jsonl"))
    if (j.value("event", "") == "done") ++done[j.value("seq", -1)];
  EXPECT_EQ(done, (std::map<int, int>{{0, 1}, {2, 1}, {4, 1}})) << second.output();
  const auto journal = replayJournal(state / "journal.jsonl");
  EXPECT_EQ(journal.at(2).completed_attempt, "2.2");
  const json r1 = json::parse(readFile(state / "failed" / "000001-2-broken.json.reason.json"));
  EXPECT_EQ(r1["field"], "demand.g_min") << r1.dump();
  const json r3 = json::parse(readFile(state / "failed" / "000003-4-broken.osm.reason.json"));
  EXPECT_NE(r3["message"].get<std::string>().find("netconvert"), std::string::npos) << r3.dump();
  EXPECT_EQ(r3["file"], (spool / "4-broken.osm").string());
  for (const auto& f : {state / "journal.jsonl", state / "logs" / "tasks.jsonl", state / "logs" / "episodes.jsonl"}) {
    std::string bad;
    EXPECT_TRUE(test::everyLineParses(f, &bad)) << bad;
  }
  const auto data = inspect(state);
  ASSERT_EQ(data.tasks.size(), 3u);
  EXPECT_EQ(data.tasks[1]["description"]["kind"], "osm");
  EXPECT_GT(data.tasks[1]["G"].get<int>(), 0);
  EXPECT_EQ(data.tasks[2]["description"]["kind"], "sumocfg");
  const auto ckpt = currentCheckpoint(state);
  ASSERT_TRUE(ckpt);
  EXPECT_EQ(ckpt->tasks_done, 3);
  EXPECT_NO_THROW(verifyCheckpoint(*ckpt));
  EXPECT_NO_THROW(loadServiceMethod(state));
}

}  // namespace

TEST(ServeSumo, DefaultScenarioEndToEndWithKillNine) { endToEnd({"default", kDefault}); }

TEST(ServeSumo, BolognaJoinedEndToEndWithKillNine) {
  const fs::path joined = kShared / "bologna" / "joined" / "run.sumocfg";
  if (!fs::exists(joined)) GTEST_SKIP() << "Bologna scenario not found at " << joined;
  endToEnd({"joined", joined});
}

namespace {

/// Pids of the processes whose parent is `parent` and whose command name is `name`.
std::vector<pid_t> childrenNamed(pid_t parent, const std::string& name) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string d = e.path().filename().string();
    if (d.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const auto open = line.find('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    const std::string comm = line.substr(open + 1, close - open - 1);
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && comm == name) out.push_back(static_cast<pid_t>(std::stoi(d)));
  }
  return out;
}

}  // namespace

namespace {

/// A TraCI task whose SUMO server gets `signal` during the task (SIGKILL: it dies;
/// SIGSTOP: it hangs until the step watchdog gives up on it): the attempt is aborted as a
/// simulation failure, the task runs again with a fresh server and completes, and the
/// next task runs as usual.
void serverFault(int signal, const std::string& name) {
  const auto root = test::freshDir("sumo_server_" + name);
  const fs::path state = root / "state", spool = root / "spool";
  fs::create_directories(spool);
  const json task = {{"kind", "sumo"},
                     {"id", "traci-task"},
                     {"scenario", kDefault.string()},
                     {"traffic", {{"mode", "live"}, {"sumo", {{"backend", "traci"}, {"step_timeout_s", 2}}}}},
                     {"demand", {{"g_min", 5}, {"g_max", 8}, {"depart_max_step", 5}}}};
  test::dropFile(spool, "1-traci.json", task.dump());
  test::dropFile(spool, "2-after.json", json{{"kind", "sumo"}, {"scenario", kDefault.string()},
                                           {"demand", {{"g_min", 5}, {"g_max", 6}}}}.dump());
  auto child = test::spawnUabs(serveArgs(state, spool, 100.0, true), root / "run.log");
  std::vector<pid_t> servers;
  ASSERT_TRUE(test::waitUntil(
      [&] {
        servers = childrenNamed(child.pid, "sumo");
        return !servers.empty() && episodeLines(state, "0.1") >= 1;
      },
      120.0))
      << child.output();
  for (pid_t p : servers) ::kill(p, signal);  // the SUMO server dies or hangs during the task
  ASSERT_EQ(test::waitExit(child, 300.0), 0) << child.output();
  const auto journal = replayJournal(state / "journal.jsonl");
  ASSERT_EQ(journal.size(), 2u);
  EXPECT_EQ(journal.at(0).status, TaskStatus::Done) << child.output();
  EXPECT_EQ(journal.at(0).simulation_failures, 1);
  EXPECT_EQ(journal.at(0).completed_attempt, "0.2");
  EXPECT_EQ(journal.at(1).status, TaskStatus::Done);
  EXPECT_NE(child.output().find("simulation failed"), std::string::npos);
  const auto data = inspect(state);
  EXPECT_EQ(data.tasks.size(), 2u);
  EXPECT_GE(data.dropped_episode_lines, 1);
  EXPECT_NO_THROW(loadServiceMethod(state));
  for (pid_t p : servers) ::kill(p, SIGKILL);  // a stopped server, should the source have left it
}

}  // namespace

TEST(ServeSumo, TraciServerThatDiesDuringATaskIsRestarted) { serverFault(SIGKILL, "dies"); }

TEST(ServeSumo, TraciServerThatHangsDuringATaskIsRestarted) { serverFault(SIGSTOP, "hangs"); }

TEST(ServeSumo, GuiLiveViewOfARunningService) {
  if (std::system("command -v xvfb-run > /dev/null 2>&1 && command -v sumo-gui > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "xvfb-run or sumo-gui missing";
  const auto root = test::freshDir("sumo_gui");
  const fs::path state = root / "state", spool = root / "spool", shots = root / "shots";
  fs::create_directories(spool);
  const json task = {{"kind", "sumo"},
                     {"id", "watched"},
                     {"scenario", kDefault.string()},
                     {"demand", {{"g_min", 15}, {"g_max", 20}, {"depart_max_step", 3}}},
                     {"traffic", {{"sumo", {{"gui", {{"screenshot_every", 10}}}}}}}};
  // (A spool task may not set gui.screenshot_dir: an output location is the operator's.)
  test::dropFile(spool, "watched.json", task.dump());
  std::vector<std::string> argv = {"xvfb-run", "-a", test::uabsBinary()};
  for (auto& a : serveArgs(state, spool, 50.0, true)) argv.push_back(a);
  argv.push_back("--gui");
  auto child = test::spawnProgram(argv, root / "run.log");
  ASSERT_EQ(test::waitExit(child, 300.0), 0) << child.output();
  EXPECT_EQ(replayJournal(state / "journal.jsonl").at(0).status, TaskStatus::Done) << child.output();
  EXPECT_FALSE(fs::exists(shots));
  // A task that asks for screenshots outside the state folder is refused, the service goes on.
  json shooting = task;
  shooting["traffic"]["sumo"]["gui"]["screenshot_dir"] = shots.string();
  test::dropFile(spool, "shooting.json", shooting.dump());
  auto again = test::spawnUabs(serveArgs(state, spool, 50.0, true), root / "run2.log");
  ASSERT_EQ(test::waitExit(again, 120.0), 0) << again.output();
  const auto journal = replayJournal(state / "journal.jsonl");
  ASSERT_EQ(journal.size(), 2u);
  EXPECT_EQ(journal.at(1).status, TaskStatus::Failed);
  EXPECT_EQ(journal.at(1).failure.value("field", ""), "traffic.sumo.gui.screenshot_dir");
  EXPECT_FALSE(fs::exists(shots));
}

// Issue 9, item 11: a spool SUMO task runs with the service's traffic settings (the
// urban preset: 300 s warm-up, record/replay, SUMO seed 42), and every episode line
// records the SUMO --seed and warm-up that really ran, with which plain `sumo` re-makes
// the traffic. Item 13: a task of the scenario's own vehicles logs G as null.
TEST(ServeSumo, SpoolTasksRunWithTheServiceTrafficSettingsAndLogTheirSumoSeed) {
  const auto root = test::freshDir("sumo_service_traffic");
  const fs::path state = root / "state", spool = root / "spool";
  fs::create_directories(spool);
  test::dropFile(spool, "1-synthetic.json",
                 json{{"kind", "sumo"}, {"scenario", kDefault.string()}, {"demand", {{"g_min", 5}, {"g_max", 6}}}}.dump());
  test::dropFile(spool, "2-own.json",
                 json{{"kind", "sumo"},
                      {"scenario", kDefault.string()},
                      {"ground_users", "scenario"},
                      {"traffic", {{"penetration_rate", 0.5}}}}
                     .dump());
  auto child = test::spawnUabs(serveArgs(state, spool, 0.0, true), root / "run.log");
  ASSERT_EQ(test::waitExit(child, 300.0), 0) << child.output();
  std::ifstream in(state / "logs" / "episodes.jsonl");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    const json e = json::parse(line);
    ASSERT_TRUE(e.contains("sumo")) << line;
    EXPECT_EQ(e["sumo"]["warmup_s"], 300.0) << line;  // the urban preset's, not SUMO's default 0
    EXPECT_EQ(e["sumo"]["seed"], 42) << line;         // sumo_seed of the preset, fixed policy
    EXPECT_EQ(e["seeds"]["traffic"], 42) << line;
    EXPECT_EQ(e["sumo"]["scenario"], kDefault.string()) << line;
    ++n;
  }
  EXPECT_EQ(n, 8);  // 2 tasks x N = 4
  std::ifstream tasks_in(state / "logs" / "tasks.jsonl");
  std::vector<json> tasks;
  while (std::getline(tasks_in, line)) tasks.push_back(json::parse(line));
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(tasks[0]["G"], tasks[0]["description"]["G"]);
  EXPECT_GE(tasks[0]["G"].get<int>(), 5);
  EXPECT_EQ(tasks[0]["description"]["mode"], "replay");
  EXPECT_TRUE(tasks[1]["G"].is_null()) << tasks[1].dump();
  EXPECT_FALSE(tasks[1]["description"].contains("G"));
  EXPECT_EQ(tasks[1]["description"]["penetration_rate"], 0.5);
  // Recorded traffic lies in the state's trace folder.
  EXPECT_TRUE(fs::is_directory(state / "traces"));
}
