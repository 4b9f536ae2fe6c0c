// Journal replay, torn tails, attempt ids; the state-folder lock.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "support/test_util.hpp"
#include "uabs/core/error.hpp"
#include "uabs/service/journal.hpp"
#include "uabs/service/state_lock.hpp"

namespace fs = std::filesystem;
using namespace uabs::service;

TEST(Journal, ReplaysTransitionsAndAttempts) {
  const auto dir = uabs::test::freshDir("journal_replay");
  {
    Journal j(dir / "journal.jsonl");
    TaskRecord r;
    r.seq = j.nextSeq();
    r.source = "spool";
    r.name = "a.json";
    j.queued(r);
    EXPECT_EQ(j.started(0, 0), "0.1");
    j.aborted(0, "crash", "crash");
    EXPECT_EQ(j.find(0)->status, TaskStatus::Queued);
    EXPECT_EQ(j.started(0, 0), "0.2");
    j.done(0, "0.2", 0, {{"mean_packets", 3}});
    TaskRecord g;
    g.seq = j.nextSeq();
    g.source = "generator";
    g.generator_index = 0;
    j.queued(g);
    j.started(1, 1);
    j.aborted(1, "sim", "simulation");
    j.failed(1, {{"message", "boom"}});
  }
  Journal j(dir / "journal.jsonl");
  ASSERT_NE(j.find(0), nullptr);
  EXPECT_EQ(j.find(0)->status, TaskStatus::Done);
  EXPECT_EQ(j.find(0)->completed_attempt, "0.2");
  EXPECT_EQ(j.find(0)->attempts, 2);
  EXPECT_EQ(j.find(1)->status, TaskStatus::Failed);
  EXPECT_EQ(j.find(1)->simulation_failures, 1);
  EXPECT_EQ(j.find(1)->failure.value("message", ""), "boom");
  EXPECT_EQ(j.nextSeq(), 2);
  EXPECT_EQ(j.generatorCount(), 1);
  EXPECT_EQ(j.doneCount(), 1);
  EXPECT_EQ(j.failedCount(), 1);
  EXPECT_THROW(j.queued(*j.find(0)), uabs::Error);
}

TEST(Journal, TornLastLineIsCutOnOpen) {
  const auto dir = uabs::test::freshDir("journal_torn");
  {
    Journal j(dir / "journal.jsonl");
    TaskRecord r;
    r.seq = 0;
    r.name = "a.json";
    j.queued(r);
    j.started(0, 0);
  }
  {
    std::ofstream out(dir / "journal.jsonl", std::ios::app);
    out << R"({"event":"done","seq":0,"attem)";  // a power loss mid-line
  }
  Journal j(dir / "journal.jsonl");
  EXPECT_EQ(j.find(0)->status, TaskStatus::Running);
  j.aborted(0, "restart", "crash");
  EXPECT_TRUE(uabs::test::everyLineParses(dir / "journal.jsonl"));
}

TEST(StateLock, SecondHolderIsRefusedAndKillReleases) {
  const auto dir = uabs::test::freshDir("lock");
  {
    StateLock a(dir);
    EXPECT_TRUE(StateLock::held(dir));
    try {
      StateLock b(dir);
      FAIL() << "second lock taken";
    } catch (const uabs::Error& e) {
      EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(std::to_string(::getpid())), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(StateLock::held(dir));
  // A child takes the lock and is killed -9: the kernel releases it.
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    StateLock c(dir);
    const char x = 'x';
    [[maybe_unused]] auto w = ::write(ready[1], &x, 1);
    ::pause();
    ::_exit(0);
  }
  char x = 0;
  ASSERT_EQ(::read(ready[0], &x, 1), 1);
  EXPECT_TRUE(StateLock::held(dir));
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  EXPECT_FALSE(StateLock::held(dir));
  StateLock again(dir);
}
