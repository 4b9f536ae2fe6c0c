#include <gtest/gtest.h>

#include <cmath>

#include "uabs/core/rng.hpp"
#include "uabs/env/action.hpp"

namespace {

using namespace uabs::env;

TEST(Action, NineActionsHoverFirstThenThePapersOrder) {
  EXPECT_EQ(kNumActions, 9);
  EXPECT_EQ(actionDirection(0), (std::array<int, 2>{0, 0}));
  EXPECT_EQ(actionDirection(static_cast<int>(Action::Left)), (std::array<int, 2>{-1, 0}));
  EXPECT_EQ(actionDirection(static_cast<int>(Action::Up)), (std::array<int, 2>{0, 1}));
  EXPECT_EQ(actionDirection(static_cast<int>(Action::DownLeft)), (std::array<int, 2>{-1, -1}));
  EXPECT_STREQ(actionName(static_cast<int>(Action::UpRight)), "up_right");
}

TEST(Action, UnitSpeedKeepsEveryMoveAtVuDt) {
  for (int a = 1; a < kNumActions; ++a) {
    EXPECT_NEAR(displacement(a, 20.0, 1.0, DiagonalStep::UnitSpeed).norm(), 20.0, 1e-12) << actionName(a);
    const double per_axis = displacement(a, 20.0, 1.0, DiagonalStep::PerAxis).norm();
    const bool diag = actionDirection(a)[0] != 0 && actionDirection(a)[1] != 0;
    EXPECT_NEAR(per_axis, diag ? 20.0 * std::sqrt(2.0) : 20.0, 1e-12);
  }
  EXPECT_EQ(displacement(0, 20.0, 1.0, DiagonalStep::UnitSpeed).norm(), 0.0);
}

TEST(Action, TheUabsNeverLeavesTheArea) {
  const uabs::Area area{0.0, 0.0, 40.0, 40.0};
  uabs::Rng rng(2);
  uabs::Vec2 p(20.0, 0.0);
  for (int t = 0; t < 5000; ++t) {
    p = moveUabs(p, static_cast<int>(rng.uniformInt(9)), 3.0, 1.0, DiagonalStep::UnitSpeed, area);
    ASSERT_TRUE(area.contains(p)) << p.transpose();
  }
  // Pushing into a wall slides along it.
  const uabs::Vec2 q = moveUabs({20.0, 0.0}, static_cast<int>(Action::DownLeft), 1.0, 1.0, DiagonalStep::PerAxis, area);
  EXPECT_DOUBLE_EQ(q.x(), 19.0);
  EXPECT_DOUBLE_EQ(q.y(), 0.0);
}

}  // namespace
