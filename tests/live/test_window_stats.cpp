// The live loop's per-window measurements (src/live/window_stats.hpp): the abrupt-change
// test that starts a window early, and the latency quantiles of the logs.

#include <gtest/gtest.h>

#include "window_stats.hpp"

namespace uabs::live {
namespace {

WindowStats users(const std::vector<int>& counts) {
  WindowStats s;
  for (int g : counts) s.step(0.001, g);
  return s;
}

std::vector<int> repeat(int g, int n) { return std::vector<int>(static_cast<std::size_t>(n), g); }

std::vector<int> concat(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(WindowStats, ASustainedDoublingOfTheGroundUsersIsAbrupt) {
  EXPECT_TRUE(users(concat(repeat(10, 60), repeat(21, 30))).abrupt(2.0, 5));
  EXPECT_TRUE(users(concat(repeat(20, 60), repeat(9, 30))).abrupt(2.0, 5));  // halving
  EXPECT_FALSE(users(concat(repeat(10, 60), repeat(19, 30))).abrupt(2.0, 5));
}

TEST(WindowStats, AOneStepSpikeOrAFewVehiclesAreNot) {
  auto spike = concat(repeat(10, 80), {40});
  spike = concat(spike, repeat(10, 9));
  EXPECT_FALSE(users(spike).abrupt(2.0, 5));
  EXPECT_FALSE(users(concat(repeat(1, 60), repeat(4, 30))).abrupt(2.0, 5));  // 1 -> 4: below min_users
  EXPECT_TRUE(users(concat(repeat(1, 60), repeat(4, 30))).abrupt(2.0, 3));
}

TEST(WindowStats, NeedsTwiceTheRecentSpanOfSteps) {
  EXPECT_FALSE(users(concat(repeat(10, 29), repeat(30, 30))).abrupt(2.0, 5));
  EXPECT_TRUE(users(concat(repeat(10, 30), repeat(30, 30))).abrupt(2.0, 5));
}

TEST(WindowStats, LatencyQuantilesAndUsers) {
  WindowStats s;
  for (int k = 1; k <= 100; ++k) s.step(k * 1e-3, k % 7);
  const auto j = s.latencyJson();
  EXPECT_DOUBLE_EQ(j["median"].get<double>(), 50.0);  // element 49 of 1..100 ms
  EXPECT_DOUBLE_EQ(j["p99"].get<double>(), 99.0);
  EXPECT_DOUBLE_EQ(j["max"].get<double>(), 100.0);
  EXPECT_EQ(s.usersJson()["min"].get<int>(), 0);
  EXPECT_EQ(s.usersJson()["max"].get<int>(), 6);
}

}  // namespace
}  // namespace uabs::live
