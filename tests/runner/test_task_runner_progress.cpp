// The task runner times every episode under its method for the progress ETA: once all the
// work a Progress expects of a method has run through TaskRunner, nothing of it is left.
// (The runner once timed every method under one unnamed key, so the ETA priced the cheap
// pairs at the learners' meta-update and said minutes where seconds were left.)

#include <gtest/gtest.h>

#include <sstream>

#include "support/test_util.hpp"
#include "uabs/core/progress.hpp"
#include "uabs/runner/experiment_config.hpp"
#include "uabs/runner/setup.hpp"
#include "uabs/runner/task_runner.hpp"

namespace fs = std::filesystem;
using namespace uabs;
using namespace uabs::runner;

TEST(TaskRunnerProgress, TheEtaIsZeroWhenEveryExpectedEpisodeAndTaskEndRan) {
  const fs::path dir = test::freshDir("runner_progress");
  const ExperimentConfig config = loadExperimentConfig("toy", {"task.horizon_steps=20", "comps.meta_iterations=2"});
  const auto encoder = makeConfiguredEncoder(config);
  const auto stream = makeTaskStream(config, {});
  constexpr int kTasks = 3, kEpisodes = 4;
  std::ostringstream out;
  Progress progress("test", 2 * kTasks * kEpisodes, out, 1e9);
  for (const std::string name : {"comps", "hover"}) progress.expect(name, kTasks, kEpisodes, name == "comps");
  for (const std::string name : {"comps", "hover"}) {
    fs::create_directories(dir / name);
    auto method = learn::makeMethod(methodSetup(config, name, 0, encoder->dim(), dir / name / "store"));
    TaskRunnerOptions o;
    o.episodes_file = dir / name / "episodes.jsonl";
    o.context = LineContext{method->name(), 0, {}};
    o.episodes = kEpisodes;
    o.progress = &progress;
    TaskRunner runner(o);
    for (int i = 0; i < kTasks; ++i) ASSERT_FALSE(runner.run(*method, stream->task(i), *encoder, 0, name).aborted);
    if (name == "comps") {
      // Half the work is left, all of it hover's; the ETA is positive and not a lower bound.
      bool lower = true;
      EXPECT_GT(progress.secondsLeft(1.0, &lower), 0.0);
      EXPECT_FALSE(lower);
    }
  }
  EXPECT_EQ(progress.done(), static_cast<std::uint64_t>(2 * kTasks * kEpisodes));
  bool lower = true;
  EXPECT_EQ(progress.secondsLeft(1.0, &lower), 0.0);
  EXPECT_FALSE(lower);
  fs::remove_all(dir);
}
