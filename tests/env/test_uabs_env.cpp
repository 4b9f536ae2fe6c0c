#include <gtest/gtest.h>

#include "support/toy_fixture.hpp"
#include "uabs/env/experience.hpp"
#include "uabs/env/toy.hpp"
#include "uabs/env/uabs_env.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace {

using namespace uabs::env;

// The toy task with deterministic coverage (mean excess loss) so that packet counts can
// be computed by hand: at 10 m altitude, P_tx 0 dBm, noise -100 dBm, SNR_th 16 dB, the
// LoS coverage radius is sqrt(11.23^2 - 10^2) = 5.11 m (docs/model.md).
TaskParams toyParams() {
  TaskParams p = uabs::fixture::toyTaskParams();
  p.radio.los_mode = uabs::radio::LosMode::Mean;
  return p;
}

class FixedActor : public Actor {
 public:
  explicit FixedActor(int a) : a_(a) {}
  ActionChoice act(const Eigen::VectorXd&, const UabsEnv&, uabs::Rng&) override { return {a_, 1.0}; }

 private:
  int a_;
};

class RandomActor : public Actor {
 public:
  ActionChoice act(const Eigen::VectorXd&, const UabsEnv&, uabs::Rng& rng) override {
    return {static_cast<int>(rng.uniformInt(kNumActions)), 1.0 / kNumActions};
  }
};

std::vector<uabs::traffic::ScriptedVehicle> toyGues(bool clockwise) {
  return toyVehicles(ToyConfig{}, toyParams().area, clockwise);
}

TEST(ScriptedToyTraffic, VehiclesStartAtTheirStepAndFollowThePerimeter) {
  uabs::traffic::ScriptedTraffic traffic(toyGues(true));
  traffic.reset(0);
  EXPECT_TRUE(traffic.vehicles().empty());  // t = 0: nobody has started (t_g >= 1)
  traffic.step();
  ASSERT_EQ(traffic.vehicles().size(), 1u);
  EXPECT_EQ(traffic.vehicles()[0].position, uabs::Vec2(20.0, 0.0));  // the bottom-right corner
  for (int t = 2; t <= 45; ++t) traffic.step();
  ASSERT_EQ(traffic.vehicles().size(), 3u);
  // t = 45: GUE 1 has travelled 44 m clockwise: 40 m west, then 4 m north.
  EXPECT_TRUE(traffic.vehicles()[0].position.isApprox(uabs::Vec2(-20.0, 4.0)));
  EXPECT_EQ(traffic.name(traffic.vehicles()[2].id), "gue3");
}

TEST(ScriptedTraffic, VehicleLeavesAtTheEndOfItsPath) {
  uabs::traffic::ScriptedTraffic traffic({{"v", {{0.0, 0.0}, {3.0, 0.0}}, 1.0, 1}});
  traffic.reset(0);
  int active_steps = 0;
  for (int t = 1; t <= 10; ++t) {
    traffic.step();
    active_steps += static_cast<int>(traffic.vehicles().size());
  }
  EXPECT_EQ(active_steps, 4);  // t = 1..4 at s = 0, 1, 2, 3 m; gone at t = 5
}

double packetsOf(bool clockwise, int action) {
  uabs::traffic::ScriptedTraffic traffic(toyGues(clockwise));
  UabsEnv env(toyParams(), traffic);
  auto enc = makeEncoder(EncoderConfig{});
  FixedActor actor(action);
  return runEpisode(env, *enc, actor, {1, 2, 3}).packets();
}

TEST(UabsEnv, HandCountedPacketsOfFixedTrajectories) {
  // Hovering at the start corner: GUE g is s = t - t_g metres away, covered for
  // s = 0..5 (radius 5.11 m): 6 steps each, 18 packets, in either direction.
  EXPECT_EQ(packetsOf(true, 0), 18.0);
  EXPECT_EQ(packetsOf(false, 0), 18.0);
  // Flying west at 1 m/s in the clockwise task: GUE g stays t_g metres behind until the
  // UABS stops at the west edge (t = 40) and is then covered until it is 5 m up the west
  // edge, t = 45 + t_g: 46 steps each, 138 packets.
  EXPECT_EQ(packetsOf(true, static_cast<int>(Action::Left)), 138.0);
  // Flying west in the counter-clockwise task (GUEs go north): GUE 1 is covered at
  // t = 1..4 (distance sqrt(t^2 + (t-1)^2) <= 5), GUE 2 at t = 2..4, GUE 3 at t = 3..4.
  EXPECT_EQ(packetsOf(false, static_cast<int>(Action::Left)), 9.0);
}

TEST(UabsEnv, ExperienceHasOneRowPerStepAndConsistentCounts) {
  uabs::traffic::ScriptedTraffic cw(toyGues(true));
  TaskParams p = toyParams();
  p.radio.los_mode = uabs::radio::LosMode::Draw;
  p.p_msg = 0.5;
  p.c_max = 2;
  UabsEnv env(p, cw);
  auto enc = makeEncoder(EncoderConfig{});
  RandomActor random;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Experience e = runEpisode(env, *enc, random, {seed, seed, seed});
    ASSERT_EQ(e.states.rows(), 60);
    ASSERT_EQ(e.states.cols(), enc->dim());
    ASSERT_EQ(e.actions.size(), 60u);
    ASSERT_EQ(e.trajectory.size(), 61u);
    EXPECT_EQ(e.trajectory.front(), uabs::Vec2(20.0, 0.0));
    for (Eigen::Index t = 0; t < 60; ++t) {
      EXPECT_LE(e.rewards[t], 2.0);  // C_max
      EXPECT_GE(e.rewards[t], 0.0);
    }
    EXPECT_LE(e.packets(), static_cast<double>(e.packets_deliverable));
    EXPECT_LE(e.packets_deliverable, e.packets_made);
    EXPECT_LE(e.covered_steps, e.vehicle_steps);
  }
}

TEST(UabsEnv, SameSeedsSameEpisode) {
  uabs::traffic::ScriptedTraffic cw(toyGues(true));
  TaskParams p = toyParams();
  p.radio.los_mode = uabs::radio::LosMode::Draw;
  p.p_msg = 0.5;
  UabsEnv env(p, cw);
  auto enc = makeEncoder(EncoderConfig{});
  RandomActor random;
  const Experience a = runEpisode(env, *enc, random, {7, 0, 9});
  const Experience b = runEpisode(env, *enc, random, {7, 0, 9});
  const Experience c = runEpisode(env, *enc, random, {8, 0, 9});
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.rewards, b.rewards);
  EXPECT_EQ(a.states, b.states);
  EXPECT_EQ(a.actions, c.actions);  // the actor's seed is the same
  EXPECT_NE(a.packets_made, c.packets_made);
}

TEST(UabsEnv, RejectsAStartOutsideTheArea) {
  uabs::traffic::ScriptedTraffic cw(toyGues(true));
  TaskParams p = toyParams();
  p.uabs.start = {30.0, 0.0};
  EXPECT_THROW(UabsEnv(p, cw), uabs::Error);
}

}  // namespace
