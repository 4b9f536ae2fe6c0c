// The fleet forms of the reference policies (learn/fleet_references.hpp): with U = 1 the
// one-UABS policies bit for bit; greedy's later UABS go to the users the earlier ones do
// not cover; centroid's k-means by hand; hover never moves; greedy and centroid keep
// fleet.min_separation without the world having to hold a move.

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "env/fleet_support.hpp"
#include "uabs/core/error.hpp"
#include "uabs/env/experience.hpp"
#include "uabs/env/fleet_env.hpp"
#include "uabs/env/fleet_episode.hpp"
#include "uabs/learn/fleet_references.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace {

using namespace uabs;
using fleet_test::StillTraffic;

std::unique_ptr<env::Actor> oneUabsActor(const std::string& name, int input_dim) {
  learn::MethodSetup s;
  s.method = name;
  s.input_dim = input_dim;
  return learn::makeMethod(s)->makeActor(nullptr, false);
}

void expectSameExperience(const env::Experience& f, const env::Experience& e, const std::string& name) {
  SCOPED_TRACE(name);
  EXPECT_EQ(f.states, e.states);
  EXPECT_EQ(f.actions, e.actions);
  EXPECT_EQ(f.rewards, e.rewards);
  EXPECT_EQ(f.behaviour, e.behaviour);
  EXPECT_EQ(f.trajectory, e.trajectory);
  EXPECT_EQ(f.packets_made, e.packets_made);
  EXPECT_EQ(f.packets_deliverable, e.packets_deliverable);
  EXPECT_EQ(f.vehicle_steps, e.vehicle_steps);
  EXPECT_EQ(f.covered_steps, e.covered_steps);
}

// U = 1: the same task as a FleetEnv of one UABS (runFleetEpisode, the fleet form) and as
// UabsEnv (runEpisode, the one-UABS actor of the method registry), for two radio modes.
TEST(FleetReferences, OneUabsChoosesWhatTheOneUabsPolicyChooses) {
  for (const auto los : {radio::LosMode::Draw, radio::LosMode::Mean}) {
    env::TaskParams p = fleet_test::fleetParams(400);
    p.radio.los_mode = los;
    const auto gues = fleet_test::randomGues(7, 25, p.area, 200);
    const auto enc = env::makeEncoder(env::EncoderConfig{});
    for (const auto& name : learn::fleetReferenceNames()) {
      traffic::ScriptedTraffic a(gues), b(gues);
      env::UabsEnv single(p, a);
      env::FleetEnv fleet(p, b);
      const auto actor = oneUabsActor(name, enc->dim());
      const auto fleet_actor = learn::makeFleetReference(name);
      const env::Experience e = env::runEpisode(single, *enc, *actor, {4, 0, 6});
      const std::vector<env::Experience> f = env::runFleetEpisode(fleet, *enc, *fleet_actor, {4, 0, 6});
      ASSERT_EQ(f.size(), 1u);
      expectSameExperience(f[0], e, name);
      const bool moves = std::any_of(e.actions.begin(), e.actions.end(), [](int x) { return x != 0; });
      EXPECT_EQ(moves, name != "hover") << name;  // the comparison is not between two hovering UABS
    }
  }
}

TEST(FleetReferences, UnknownNameIsAConfigErrorNamingIt) {
  EXPECT_TRUE(learn::isFleetReference("greedy"));
  EXPECT_FALSE(learn::isFleetReference("comps"));
  try {
    learn::makeFleetReference("comps");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("\"comps\""), std::string::npos) << e.what();
  }
}

TEST(FleetReferences, HoverNeverMoves) {
  env::TaskParams p = fleet_test::fleetParams(200);
  p.fleet.size = 3;
  p.fleet.starts = {{100.0, 100.0}, {500.0, 300.0}};
  traffic::ScriptedTraffic traffic(fleet_test::randomGues(3, 20, p.area, 100));
  env::FleetEnv env(p, traffic);
  const auto enc = env::makeEncoder(env::EncoderConfig{});
  auto hover = learn::makeFleetReference("hover");
  const auto f = env::runFleetEpisode(env, *enc, *hover, {1, 0, 2});
  ASSERT_EQ(f.size(), 3u);
  for (const auto& e : f) {
    for (const auto& q : e.trajectory) EXPECT_EQ(q, e.trajectory.front());
    for (const int a : e.actions) EXPECT_EQ(a, 0);
  }
  EXPECT_EQ(f[1].trajectory.front(), Vec2(100.0, 100.0));
  EXPECT_EQ(f[2].trajectory.front(), Vec2(500.0, 300.0));
}

// Mean LoS: a GUE is covered (P = 1) within the coverage radius (about 360 m here) and not
// (P = 0) beyond. Group A sits under both UABS, group B 850 m to the east, out of both's
// reach. The one-UABS rule would keep UABS 1 at A (no move gains, and A's users are the
// nearest); the fleet's greedy leaves A to UABS 0 and sends UABS 1 east, to B, where it
// covers all of B.
TEST(FleetReferences, GreedysSecondUabsGoesToTheOtherGroup) {
  env::TaskParams p = fleet_test::fleetParams(60);
  p.area = {0.0, 0.0, 1200.0, 400.0};
  p.radio.los_mode = radio::LosMode::Mean;
  p.c_max = 10;
  p.p_msg = 1.0;
  p.fleet.size = 2;
  p.uabs.start = {150.0, 200.0};
  p.fleet.starts = {{165.0, 200.0}};
  const traffic::VehicleFrame frame{{0, {150.0, 200.0}}, {1, {160.0, 210.0}}, {2, {155.0, 190.0}},
                                    {3, {1000.0, 200.0}}, {4, {1010.0, 205.0}}};
  StillTraffic traffic(frame);
  env::FleetEnv env(p, traffic);
  const auto& ch = env.channel();
  for (int g = 0; g < 3; ++g) {  // the geometry: A covered from both starts, B from neither
    ASSERT_EQ(ch.coverageProbability((frame[g].position - Vec2(150.0, 200.0)).norm(), 100.0), 1.0);
    ASSERT_EQ(ch.coverageProbability((frame[g].position - Vec2(165.0, 200.0)).norm(), 100.0), 1.0);
  }
  for (int g = 3; g < 5; ++g)
    ASSERT_EQ(ch.coverageProbability((frame[g].position - Vec2(165.0, 200.0)).norm(), 100.0), 0.0);
  const auto enc = env::makeEncoder(env::EncoderConfig{});
  auto greedy = learn::makeFleetReference("greedy");
  const auto f = env::runFleetEpisode(env, *enc, *greedy, {1, 0, 2});
  EXPECT_EQ(f[1].actions[0], static_cast<int>(env::Action::Right));  // toward B's nearest user
  EXPECT_EQ(f[0].actions[0], static_cast<int>(env::Action::Hover));   // already covers A
  for (int g = 0; g < 3; ++g) EXPECT_EQ(env.state().server[static_cast<std::size_t>(g)], 0);
  for (int g = 3; g < 5; ++g) EXPECT_EQ(env.state().server[static_cast<std::size_t>(g)], 1);
  EXPECT_EQ(env.fleetReward(), 5);  // every user served at the end
  EXPECT_EQ(f[0].trajectory.back(), Vec2(150.0, 200.0));
}

TEST(FleetReferences, KMeansByHand) {
  const Area area{-50.0, -50.0, 200.0, 50.0};
  const traffic::VehicleFrame frame{{0, {0.0, 0.0}}, {1, {10.0, 0.0}}, {2, {100.0, 0.0}}, {3, {110.0, 0.0}},
                                    {4, {500.0, 0.0}}};  // user 4 is outside the area
  std::vector<int> counts;
  // From 20 and 30: {0, 10} and {100, 110} at once.
  auto c = learn::kMeansCentroids(frame, area, {{20.0, 0.0}, {30.0, 0.0}}, 50, counts);
  EXPECT_EQ(c, (std::vector<Vec2>{{5.0, 0.0}, {105.0, 0.0}}));
  EXPECT_EQ(counts, (std::vector<int>{2, 2}));
  // From 0 and 10: {0} and {10, 100, 110} (centre 220/3), then user 10 changes side.
  c = learn::kMeansCentroids(frame, area, {{0.0, 0.0}, {10.0, 0.0}}, 1, counts);
  EXPECT_EQ(c[0], Vec2(0.0, 0.0));
  EXPECT_EQ(c[1], Vec2(220.0 / 3.0, 0.0));
  c = learn::kMeansCentroids(frame, area, {{0.0, 0.0}, {10.0, 0.0}}, 50, counts);
  EXPECT_EQ(c, (std::vector<Vec2>{{5.0, 0.0}, {105.0, 0.0}}));
  // A centre nearest to nobody stays where it is, with an empty cluster.
  c = learn::kMeansCentroids(frame, area, {{20.0, 0.0}, {30.0, 0.0}, {-40.0, 40.0}}, 50, counts);
  EXPECT_EQ(c[2], Vec2(-40.0, 40.0));
  EXPECT_EQ(counts, (std::vector<int>{2, 2, 0}));
}

// Two groups of still users and three UABS: UABS 0 and 1 fly to the centroids of their
// clusters (hand-computed), UABS 2 is nearest to nobody and waits.
TEST(FleetReferences, CentroidFliesEachUabsToItsCluster) {
  env::TaskParams p = fleet_test::fleetParams(40);
  p.fleet.size = 3;
  p.uabs.start = {150.0, 150.0};
  p.fleet.starts = {{450.0, 250.0}, {300.0, 390.0}};
  const traffic::VehicleFrame frame{{0, {100.0, 100.0}}, {1, {120.0, 100.0}}, {2, {110.0, 130.0}},
                                    {3, {500.0, 300.0}}, {4, {520.0, 320.0}}};
  StillTraffic traffic(frame);
  env::FleetEnv env(p, traffic);
  const auto enc = env::makeEncoder(env::EncoderConfig{});
  auto centroid = learn::makeFleetReference("centroid");
  const auto f = env::runFleetEpisode(env, *enc, *centroid, {1, 0, 2});
  EXPECT_EQ(f[0].actions[0], static_cast<int>(env::Action::DownLeft));  // toward (110, 110)
  EXPECT_EQ(f[1].actions[0], static_cast<int>(env::Action::UpRight));   // toward (510, 310)
  const double step = p.uabs.speed_mps * p.step_s;
  EXPECT_LE((f[0].trajectory.back() - Vec2(110.0, 110.0)).norm(), step);
  EXPECT_LE((f[1].trajectory.back() - Vec2(510.0, 310.0)).norm(), step);
  for (const auto& q : f[2].trajectory) EXPECT_EQ(q, Vec2(300.0, 390.0));
}

/// Flies `name` over `env` for a whole episode; every step must keep the separation
/// without a held move. Returns the least distance between two UABS.
double closestApproach(env::FleetEnv& env, const std::string& name) {
  auto actor = learn::makeFleetReference(name);
  Rng rng(1);
  env.reset(3, 0);
  const int U = env.agents();
  double closest = std::numeric_limits<double>::infinity();
  std::vector<int> actions(static_cast<std::size_t>(U));
  const Eigen::VectorXd x;  // the references read positions, not features
  while (!env.done()) {
    for (int u = 0; u < U; ++u) actions[static_cast<std::size_t>(u)] = actor->act(x, env, u, rng).action;
    env.step(actions);
    EXPECT_EQ(env.separationHovers(), 0) << name << " at t = " << env.time();
    for (int u = 0; u < U; ++u)
      for (int v = u + 1; v < U; ++v)
        closest = std::min(closest, (env.agent(u).position - env.agent(v).position).norm());
  }
  return closest;
}

// Mean LoS, coverage radius about 360 m. UABS 0 covers user A and stays (no position
// covers A and B, 800 m apart); B is open, and UABS 1 flies from the east toward it, but
// fleet.min_separation = 820 m (large, so that it binds here) keeps it from coming nearer
// than 820 m to UABS 0: it stops at that circle, covers B from there, and no move of its
// is ever held.
TEST(FleetReferences, GreedyKeepsTheSeparationItself) {
  env::TaskParams p = fleet_test::fleetParams(60);
  p.area = {0.0, 0.0, 1200.0, 400.0};
  p.radio.los_mode = radio::LosMode::Mean;
  p.fleet.size = 2;
  p.fleet.min_separation = 820.0;
  p.uabs.start = {150.0, 200.0};
  p.fleet.starts = {{1100.0, 200.0}};
  StillTraffic traffic({{0, {150.0, 200.0}}, {1, {950.0, 200.0}}});
  env::FleetEnv env(p, traffic);
  ASSERT_EQ(env.channel().coverageProbability(400.0, 100.0), 0.0);  // no position covers both
  const double closest = closestApproach(env, "greedy");
  EXPECT_GE(closest, 820.0);
  EXPECT_LT(closest, 820.0 + p.uabs.speed_mps * p.step_s);  // the rule was binding
  EXPECT_EQ(env.agent(0).position, Vec2(150.0, 200.0));
  EXPECT_EQ(env.state().server, (std::vector<int>{0, 1}));  // UABS 1 covers B from the circle
}

// One tight group of users and four UABS around it: k-means gives each UABS near the group
// a centre inside it, and they press against fleet.min_separation without a held move.
TEST(FleetReferences, CentroidKeepsTheSeparationItself) {
  env::TaskParams p = fleet_test::fleetParams(120);
  p.fleet.size = 4;
  p.fleet.min_separation = 60.0;
  p.uabs.start = {100.0, 100.0};
  p.fleet.starts = {{500.0, 100.0}, {100.0, 300.0}, {500.0, 300.0}};
  StillTraffic traffic({{0, {300.0, 200.0}}, {1, {305.0, 200.0}}, {2, {300.0, 206.0}}, {3, {296.0, 195.0}}});
  env::FleetEnv env(p, traffic);
  const double closest = closestApproach(env, "centroid");
  EXPECT_GE(closest, 60.0);
  EXPECT_LT(closest, 60.0 + p.uabs.speed_mps * p.step_s);
}

}  // namespace
