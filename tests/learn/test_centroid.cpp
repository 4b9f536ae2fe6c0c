// The centroid reference policy: it flies toward the centroid of the ground users in the
// area and hovers when there are none.

#include <gtest/gtest.h>

#include "support/toy_fixture.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace {

using namespace uabs;

/// Records the UABS position after reset and after every step.
class Track final : public env::StepObserver {
 public:
  void onReset(const env::UabsEnv& e) override { points.push_back(e.uabsPosition()); }
  void onStep(const env::UabsEnv& e, int, int, int) override { points.push_back(e.uabsPosition()); }
  std::vector<Vec2> points;
};

/// A ground user that barely moves: 10 cm at 1 mm/s.
traffic::ScriptedVehicle parked(const std::string& name, Vec2 at, int start_step = 1) {
  traffic::ScriptedVehicle v;
  v.name = name;
  v.path = {at, at + Vec2(0.1, 0.0)};  // 100 s to its end: present the whole episode
  v.speed_mps = 0.001;
  v.start_step = start_step;
  return v;
}

std::vector<Vec2> fly(const std::vector<traffic::ScriptedVehicle>& vehicles, int horizon) {
  env::TaskParams p = fixture::toyTaskParams();  // area [-20, 20] x [0, 40], start [20, 0], 1 m/s
  p.horizon_steps = horizon;
  traffic::ScriptedTraffic traffic(vehicles);
  env::UabsEnv e(p, traffic);
  const auto encoder = env::makeEncoder(fixture::toyEncoder());
  learn::MethodSetup s;
  s.method = "centroid";
  s.input_dim = encoder->dim();
  auto m = learn::makeMethod(s);
  Track track;
  learn::TaskRun run;
  run.env = &e;
  run.encoder = encoder.get();
  run.episodes = 1;
  run.traffic_seed = [](int) { return 0; };
  run.observer = &track;
  m->runTask(run);
  return track.points;
}

TEST(Centroid, IsARegisteredReference) {
  const learn::MethodInfo* m = learn::findMethod("centroid");
  ASSERT_NE(m, nullptr);
  EXPECT_FALSE(m->learns);
  EXPECT_FALSE(learn::isLearner("centroid"));
}

TEST(Centroid, FliesTowardTheGroundUsersAndStaysThere) {
  const Vec2 a(-15.0, 30.0), b(-5.0, 30.0);
  const Vec2 centroid = 0.5 * (a + b);
  const auto points = fly({parked("a", a), parked("b", b)}, 60);
  ASSERT_EQ(points.size(), 61u);
  // The users appear at step 1; from then on every step gets nearer by about v_u dt = 1 m
  // until the UABS is within one step of the centroid, where it stays.
  const double start = (points[1] - centroid).norm();
  ASSERT_GT(start, 30.0);
  bool arrived = false;
  for (std::size_t t = 2; t < points.size(); ++t) {
    const double before = (points[t - 1] - centroid).norm();
    const double now = (points[t] - centroid).norm();
    if (before > 1.0) {
      EXPECT_LT(now, before - 0.5) << "step " << t;
    } else {
      arrived = true;
      EXPECT_LE(now, 1.0) << "step " << t;
    }
  }
  EXPECT_TRUE(arrived);
}

TEST(Centroid, HoversWhenNoGroundUserIsInTheArea) {
  // Outside the area, and one that appears only after the episode.
  const auto points = fly({parked("far", Vec2(500.0, 500.0)), parked("late", Vec2(0.0, 20.0), 1000)}, 30);
  for (const auto& p : points) EXPECT_EQ(p, points.front());
}

}  // namespace
