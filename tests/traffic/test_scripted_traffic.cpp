// ScriptedTraffic: the paper's traffic pattern without a simulator (Section II-A).

#include <gtest/gtest.h>

#include "uabs/core/error.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace uabs::traffic {
namespace {

const GroundVehicle* find(const VehicleFrame& f, VehicleId id) {
  for (const auto& v : f)
    if (v.id == id) return &v;
  return nullptr;
}

TEST(ScriptedTraffic, VehiclesStartAtTheirStartStep) {
  ScriptedTraffic s({{"a", {{0, 0}, {10, 0}}, 1.0, 1}, {"b", {{0, 0}, {10, 0}}, 1.0, 3}});
  s.reset(0);
  EXPECT_EQ(s.time(), 0);
  EXPECT_TRUE(s.vehicles().empty());  // t < t_g for both
  s.step();                           // t = 1
  ASSERT_EQ(s.vehicles().size(), 1u);
  EXPECT_EQ(s.name(s.vehicles()[0].id), "a");
  EXPECT_EQ(s.vehicles()[0].position, Vec2(0, 0));  // at the start of its path at t_g
  s.step();
  s.step();  // t = 3
  ASSERT_EQ(s.vehicles().size(), 2u);
  EXPECT_EQ(find(s.vehicles(), 1)->position, Vec2(0, 0));
  EXPECT_EQ(find(s.vehicles(), 0)->position, Vec2(2, 0));
}

TEST(ScriptedTraffic, FollowsAPiecewiseLinearPathAtConstantSpeed) {
  // An L-shaped path: 10 m east then 10 m north, 4 m per step.
  ScriptedTraffic s({{"a", {{0, 0}, {10, 0}, {10, 10}}, 4.0, 0}});
  s.reset(0);
  const std::vector<Vec2> expected{{0, 0}, {4, 0}, {8, 0}, {10, 2}, {10, 6}, {10, 10}};
  for (std::size_t t = 0; t < expected.size(); ++t) {
    ASSERT_EQ(s.vehicles().size(), 1u) << "t=" << t;
    EXPECT_NEAR(s.vehicles()[0].position.x(), expected[t].x(), 1e-12) << "t=" << t;
    EXPECT_NEAR(s.vehicles()[0].position.y(), expected[t].y(), 1e-12) << "t=" << t;
    s.step();
  }
  EXPECT_DOUBLE_EQ(pathLength({{0, 0}, {10, 0}, {10, 10}}), 20.0);
  EXPECT_EQ(pointAlong({{0, 0}, {10, 0}}, -1.0), Vec2(0, 0));
  EXPECT_EQ(pointAlong({{0, 0}, {10, 0}}, 99.0), Vec2(10, 0));
}

TEST(ScriptedTraffic, VehicleLeavesAtTheEndOfItsPath) {
  ScriptedTraffic s({{"a", {{0, 0}, {3, 0}}, 1.0, 1}});
  s.reset(0);
  for (int t = 1; t <= 4; ++t) {  // t_g = 1 .. T_g = 4 (3 m at 1 m per step)
    s.step();
    ASSERT_EQ(s.vehicles().size(), 1u) << "t=" << t;
  }
  EXPECT_EQ(s.vehicles()[0].position, Vec2(3, 0));  // exactly at its end point at T_g
  s.step();
  EXPECT_TRUE(s.vehicles().empty()) << "gone after T_g";
  s.reset(0);  // a new episode starts over
  s.step();
  EXPECT_EQ(s.vehicles().size(), 1u);
}

TEST(ScriptedTraffic, StepLengthScalesTheDistance) {
  ScriptedTraffic s({{"a", {{0, 0}, {100, 0}}, 2.0, 0}}, 0.5);
  s.reset(0);
  s.step();
  EXPECT_EQ(s.vehicles()[0].position, Vec2(1, 0));
  EXPECT_DOUBLE_EQ(s.stepLength(), 0.5);
  EXPECT_TRUE(s.deterministic());
}

TEST(ScriptedTraffic, RejectsBadPatterns) {
  EXPECT_THROW(ScriptedTraffic({{"a", {{0, 0}}, 1.0, 1}}), Error);
  EXPECT_THROW(ScriptedTraffic({{"a", {{0, 0}, {1, 0}}, 0.0, 1}}), Error);
  EXPECT_THROW(ScriptedTraffic({{"a", {{0, 0}, {1, 0}}, 1.0, -1}}), Error);
  EXPECT_THROW(ScriptedTraffic({}, 0.0), Error);
}

TEST(ScriptedTraffic, HasNoLiveView) {
  ScriptedTraffic s({{"a", {{0, 0}, {1, 0}}, 1.0, 1}});
  EXPECT_EQ(s.liveView(), nullptr);
}

}  // namespace
}  // namespace uabs::traffic
