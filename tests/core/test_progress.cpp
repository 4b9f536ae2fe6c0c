// The progress ETA counts the work after each task (CoMPS's meta-update), not only the
// episodes (issue 9, item 15: the quickstart showed "ETA 2m" at 8 % and took 14 minutes).

#include <gtest/gtest.h>

#include <sstream>

#include "uabs/core/progress.hpp"

using uabs::Progress;

namespace {

// One method, K = 10 tasks of N = 10 episodes: 0.1 s per episode, and a 5 s meta-update
// after every task. Feeds the first `tasks` tasks (one worker) and returns the worker time.
double feed(Progress& p, int tasks) {
  double worker = 0;
  for (int i = 0; i < tasks; ++i)
    for (int n = 0; n < 10; ++n) {
      double gap = -1;  // the very first episode: no time since a previous one
      if (i > 0 || n > 0) gap = n == 0 ? 5.0 + 0.1 : 0.1;
      if (gap > 0) worker += gap;
      p.advance("", "comps", gap, n == 0);
    }
  return worker;
}

}  // namespace

TEST(Progress, EtaCountsTheMetaUpdateAfterEachTask) {
  std::ostringstream out;
  Progress p("test", 100, out, 1e9);
  p.expect("comps", 10, 10);
  const double worker = feed(p, 3);  // 30 episodes, two meta-updates measured
  bool lower = true;
  const double left = p.secondsLeft(worker, &lower);
  // Left: 70 episodes x 0.1 s + 7 meta-updates x 5 s = 42 s (a rate of episodes alone
  // would say 70 / (30 / 12.9) = 30 s).
  EXPECT_FALSE(lower);
  EXPECT_NEAR(left, 42.0, 1.0);
}

TEST(Progress, EtaIsALowerBoundUntilAMetaUpdateWasMeasured) {
  std::ostringstream out;
  Progress p("test", 100, out, 0.0);
  p.expect("comps", 10, 10);
  feed(p, 1);  // the first task's episodes only
  bool lower = false;
  p.secondsLeft(0.9, &lower);
  EXPECT_TRUE(lower);
  EXPECT_NE(out.str().find("ETA >"), std::string::npos) << out.str();
}

TEST(Progress, WithoutExpectationsTheEtaIsTheEpisodeRate) {
  std::ostringstream out;
  Progress p("test", 100, out, 1e9);
  p.advance(25, "");
  bool lower = true;
  EXPECT_NEAR(p.secondsLeft(10.0, &lower), 30.0, 1e-9);
  EXPECT_FALSE(lower);
}
