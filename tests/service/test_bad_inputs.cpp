// The bad-input battery of `uabs serve` (issue 9): hostile and broken spool entries, each
// followed by a valid task. For every case the service stays up (exit 0, and again on a
// restart), the case is done or in failed/ with a reason naming the file and the field,
// the valid task after it is done, and nothing appears outside the state folder and the
// spool (the hostile cases point at a sentinel folder that must stay empty). Also the
// crash loop: a task that aborts the process fails with cause "crash" after --retries + 1
// attempts, and the queue moves on.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "service/process_util.hpp"
#include "support/test_util.hpp"
#include "uabs/core/config_fields.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/core/utf8.hpp"
#include "uabs/service/journal.hpp"
#include "uabs/service/spool.hpp"
#include "uabs/service/spool_guard.hpp"
#include "uabs/tasks/task_kinds.hpp"
#include "uabs/tasks/task_policy.hpp"
#include "uabs/traffic/net_version.hpp"

namespace fs = std::filesystem;
using namespace uabs;
using namespace uabs::service;
using namespace uabs::tasks;
using nlohmann::json;

namespace {

enum class Outcome { Done, Failed, DoneOrFailed, Left };

struct Case {
  std::string label;
  std::string name;                 ///< spool name (after storedSpoolName for the lookup)
  std::function<void(const fs::path& spool, const fs::path& sentinel)> make;
  Outcome outcome = Outcome::Failed;
  std::string field;                ///< expected "field" of the reason (failed)
  std::string words;                ///< expected in the reason's message (failed)
};

void writeRaw(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// Writes by the spool protocol (hidden temporary, rename).
std::function<void(const fs::path&, const fs::path&)> text(const std::string& name, const std::string& body) {
  return [name, body](const fs::path& spool, const fs::path&) { test::dropFile(spool, name, body); };
}

/// A body that names the sentinel folder (hostile output locations).
std::function<void(const fs::path&, const fs::path&)> aimed(const std::string& name,
                                                              const std::function<std::string(const std::string&)>& body) {
  return [name, body](const fs::path& spool, const fs::path& sentinel) {
    test::dropFile(spool, name, body(sentinel.string()));
  };
}

std::string sumoTask(const std::string& traffic_sumo) {
  return R"({"kind": "sumo", "scenario": ")" + std::string(UABS_SOURCE_DIR) +
         R"(/sumo_scenarios/default/default.sumocfg", "traffic": {"sumo": )" + traffic_sumo + "}}";
}

const TaskRecord* byName(const std::map<int, TaskRecord>& journal, const std::string& name) {
  for (const auto& [seq, r] : journal)
    if (r.name == name) return &r;
  return nullptr;
}

std::vector<std::string> serveArgs(const fs::path& state, const fs::path& spool, double settle) {
  return {"serve", "toy", "--state", state.string(), "--spool", spool.string(), "-N", "2", "--settle",
          std::to_string(settle), "--poll", "0.05", "--exit-when-idle", "--set", "task.horizon_steps=10", "--set",
          "comps.meta_iterations=1"};
}

std::vector<Case> battery() {
  const std::string toy = R"({"kind": "toy"})";
  const std::string long_name = std::string(236 - 5, 'L') + ".json";
  const std::string bad_name = std::string("name-\xff\xfe-latin\xe0.json");
  std::vector<Case> c;
  c.push_back({"invalid JSON", "invalid.json", text("invalid.json", R"({"kind": "toy", )"), Outcome::Failed, "",
               "not valid JSON"});
  c.push_back({"empty", "empty.json", text("empty.json", ""), Outcome::Failed, "", "not valid JSON"});
  c.push_back({"binary garbage", "garbage.json",
               text("garbage.json", std::string("\x00\x01\xff\xfe\x80{\x9c\"kind", 11) + std::string(200, '\x07')),
               Outcome::Failed, "", "not UTF-8"});
  c.push_back({"NaN", "nan.json", text("nan.json", R"({"kind": "toy", "task": {"p_msg": NaN}})"), Outcome::Failed, "",
               "not valid JSON"});
  c.push_back({"Infinity", "inf.json", text("inf.json", R"({"kind": "toy", "task": {"p_msg": Infinity}})"),
               Outcome::Failed, "", "not valid JSON"});
  c.push_back({"1e400", "huge.json", text("huge.json", R"({"kind": "toy", "task": {"uabs": {"speed_mps": 1e400}}})"),
               Outcome::Failed, "task.uabs.speed_mps", "out of range"});
  c.push_back({"50 MB", "big.json", text("big.json", "{\"kind\": \"toy\"" + std::string(50 << 20, ' ') + "}"),
               Outcome::Done, "", ""});
  c.push_back({"100k-level nesting", "deep.json",
               text("deep.json", "{\"kind\": \"toy\", \"deep\": " + std::string(100000, '[') + std::string(100000, ']') + "}"),
               Outcome::Failed, "deep", "unknown key"});
  c.push_back({"unknown key", "unknown.json", text("unknown.json", R"({"kind": "toy", "colour": "red"})"),
               Outcome::Failed, "colour", "unknown key"});
  c.push_back({"wrong type", "type.json", text("type.json", R"({"kind": "toy", "clockwise": "yes"})"), Outcome::Failed,
               "clockwise", ""});
  c.push_back({"out of range", "range.json",
               text("range.json", R"({"kind": "scripted", "vehicles": [{"path": [[0,0],[5,5]], "speed_mps": -2}]})"),
               Outcome::Failed, "vehicles[0].speed_mps", "> 0"});
  c.push_back({"one-point path", "onepoint.json",
               text("onepoint.json", R"({"kind": "scripted", "vehicles": [{"path": [[0,0]]}]})"), Outcome::Failed,
               "vehicles[0].path", "two points"});
  c.push_back({"unknown kind", "kind.json", text("kind.json", R"({"kind": "teleport"})"), Outcome::Failed, "kind",
               "unknown task kind"});
  c.push_back({"missing .sumocfg", "nocfg.json", text("nocfg.json", R"({"kind": "sumo", "scenario": "missing.sumocfg"})"),
               Outcome::Failed, "scenario", "no such file"});
  c.push_back({"malformed .sumocfg", "broken.sumocfg", text("broken.sumocfg", "<configuration><input><net-file value="),
               Outcome::Failed, "line 1", "malformed XML"});
  c.push_back({"invalid UTF-8 in a .sumocfg value", "latin1.sumocfg",
               text("latin1.sumocfg", "<configuration><input><net-file value=\"Citt\xe0.net.xml\"/></input></configuration>"),
               Outcome::Failed, "net-file (line 1)", "does not exist"});
  c.push_back({"garbage net", "garbagenet.json",
               [](const fs::path& spool, const fs::path&) {
                 writeRaw(spool / "garbage.net.xml", "this is not a net \x01\x02 <net");  // scenario data: left alone
                 test::dropFile(spool, "garbagenet.json", R"({"kind": "sumo", "scenario": "garbage.net.xml"})");
               },
               Outcome::Failed, "", "garbage.net.xml"});
  c.push_back({"net written by a newer SUMO that SUMO cannot load", "newnet.json",
               [](const fs::path& spool, const fs::path&) {
                 writeRaw(spool / "newer.net.xml", "<?xml version=\"1.0\"?>\n<net version=\"1.99\">\n<edge id=\"e\" function=\"x\">\n");
                 test::dropFile(spool, "newnet.json", R"({"kind": "sumo", "scenario": "newer.net.xml"})");
               },
               Outcome::Failed, "", "netconvert -s "});
  c.push_back({"garbage OSM", "garbage.osm.xml", text("garbage.osm.xml", "<osm><node id=\"x\" lat=\"no\"/>\xff"),
               Outcome::Failed, "", "garbage.osm.xml"});
  c.push_back({"hostile id ../", "id-dots.json",
               aimed("id-dots.json", [](const std::string& s) { return R"({"kind": "toy", "id": "../../)" + s + R"(/x"})"; }),
               Outcome::Done, "", ""});
  c.push_back({"hostile id NUL and control characters", "id-nul.json",
               text("id-nul.json", R"({"kind": "toy", "id": "a\u0000b\n\u001b[31mred"})"), Outcome::Done, "", ""});
  c.push_back({"hostile id very long", "id-long.json",
               text("id-long.json", R"({"kind": "toy", "id": ")" + std::string(20000, 'x') + "\"}"), Outcome::Done, "", ""});
  c.push_back({"invalid UTF-8 name", sanitizeUtf8(bad_name), text(bad_name, toy), Outcome::Done, "", ""});
  c.push_back({"invalid UTF-8 content", "latin1.json", text("latin1.json", "{\"kind\": \"toy\", \"id\": \"Citt\xe0\"}"),
               Outcome::Failed, "", "byte offset 27"});
  c.push_back({"invalid UTF-8 key", "latin1key.json", text("latin1key.json", "{\"kind\": \"toy\", \"\xff\": 1}"),
               Outcome::Failed, "", "not UTF-8"});
  c.push_back({"FIFO", "fifo.json", [](const fs::path& spool, const fs::path&) { ::mkfifo((spool / "fifo.json").c_str(), 0644); },
               Outcome::Failed, "", "FIFO"});
  c.push_back({"directory", "folder.json", [](const fs::path& spool, const fs::path&) { fs::create_directory(spool / "folder.json"); },
               Outcome::Left, "", ""});
  c.push_back({"unreadable (mode 000; root still reads it)", "unreadable.json",
               [toy](const fs::path& spool, const fs::path&) {
                 writeRaw(spool / ".unreadable.part", toy);
                 fs::permissions(spool / ".unreadable.part", fs::perms::none);
                 fs::rename(spool / ".unreadable.part", spool / "unreadable.json");
               },
               Outcome::DoneOrFailed, "", ""});
  c.push_back({"shell metacharacters in the scenario", "shell.json",
               aimed("shell.json", [](const std::string& s) {
                 return R"({"kind": "sumo", "scenario": "x; touch )" + s + R"(/pwned; $(touch )" + s + R"(/pwned2) `id`.sumocfg"})";
               }),
               Outcome::Failed, "scenario", "no such file"});
  c.push_back({"symbolic link", "link.json",
               [](const fs::path& spool, const fs::path& sentinel) {
                 writeRaw(sentinel.parent_path() / "target.json", R"({"kind": "toy"})");
                 fs::create_symlink(sentinel.parent_path() / "target.json", spool / "link.json");
               },
               Outcome::Failed, "", "symbolic link"});
  c.push_back({"dangling symbolic link", "dangling.json",
               [](const fs::path& spool, const fs::path&) { fs::create_symlink("/nonexistent/x.json", spool / "dangling.json"); },
               Outcome::Failed, "", "symbolic link"});
  c.push_back({"operator-only: binary", "binary.json",
               aimed("binary.json", [](const std::string& s) { return sumoTask(R"({"backend": "traci", "binary": ")" + s + R"(/evil"})"); }),
               Outcome::Failed, "traffic.sumo.binary", "only the operator"});
  c.push_back({"operator-only: output_dir", "outdir.json",
               aimed("outdir.json", [](const std::string& s) { return sumoTask(R"({"output_dir": ")" + s + R"("})"); }),
               Outcome::Failed, "traffic.sumo.output_dir", "only the operator"});
  c.push_back({"operator-only: extra_args", "extra.json",
               aimed("extra.json", [](const std::string& s) { return sumoTask(R"({"extra_args": ["--fcd-output", ")" + s + R"(/fcd.xml"]})"); }),
               Outcome::Failed, "traffic.sumo.extra_args", "only the operator"});
  c.push_back({"operator-only: screenshot_dir", "shots.json",
               aimed("shots.json", [](const std::string& s) { return sumoTask(R"({"gui": {"screenshot_dir": ")" + s + R"("}})"); }),
               Outcome::Failed, "traffic.sumo.gui.screenshot_dir", "only the operator"});
  c.push_back({"operator-only: trace_dir", "traces.json",
               aimed("traces.json",
                     [](const std::string& s) {
                       return R"({"kind": "sumo", "scenario": ")" + std::string(UABS_SOURCE_DIR) +
                              R"(/sumo_scenarios/default/default.sumocfg", "traffic": {"mode": "replay", "trace_dir": ")" + s + R"("}})";
                     }),
               Outcome::Failed, "traffic.trace_dir", "only the operator"});
  c.push_back({"236-character name", storedSpoolName(long_name), text(long_name, toy), Outcome::Done, "", ""});
  c.push_back({"start step after the horizon", "late.json",
               text("late.json", R"({"kind": "scripted", "vehicles": [{"path": [[0,0],[5,5]], "start_step": 999}]})"),
               Outcome::Failed, "vehicles[0].start_step", "horizon_steps"});
  return c;
}

}  // namespace

TEST(BadInputs, EveryHostileSpoolEntryFailsCleanlyAndTheServiceGoesOn) {
  const auto root = test::freshDir("bad_inputs");
  const fs::path state = root / "state", spool = root / "spool", sentinel = root / "sentinel";
  fs::create_directories(spool);
  fs::create_directories(sentinel);
  const auto cases = battery();
  for (std::size_t k = 0; k < cases.size(); ++k) {
    cases[k].make(spool, sentinel);
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
    test::dropFile(spool, "ok-" + std::to_string(k) + ".json", R"({"kind": "toy", "id": "ok"})");
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
  }
  // A user's file named like a taken one: never a task (dot files are not task files).
  test::dropFile(spool, ".uabs-taken-000900-user.json", R"({"kind": "toy"})");
  // A slow writer that writes straight under the final name (against the protocol) while
  // the service starts: --exit-when-idle waits for it to settle, then takes it whole.
  std::thread slow([&] {
    std::ofstream out(spool / "slow.json", std::ios::binary);
    for (const char* part : {"{\"kind\"", ": \"to", "y\", \"id\"", ": \"slow\"", "}"}) {
      out << part << std::flush;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  });

  auto run = test::spawnUabs(serveArgs(state, spool, 0.6), root / "run.log");
  const int rc = test::waitExit(run, 150.0);
  slow.join();
  ASSERT_EQ(rc, 0) << run.output().substr(0, 20000);

  const auto journal = replayJournal(state / "journal.jsonl");
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    SCOPED_TRACE(c.label);
    const TaskRecord* ok = byName(journal, "ok-" + std::to_string(k) + ".json");
    ASSERT_NE(ok, nullptr);
    EXPECT_EQ(ok->status, TaskStatus::Done) << "the valid task after it";
    const TaskRecord* r = byName(journal, c.name);
    if (c.outcome == Outcome::Left) {
      EXPECT_EQ(r, nullptr);
      EXPECT_TRUE(fs::exists(spool / c.name));
      continue;
    }
    ASSERT_NE(r, nullptr) << "not taken: " << c.name;
    const std::string base = seqName(r->seq, r->name);
    if (c.outcome == Outcome::Done) {
      EXPECT_EQ(r->status, TaskStatus::Done) << r->failure.dump();
      EXPECT_TRUE(fs::exists(state / "tasks" / base));
      continue;
    }
    if (c.outcome == Outcome::DoneOrFailed) {
      EXPECT_TRUE(r->status == TaskStatus::Done || r->status == TaskStatus::Failed);
      continue;
    }
    ASSERT_EQ(r->status, TaskStatus::Failed);
    const fs::path reason_file = state / "failed" / (base + ".reason.json");
    ASSERT_TRUE(fs::exists(reason_file));
    const json reason = json::parse(readFile(reason_file));
    EXPECT_EQ(reason["name"], c.name);
    EXPECT_EQ(reason["field"], c.field) << reason.dump(2);
    EXPECT_EQ(reason["file"], (spool / c.name).string()) << "names the file";
    const std::string message = reason["message"];
    EXPECT_NE(message.find(c.words), std::string::npos) << message;
    struct stat st {};
    EXPECT_EQ(::lstat((state / "failed" / base).c_str(), &st), 0) << "failed/ keeps the entry";
  }

  // failed/ keeps the link, never a copy of its target.
  const TaskRecord* link = byName(journal, "link.json");
  ASSERT_NE(link, nullptr);
  EXPECT_TRUE(fs::is_symlink(state / "failed" / seqName(link->seq, "link.json")));
  // The name that is not UTF-8 is flagged, and every log line parses.
  bool flagged = false;
  for (const auto& j : test::readJsonl(state / "journal.jsonl"))
    flagged |= j.value("event", "") == "queued" && j.contains("name_utf8") && j["name_utf8"] == false;
  EXPECT_TRUE(flagged);
  for (const auto& f : {state / "journal.jsonl", state / "logs" / "tasks.jsonl", state / "logs" / "episodes.jsonl"}) {
    std::string bad;
    EXPECT_TRUE(test::everyLineParses(f, &bad)) << bad;
  }
  // Every stored name fits: the long one was shortened.
  for (const auto& [seq, r] : journal) EXPECT_LE(r.name.size(), kMaxStoredName) << r.name;
  // The slow writer's file was waited for and ran whole.
  const TaskRecord* slow_task = byName(journal, "slow.json");
  ASSERT_NE(slow_task, nullptr);
  EXPECT_EQ(slow_task->status, TaskStatus::Done) << slow_task->failure.dump();
  // The user's ".uabs-taken-" file is left alone and the numbers do not jump.
  EXPECT_TRUE(fs::exists(spool / ".uabs-taken-000900-user.json"));
  int max_seq = -1;
  for (const auto& [seq, r] : journal) max_seq = std::max(max_seq, seq);
  EXPECT_EQ(max_seq + 1, static_cast<int>(journal.size()));
  EXPECT_LT(max_seq, 900);

  // Nothing outside the state folder and the spool.
  for (const auto& e : fs::directory_iterator(sentinel)) ADD_FAILURE() << "written outside: " << e.path();
  std::set<std::string> top;
  for (const auto& e : fs::directory_iterator(root)) top.insert(e.path().filename().string());
  EXPECT_EQ(top, (std::set<std::string>{"state", "spool", "sentinel", "target.json", "run.log"}));

  // A restart is alive too, and changes nothing (the user's file still ignored).
  auto again = test::spawnUabs(serveArgs(state, spool, 0.0), root / "run2.log");
  ASSERT_EQ(test::waitExit(again, 60.0), 0) << again.output();
  EXPECT_EQ(replayJournal(state / "journal.jsonl").size(), journal.size());
  EXPECT_NE(again.output().find("not taken by this service"), std::string::npos) << again.output();
}

TEST(BadInputs, ATaskThatAbortsTheProcessFailsWithCauseCrashAfterRetriesPlusOneAttempts) {
  const auto root = test::freshDir("crash_loop");
  const fs::path state = root / "state", spool = root / "spool";
  fs::create_directories(spool);
  test::dropFile(spool, "crash.json", R"({"kind": "toy", "id": "crasher"})");
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  test::dropFile(spool, "after.json", R"({"kind": "toy", "id": "after"})");
  ::setenv("UABS_TEST_ABORT_TASK", "crash.json", 1);
  std::vector<int> codes;
  auto args = serveArgs(state, spool, 0.0);
  args.insert(args.end(), {"--retries", "2"});
  for (int run = 0; run < 6; ++run) {
    auto child = test::spawnUabs(args, root / ("run" + std::to_string(run) + ".log"));
    codes.push_back(test::waitExit(child, 60.0));
    if (codes.back() == 0) break;
  }
  ::unsetenv("UABS_TEST_ABORT_TASK");
  // Three runs die in the task (retries 2 + 1 attempts); the fourth fails it and goes on.
  EXPECT_EQ(codes, (std::vector<int>{128 + SIGABRT, 128 + SIGABRT, 128 + SIGABRT, 0}));
  const auto journal = replayJournal(state / "journal.jsonl");
  const TaskRecord* crash = byName(journal, "crash.json");
  const TaskRecord* after = byName(journal, "after.json");
  ASSERT_NE(crash, nullptr);
  ASSERT_NE(after, nullptr);
  EXPECT_EQ(crash->status, TaskStatus::Failed);
  EXPECT_EQ(crash->attempts, 3);
  EXPECT_EQ(crash->crashes, 3);
  EXPECT_EQ(after->status, TaskStatus::Done);
  const json reason = json::parse(readFile(state / "failed" / (seqName(crash->seq, "crash.json") + ".reason.json")));
  EXPECT_EQ(reason["cause"], "crash");
  EXPECT_EQ(reason["attempts"], 3);
  // The service's own log lines before the last crash are quoted (here: the test abort).
  ASSERT_TRUE(reason["logs"].is_array());
  ASSERT_FALSE(reason["logs"].empty()) << reason.dump(2);
  EXPECT_NE(reason["logs"].back().dump().find("UABS_TEST_ABORT_TASK"), std::string::npos) << reason.dump(2);
  EXPECT_TRUE(fs::exists(state / "failed" / seqName(crash->seq, "crash.json")));
  EXPECT_TRUE(fs::exists(state / "tasks" / seqName(after->seq, "after.json")));
}

TEST(BadInputs, Utf8AndStoredNames) {
  EXPECT_FALSE(invalidUtf8Offset("Città ok \xF0\x9F\x9A\x81"));
  EXPECT_EQ(invalidUtf8Offset("ab\xe0"), std::optional<std::size_t>(2));
  EXPECT_EQ(invalidUtf8Offset("\xC0\xAF"), std::optional<std::size_t>(0));      // overlong
  EXPECT_EQ(invalidUtf8Offset("x\xED\xA0\x80"), std::optional<std::size_t>(1));  // surrogate
  EXPECT_EQ(sanitizeUtf8("a\xffz"), "a\xEF\xBF\xBDz");
  config::Json note;
  const std::string s = storedSpoolName("bad\xff.json", &note);
  EXPECT_TRUE(isValidUtf8(s));
  EXPECT_EQ(note["name_utf8"], false);
  EXPECT_EQ(note["original_name"], "bad\\xFF.json");
  const std::string long_name = std::string(250, 'y') + ".osm.xml.gz";
  const std::string a = storedSpoolName(long_name);
  EXPECT_LE(a.size(), kMaxStoredName);
  EXPECT_EQ(a, storedSpoolName(long_name));  // deterministic
  EXPECT_NE(a, storedSpoolName(std::string(251, 'y') + ".osm.xml.gz"));
  EXPECT_TRUE(endsWith(a, ".osm.xml.gz"));
  EXPECT_EQ(storedSpoolName("plain.json"), "plain.json");
  // A dump of a value with invalid bytes never throws.
  EXPECT_NO_THROW(safeDump(config::Json{{"x", std::string("\xff")}}));
}

TEST(BadInputs, NumberOutOfRangeNamesTheField) {
  try {
    config::parseJson(R"({"a": {"b": [1, {"c": 1e400}]}})", "f.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "f.json");
    EXPECT_EQ(e.key(), "a.b[1].c");
  }
}

TEST(BadInputs, OperatorOnlyFields) {
  EXPECT_NO_THROW(rejectOperatorOnlyFields(json::parse(R"({"traffic": {"sumo": {"backend": "traci"}}})"), "a.json"));
  EXPECT_NO_THROW(
      rejectOperatorOnlyFields(json::parse(R"({"traffic": {"sumo": {"output_additionals": "drop"}}})"), "a.json"));
  for (const char* body : {R"({"traffic": {"sumo": {"binary": "x"}}})", R"({"traffic": {"sumo": {"extra_args": ["--a"]}}})",
                           R"({"traffic": {"trace_dir": "/tmp"}})", R"({"traffic": {"sumo": {"output_additionals": "keep"}}})",
                           R"({"traffic": {"sumo": {"gui": {"settings_file": "/tmp/x"}}}})"}) {
    EXPECT_THROW(rejectOperatorOnlyFields(json::parse(body), "a.json"), ConfigError) << body;
  }
}

TEST(BadInputs, NetWrittenByANewerSumoGetsAWarningWithTheFix) {
  const auto dir = test::freshDir("net_version");
  writeRaw(dir / "new.net.xml", "<?xml version=\"1.0\"?>\n<net version=\"1.20\" junctionCornerDetail=\"5\">\n</net>\n");
  writeRaw(dir / "old.net.xml", "<?xml version=\"1.0\"?>\n<net version=\"1.9\">\n</net>\n");
  EXPECT_EQ(traffic::netFileVersion((dir / "new.net.xml").string()).value_or(""), "1.20");
  traffic::SumoConfig c;
  c.net_file = (dir / "new.net.xml").string();
  const auto w = traffic::newerNetWarning(c);
  ASSERT_TRUE(w);
  EXPECT_NE(w->find("netconvert -s " + c.net_file + " -o "), std::string::npos) << *w;
  c.net_file = (dir / "old.net.xml").string();
  EXPECT_FALSE(traffic::newerNetWarning(c));
  // The bundled scenario (gzipped, through its .sumocfg) is not newer than the installed SUMO.
  traffic::SumoConfig d;
  d.sumocfg = std::string(UABS_SOURCE_DIR) + "/sumo_scenarios/default/default.sumocfg";
  EXPECT_TRUE(traffic::configuredNet(d));
  EXPECT_TRUE(traffic::netFileVersion(*traffic::configuredNet(d)));
  EXPECT_FALSE(traffic::newerNetWarning(d));
}

TEST(BadInputs, MoveAcrossFileSystemsKeepsTheLinkNotItsTarget) {
  const fs::path other = fs::path("/dev/shm") / ("uabs_move_" + std::to_string(::getpid()));
  std::error_code ec;
  fs::create_directories(other, ec);
  const auto here = test::freshDir("move_link");
  struct stat a {}, b {};
  if (ec || ::stat(other.c_str(), &a) != 0 || ::stat(here.c_str(), &b) != 0 || a.st_dev == b.st_dev)
    GTEST_SKIP() << "no second file system at /dev/shm";
  writeRaw(here / "secret.txt", "secret");
  fs::create_symlink(here / "secret.txt", other / "link.json");
  ::mkfifo((other / "fifo.json").c_str(), 0600);
  moveFile(other / "link.json", here / "failed" / "link.json");
  moveFile(other / "fifo.json", here / "failed" / "fifo.json");
  EXPECT_TRUE(fs::is_symlink(here / "failed" / "link.json"));
  EXPECT_EQ(fs::read_symlink(here / "failed" / "link.json"), here / "secret.txt");
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(here / "failed" / "fifo.json")));
  EXPECT_FALSE(entryExists(other / "link.json"));
  EXPECT_FALSE(entryExists(other / "fifo.json"));
  fs::remove_all(other, ec);
}

TEST(BadInputs, TemporariesOfAKilledServiceAreRemovedAtStartUp) {
  const auto root = test::freshDir("stale_tmp");
  const fs::path state = root / "state", spool = root / "spool";
  fs::create_directories(spool);
  auto first = test::spawnUabs(serveArgs(state, spool, 0.0), root / "run1.log");
  ASSERT_EQ(test::waitExit(first, 60.0), 0) << first.output();
  // As a kill in the middle of atomic writes leaves them (pid 2^22 + 1 is above pid_max's
  // default, so never alive), and a cross-device move cut short.
  const std::string dead = std::to_string((1 << 22) + 1);
  const std::vector<fs::path> stale = {state / ("checkpoint.json.tmp." + dead), state / ("service.json.tmp." + dead),
                                       state / "failed" / ("000007-a.json.reason.json.tmp." + dead),
                                       state / "tasks" / "000003-b.json.tmp"};
  for (const auto& f : stale) writeRaw(f, "{");
  // A failed task file that merely looks like one stays.
  const fs::path user = state / "failed" / ("000008-notes.tmp." + dead);
  writeRaw(user, "x");
  auto second = test::spawnUabs(serveArgs(state, spool, 0.0), root / "run2.log");
  ASSERT_EQ(test::waitExit(second, 60.0), 0) << second.output();
  for (const auto& f : stale) EXPECT_FALSE(fs::exists(f)) << f;
  EXPECT_TRUE(fs::exists(user));
}
