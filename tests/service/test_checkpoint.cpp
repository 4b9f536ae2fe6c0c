// Checkpoints: versioned folders, the manifest as commit point, the experience store
// restored to exactly the checkpoint's files, verification and pruning.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/test_util.hpp"
#include "uabs/core/error.hpp"
#include "uabs/learn/experience_store.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/service/checkpoint.hpp"

namespace fs = std::filesystem;
using namespace uabs;
using namespace uabs::service;
using namespace uabs::runner;

namespace {

struct Fixture {
  ExperimentConfig config = loadExperimentConfig("toy", {"task.horizon_steps=20", "comps.meta_iterations=2"});
  std::unique_ptr<env::StateEncoder> encoder = makeConfiguredEncoder(config);
  std::unique_ptr<tasks::TaskStream> stream = makeTaskStream(config, {});

  std::unique_ptr<learn::Method> method(const fs::path& state) const {
    return learn::makeMethod(methodSetup(config, std::string("comps"), 0, encoder->dim(), state / "store"));
  }
  void runTask(learn::Method& m, int i) const {
    const auto task = stream->task(i);
    const auto traffic = task.traffic->make();
    env::UabsEnv env(task.params, *traffic);
    learn::TaskRun run;
    run.index = i;
    run.env = &env;
    run.encoder = encoder.get();
    run.episodes = 2;
    run.traffic_seed = [](int) { return 0; };
    const auto outcome = m.runTask(run);
    ASSERT_FALSE(outcome.aborted);
  }
};

}  // namespace

TEST(Checkpoint, WriteLoadRestoreAndPrune) {
  const auto state = test::freshDir("checkpoint");
  Fixture f;
  auto m = f.method(state);
  f.runTask(*m, 0);
  CheckpointInfo v1;
  v1.version = 1;
  v1.tasks_done = 1;
  v1.last_seq = 0;
  v1.last_attempt = "0.1";
  writeCheckpoint(state, *m, v1);
  const auto cur = currentCheckpoint(state);
  ASSERT_TRUE(cur);
  EXPECT_EQ(cur->version, 1);
  EXPECT_EQ(cur->tasks_done, 1);
  EXPECT_EQ(cur->last_attempt, "0.1");
  EXPECT_EQ(cur->store_files, 1);
  EXPECT_NO_THROW(verifyCheckpoint(*cur));
  const auto init1 = m->nextInitialisation();
  ASSERT_TRUE(init1);
  ASSERT_TRUE(checkpointInitialisation(*cur));
  EXPECT_EQ(*checkpointInitialisation(*cur), *init1);

  // A task that runs after the checkpoint changes the store and the method, then "crashes".
  f.runTask(*m, 1);
  EXPECT_EQ(learn::ExperienceStore(state / "store").size(), 2u);
  { std::ofstream(state / "store" / "task_000001.exp.tmp.999") << "partial"; }
  // Also an uncommitted next version left behind.
  fs::create_directories(state / "checkpoints" / "000002.tmp" / "method");

  restoreStore(state, cur);
  const learn::ExperienceStore restored(state / "store");
  EXPECT_EQ(restored.size(), 1u);
  EXPECT_TRUE(restored.contains(0));
  EXPECT_FALSE(fs::exists(state / "store" / "task_000001.exp.tmp.999"));
  auto fresh = f.method(state);
  loadCheckpoint(*cur, *fresh);
  ASSERT_TRUE(fresh->nextInitialisation());
  EXPECT_EQ(*fresh->nextInitialisation(), *init1);

  // Version 2 replaces version 1; pruning leaves only the current one.
  f.runTask(*fresh, 1);
  CheckpointInfo v2;
  v2.version = 2;
  v2.tasks_done = 2;
  writeCheckpoint(state, *fresh, v2);
  pruneCheckpoints(state, 2);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(state / "checkpoints")) left.push_back(e.path().filename().string());
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0], "000002");
  EXPECT_EQ(currentCheckpoint(state)->store_files, 2);
  // The checkpoint's store files are hard links: the working store rewriting a file
  // (atomic replace) leaves the checkpoint's copy as it was.
  const auto size_before = fs::file_size(state / "checkpoints" / "000002" / "store" / "task_000001.exp");
  f.runTask(*fresh, 1);
  EXPECT_EQ(fs::file_size(state / "checkpoints" / "000002" / "store" / "task_000001.exp"), size_before);
  EXPECT_NO_THROW(verifyCheckpoint(*currentCheckpoint(state)));
}

TEST(Checkpoint, BrokenManifestIsReportedWithTheFile) {
  const auto state = test::freshDir("checkpoint_broken");
  EXPECT_FALSE(currentCheckpoint(state));
  { std::ofstream(state / "checkpoint.json") << R"({"format":"uabs-checkpoint-1","version":3,"folder":"checkpoints/000003"})"; }
  try {
    currentCheckpoint(state);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("000003"), std::string::npos) << e.what();
  }
}
