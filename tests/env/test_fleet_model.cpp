// The fleet model on scripted traffic (docs/model.md, "Fleet"): with U = 2 every ground
// user is served by at most one UABS, each UABS receives at most its own C_max, the
// fleet's packets are the sum, the separation holds on every step and its hovers are
// counted, the co-channel SINR is below the orthogonal SNR (and by hand for one geometry),
// nearest association picks the nearest, and the starts are drawn apart.

#include <gtest/gtest.h>

#include <cmath>

#include "fleet_support.hpp"
#include "uabs/core/error.hpp"
#include "uabs/env/fleet.hpp"
#include "uabs/env/fleet_env.hpp"
#include "uabs/env/state_encoder.hpp"

namespace {

using namespace uabs;
using namespace uabs::env;

TaskParams pair(int horizon) {
  TaskParams p = fleet_test::fleetParams(horizon);
  p.fleet.size = 2;
  p.fleet.starts = {{150.0, 120.0}};
  p.fleet.c_max = {2, 3};  // each its own C_max
  return p;
}

/// Actions that push UABS 0 towards UABS 1 half of the time (so the separation rule acts),
/// random otherwise.
std::array<int, 2> pushTogether(const FleetEnv& env, Rng& rng) {
  std::array<int, 2> a{static_cast<int>(rng.uniformInt(9)), static_cast<int>(rng.uniformInt(9))};
  if (rng.uniform() < 0.5) {
    const Vec2 d = env.agent(1).position - env.agent(0).position;
    a[0] = std::abs(d.x()) > std::abs(d.y()) ? (d.x() < 0 ? 1 : 3) : (d.y() > 0 ? 2 : 4);  // left, right, up, down
  }
  return a;
}

void checkStep(const FleetEnv& env, const TaskParams& p) {
  const std::size_t n = env.traffic().vehicles().size();
  int sum = 0;
  for (int u = 0; u < 2; ++u) {
    const AgentState& s = env.agent(u);
    EXPECT_LE(s.packets.received_count, p.fleet.c_max[static_cast<std::size_t>(u)]);  // eq. (3), its own C_max
    sum += s.packets.received_count;
    for (std::size_t g = 0; g < n; ++g) EXPECT_TRUE(!s.served[g] || s.links[g].covered);
  }
  for (std::size_t g = 0; g < n; ++g) {
    EXPECT_LE(env.agent(0).served[g] + env.agent(1).served[g], 1);  // at most one UABS per ground user
    EXPECT_LE(env.agent(0).packets.received[g] + env.agent(1).packets.received[g], 1);
  }
  EXPECT_EQ(env.fleetReward(), sum);  // the fleet's packets are the sum
  EXPECT_GE((env.agent(0).position - env.agent(1).position).norm(), p.fleet.min_separation);
}

TEST(FleetModel, TwoUabsInvariantsHoldOnEveryStepForEveryRuleAndChannel) {
  const int T = 1500;
  for (const char* rule : {"best_snr", "nearest"})
    for (const auto channel : {FleetChannel::Orthogonal, FleetChannel::CoChannel}) {
      SCOPED_TRACE(std::string(rule) + " " + config::enumName(channel));
      TaskParams p = pair(T);
      p.fleet.association = rule;
      p.fleet.channel = channel;
      p.fleet.min_separation = 60.0;
      traffic::ScriptedTraffic traffic(fleet_test::randomGues(31, 40, p.area, T / 2));
      FleetEnv env(p, traffic);
      env.reset(9, 0);
      Rng rng(4);
      long long packets[2] = {0, 0}, hovers = 0, full[2] = {0, 0};
      for (int t = 0; t < T; ++t) {
        const Vec2 before[2] = {env.agent(0).position, env.agent(1).position};
        const auto a = pushTogether(env, rng);
        env.step(a);
        checkStep(env, p);
        if (::testing::Test::HasFailure()) return;
        int held = 0;
        for (int u = 0; u < 2; ++u) {
          const AgentState& s = env.agent(u);
          const Vec2 to = moveUabs(before[u], a[static_cast<std::size_t>(u)], 20.0, 1.0, DiagonalStep::UnitSpeed, p.area);
          if (s.held) {
            // It stayed, and the move would have ended too close to the other (where it was or went).
            EXPECT_EQ(s.position, before[u]);
            const Vec2 other_before = before[1 - u], other_after = env.agent(1 - u).position;
            EXPECT_TRUE((to - other_before).norm() < 60.0 || (to - other_after).norm() < 60.0);
            ++held;
          } else {
            EXPECT_EQ(s.position, to);  // eq. (2)
          }
          packets[u] += s.packets.received_count;
          full[u] += s.packets.received_count == p.fleet.c_max[static_cast<std::size_t>(u)] ? 1 : 0;
        }
        EXPECT_EQ(env.separationHovers(), held);  // the count is the moves that became hover
        hovers += held;
      }
      EXPECT_GT(hovers, 10);  // the rule acted
      EXPECT_GT(packets[0], 0);
      EXPECT_GT(packets[1], 0);
      EXPECT_GT(full[1], 0);  // UABS 1 reached its C_max = 3 (more than UABS 0's 2)
    }
}

// Same seeds, actions and traffic under both channels: the same links (draws), and the
// co-channel SINR strictly below the orthogonal SNR for every UABS and user.
TEST(FleetModel, CoChannelSinrIsBelowTheOrthogonalSnrForEveryUser) {
  const int T = 600;
  TaskParams po = pair(T);
  TaskParams pc = po;
  pc.fleet.channel = FleetChannel::CoChannel;
  const auto gues = fleet_test::randomGues(8, 30, po.area, T / 2);
  traffic::ScriptedTraffic to(gues), tc(gues);
  FleetEnv orth(po, to), co(pc, tc);
  orth.reset(5, 0);
  co.reset(5, 0);
  Rng rng(12);
  long long links = 0, covered_orth = 0, covered_co = 0;
  for (int t = 0; t < T; ++t) {
    const std::array<int, 2> a{static_cast<int>(rng.uniformInt(9)), static_cast<int>(rng.uniformInt(9))};
    orth.step(a);
    co.step(a);
    for (int u = 0; u < 2; ++u) {
      const auto& lo = orth.agent(u).links;
      const auto& lc = co.agent(u).links;
      ASSERT_EQ(lo.size(), lc.size());
      for (std::size_t g = 0; g < lo.size(); ++g) {
        ASSERT_EQ(lc[g].snr_db, lo[g].snr_db);  // the same link, the same LoS draw
        EXPECT_EQ(lo[g].sinr_db, lo[g].snr_db);  // orthogonal: no interference
        EXPECT_LT(lc[g].sinr_db, lo[g].snr_db);
        EXPECT_TRUE(!lc[g].covered || lo[g].covered);
        ++links;
        covered_orth += lo[g].covered;
        covered_co += lc[g].covered;
      }
    }
  }
  EXPECT_GT(links, 1000);
  EXPECT_LT(covered_co, covered_orth);  // the interference uncovers some users
  EXPECT_GT(covered_co, 0);
}

using fleet_test::StillTraffic;

// UABS 0 at (200, 200), UABS 1 at (400, 200), 100 m up; one user at (250, 200): 50 m and
// 150 m on the ground. Urban constants, mean LoS, 30 GHz, P_tx 20 dBm, noise -100 dBm.
// By hand (eq. (5)-(7)):
//   UABS 0: d = 111.803 m, theta = 63.435 deg, p_L = 0.998255, L = 103.994682 dB, SNR = 16.005318 dB
//   UABS 1: d = 180.278 m, theta = 33.690 deg, p_L = 0.830617, L = 111.329535 dB, SNR =  8.670465 dB
//   SINR_0 = 16.005318 - 10 log10(1 + 10^0.8670465) = 6.781770 dB
//   SINR_1 =  8.670465 - 10 log10(1 + 10^1.6005318) = -7.442465 dB
// With SNR_th = 0 dB both links cover the user orthogonally; co-channel only UABS 0's.
TEST(FleetModel, CoChannelSinrByHandForOneGeometry) {
  TaskParams p = fleet_test::fleetParams(3);
  p.radio.los_mode = radio::LosMode::Mean;
  p.radio.snr_threshold_db = 0.0;
  p.p_msg = 1.0;
  p.uabs.start = {200.0, 200.0};
  p.fleet.size = 2;
  p.fleet.starts = {{400.0, 200.0}};
  for (const auto channel : {FleetChannel::Orthogonal, FleetChannel::CoChannel}) {
    p.fleet.channel = channel;
    StillTraffic traffic({{0, {250.0, 200.0}}});
    FleetEnv env(p, traffic);
    env.reset(0, 0);
    env.step(std::array<int, 2>{0, 0});
    const radio::LinkSample& l0 = env.agent(0).links[0];
    const radio::LinkSample& l1 = env.agent(1).links[0];
    EXPECT_NEAR(l0.snr_db, 16.005317570840, 1e-9);
    EXPECT_NEAR(l1.snr_db, 8.670464846611, 1e-9);
    if (channel == FleetChannel::Orthogonal) {
      EXPECT_TRUE(l0.covered && l1.covered);
      EXPECT_EQ(l0.sinr_db, l0.snr_db);
    } else {
      EXPECT_NEAR(l0.sinr_db, 6.781769817485, 1e-9);
      EXPECT_NEAR(l1.sinr_db, -7.442464758741, 1e-9);
      EXPECT_TRUE(l0.covered);
      EXPECT_FALSE(l1.covered);
    }
    EXPECT_EQ(env.state().server, (std::vector<int>{0}));  // best SNR, and covered under both
    EXPECT_EQ(env.reward(0), 1);
  }
}

radio::LinkSample link(double horizontal_m, double snr_db, bool covered) {
  radio::LinkSample l;
  l.horizontal_m = horizontal_m;
  l.snr_db = snr_db;
  l.sinr_db = snr_db;
  l.covered = covered;
  return l;
}

// Links set by hand: user 0 nearer UABS 0 but with the better SNR at UABS 1 (an LoS draw),
// user 1 equally far from both, user 2 nearest UABS 0 which does not cover it, user 3
// covered by nobody.
TEST(Association, NearestPicksTheNearestCoveringUabs) {
  std::vector<AgentState> agents(2);
  agents[0].links = {link(40.0, 3.0, true), link(70.0, 5.0, true), link(10.0, -20.0, false), link(500.0, -30.0, false)};
  agents[1].links = {link(90.0, 9.0, true), link(70.0, 6.0, true), link(120.0, 1.0, true), link(600.0, -40.0, false)};
  std::vector<int> server;
  associateNearest(agents, server);
  EXPECT_EQ(server, (std::vector<int>{0, 0, 1, -1}));
  EXPECT_EQ(agents[0].served, (std::vector<std::uint8_t>{1, 1, 0, 0}));
  EXPECT_EQ(agents[1].served, (std::vector<std::uint8_t>{0, 0, 1, 0}));
  associateBestSnr(agents, server);
  EXPECT_EQ(server, (std::vector<int>{1, 1, 1, -1}));  // the other rule differs where it should
  EXPECT_EQ(findAssociation("nearest")->associate, &associateNearest);
  EXPECT_EQ(findAssociation("best_snr")->associate, &associateBestSnr);
  EXPECT_EQ(associationNames(), "best_snr, nearest");
}

// Over an episode with LoS draws: every served user's server is the nearest covering UABS.
TEST(Association, NearestOverAnEpisodeServesByGroundDistance) {
  const int T = 500;
  TaskParams p = pair(T);
  p.fleet.association = "nearest";
  p.fleet.min_separation = 0.0;
  traffic::ScriptedTraffic traffic(fleet_test::randomGues(41, 40, p.area, T / 2));
  FleetEnv env(p, traffic);
  env.reset(2, 0);
  Rng rng(3);
  long long both = 0;
  for (int t = 0; t < T; ++t) {
    env.step(std::array<int, 2>{static_cast<int>(rng.uniformInt(9)), static_cast<int>(rng.uniformInt(9))});
    for (std::size_t g = 0; g < env.state().server.size(); ++g) {
      const auto& l0 = env.agent(0).links[g];
      const auto& l1 = env.agent(1).links[g];
      int expected = -1;
      if (l0.covered) expected = 0;
      if (l1.covered && (expected < 0 || l1.horizontal_m < l0.horizontal_m)) expected = 1;
      EXPECT_EQ(env.state().server[g], expected);
      both += l0.covered && l1.covered ? 1 : 0;
    }
  }
  EXPECT_GT(both, 50);  // the rule had choices
}

TEST(FleetStarts, DrawnInsideTheAreaAtLeastMinSeparationApart) {
  const Area area{0.0, 0.0, 600.0, 400.0};
  const Vec2 start0(300.0, 200.0);
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const auto s = drawOtherStarts(area, start0, 5, 120.0, seed);
    ASSERT_EQ(s.size(), 4u);
    std::vector<Vec2> all{start0};
    all.insert(all.end(), s.begin(), s.end());
    for (const auto& q : s) EXPECT_TRUE(area.contains(q));
    EXPECT_EQ(separationProblem(all, 120.0), "") << "seed " << seed;
    for (std::size_t u = 0; u < all.size(); ++u)
      for (std::size_t v = u + 1; v < all.size(); ++v) EXPECT_GE((all[u] - all[v]).norm(), 120.0);
  }
  EXPECT_EQ(drawOtherStarts(area, start0, 3, 50.0, 7), drawOtherStarts(area, start0, 3, 50.0, 7));
  EXPECT_NE(drawOtherStarts(area, start0, 3, 50.0, 7), drawOtherStarts(area, start0, 3, 50.0, 8));
  EXPECT_TRUE(drawOtherStarts(area, start0, 1, 50.0, 7).empty());
  // Ten UABS 500 m apart do not fit in 600 m x 400 m.
  try {
    drawOtherStarts(area, start0, 10, 500.0, 1);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fleet.min_separation = 500"), std::string::npos) << e.what();
  }
  EXPECT_NE(separationProblem({{0.0, 0.0}, {50.0, 0.0}, {53.0, 4.0}}, 10.0).find("UABS 1 and 2 start 5.000 m apart"),
            std::string::npos);
}

// The others in a UABS's state: a second grid of their counts (grids) or their positions
// (positions), nothing for U = 1 or with encoder.other_uabs = false.
TEST(FleetEncoder, EachUabsSeesTheOthers) {
  TaskParams p = fleet_test::fleetParams(5);
  p.fleet.size = 3;
  p.fleet.starts = {{100.0, 100.0}, {110.0, 110.0}};
  StillTraffic traffic({{0, {300.0, 200.0}}});
  FleetEnv env(p, traffic);
  env.reset(0, 0);
  EncoderConfig grid;
  grid.kind = EncoderKind::OccupancyGrid;
  grid.cells_x = 6;
  grid.cells_y = 4;
  EXPECT_EQ(makeEncoder(grid, 1)->dim(), 24 + 2);  // U = 1: as before the fleet
  const auto g = makeEncoder(grid, 3);
  ASSERT_EQ(g->dim(), 24 + 2 + 24);
  Eigen::VectorXd x(g->dim());
  g->encode(env.observation(0), x);  // UABS 0 sees UABS 1 and 2 in cell (1, 1) of 100 m x 100 m cells
  EXPECT_NEAR(x[26 + 1 * 6 + 1], std::log1p(2.0), 1e-12);
  EXPECT_NEAR(x.tail(24).sum(), std::log1p(2.0), 1e-12);
  g->encode(env.observation(1), x);  // UABS 1 sees UABS 0 at (300, 200): cell (3, 2), and UABS 2
  EXPECT_NEAR(x[26 + 2 * 6 + 3], std::log1p(1.0), 1e-12);
  EXPECT_NEAR(x[26 + 1 * 6 + 1], std::log1p(1.0), 1e-12);
  grid.other_uabs = false;
  EXPECT_EQ(makeEncoder(grid, 3)->dim(), 26);

  EncoderConfig pos;
  pos.kind = EncoderKind::Positions;
  pos.max_users = 2;
  const auto e = makeEncoder(pos, 3);
  ASSERT_EQ(e->dim(), 6 + 2 + 4);
  Eigen::VectorXd y(e->dim());
  e->encode(env.observation(2), y);  // UABS 2 sees UABS 0 (300, 200) and UABS 1 (100, 100), scaled to [-1, 1]
  EXPECT_NEAR(y[8], 0.0, 1e-12);
  EXPECT_NEAR(y[9], 0.0, 1e-12);
  EXPECT_NEAR(y[10], 2.0 * 100.0 / 600.0 - 1.0, 1e-12);
  EXPECT_NEAR(y[11], 2.0 * 100.0 / 400.0 - 1.0, 1e-12);
  EXPECT_EQ(makeEncoder(pos, 1)->dim(), 8);
}

}  // namespace
