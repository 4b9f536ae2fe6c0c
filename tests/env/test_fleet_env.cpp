// Several UABS over one traffic source: one traffic step per world step, each GUE served
// by at most one UABS, C_max per UABS, the association rule by hand, the fleet runner.

#include <gtest/gtest.h>

#include "fleet_support.hpp"
#include "uabs/core/error.hpp"
#include "uabs/env/experience.hpp"
#include "uabs/env/fleet_env.hpp"
#include "uabs/env/fleet_episode.hpp"
#include "uabs/env/uabs_env.hpp"

namespace {

using namespace uabs;
using namespace uabs::env;

TaskParams twoUabs(int horizon) {
  TaskParams p = fleet_test::fleetParams(horizon);
  p.c_max = 2;
  p.fleet.size = 2;
  p.fleet.starts = {{100.0, 100.0}};
  return p;
}

TEST(FleetEnv, TwoUabsShareOneTrafficStepAndNeverServeAUserTwice) {
  const int T = 800;
  TaskParams p = twoUabs(T);
  p.fleet.min_separation = 0.0;  // every move as eq. (2) says (the separation rule: test_fleet_model.cpp)
  traffic::ScriptedTraffic scripted(fleet_test::randomGues(11, 30, p.area, T / 2));
  fleet_test::CountingTraffic traffic(scripted);
  FleetEnv env(p, traffic);
  ASSERT_EQ(env.agents(), 2);
  env.reset(3, 0);
  EXPECT_EQ(env.agent(1).position, Vec2(100.0, 100.0));
  Rng rng(8);
  long long fleet = 0, served_by_both_covering = 0;
  for (int t = 0; t < T; ++t) {
    const int before = traffic.steps;
    const Vec2 p0 = env.agent(0).position, p1 = env.agent(1).position;
    const std::array<int, 2> a{static_cast<int>(rng.uniformInt(9)), static_cast<int>(rng.uniformInt(9))};
    env.step(a);
    EXPECT_EQ(traffic.steps, before + 1);  // the traffic advances once per world step
    EXPECT_EQ(env.agent(0).position, moveUabs(p0, a[0], 20.0, 1.0, DiagonalStep::UnitSpeed, p.area));
    EXPECT_EQ(env.agent(1).position, moveUabs(p1, a[1], 20.0, 1.0, DiagonalStep::UnitSpeed, p.area));
    const std::size_t n = traffic.vehicles().size();
    int received_sum = 0;
    for (int u = 0; u < 2; ++u) {
      const AgentState& s = env.agent(u);
      ASSERT_EQ(s.links.size(), n);
      EXPECT_LE(s.packets.received_count, p.c_max);  // eq. (3) per UABS
      received_sum += s.packets.received_count;
      for (std::size_t g = 0; g < n; ++g) {
        EXPECT_TRUE(!s.served[g] || s.links[g].covered);
        EXPECT_TRUE(!s.packets.received[g] || (s.served[g] && s.packets.made[g]));
      }
    }
    for (std::size_t g = 0; g < n; ++g) {
      const int servers = env.agent(0).served[g] + env.agent(1).served[g];
      EXPECT_LE(servers, 1);
      EXPECT_LE(env.agent(0).packets.received[g] + env.agent(1).packets.received[g], 1);
      const int server = env.state().server[g];
      EXPECT_EQ(server < 0, servers == 0);
      if (env.agent(0).links[g].covered && env.agent(1).links[g].covered) ++served_by_both_covering;
    }
    EXPECT_EQ(fleetPackets(env.state()), received_sum);  // the fleet's packets are the agents'
    fleet += received_sum;
  }
  EXPECT_TRUE(env.done());
  EXPECT_EQ(traffic.steps, T);
  EXPECT_GT(served_by_both_covering, 0);  // the association had choices to make
  EXPECT_GT(fleet, 0);
}

// The draws of a fleet come from the env seed alone (docs/model.md, "Fleet"): the
// same seeds give the same world step for step, another env seed other LoS and packets.
TEST(FleetEnv, SameSeedsSameFleetEpisode) {
  const int T = 300;
  const TaskParams p = twoUabs(T);
  const auto gues = fleet_test::randomGues(21, 30, p.area, T / 2);
  traffic::ScriptedTraffic ta(gues), tb(gues), tc(gues);
  FleetEnv a(p, ta), b(p, tb), c(p, tc);
  a.reset(6, 0);
  b.reset(6, 0);
  c.reset(7, 0);
  Rng rng(2);
  int differing = 0;
  for (int t = 0; t < T; ++t) {
    const std::array<int, 2> act{static_cast<int>(rng.uniformInt(9)), static_cast<int>(rng.uniformInt(9))};
    a.step(act);
    b.step(act);
    c.step(act);
    for (int u = 0; u < 2; ++u) {
      ASSERT_EQ(a.agent(u).links.size(), b.agent(u).links.size());
      for (std::size_t g = 0; g < a.agent(u).links.size(); ++g)
        ASSERT_EQ(a.agent(u).links[g].snr_db, b.agent(u).links[g].snr_db);
      ASSERT_EQ(a.agent(u).packets.received, b.agent(u).packets.received);
      differing += a.agent(u).packets.received != c.agent(u).packets.received ? 1 : 0;
    }
    ASSERT_EQ(a.state().server, b.state().server);
  }
  EXPECT_GT(differing, 0);
}

// The association rule on links set by hand: user 0 is covered by both (SNR 12 vs 15 dB),
// user 1 by both with equal SNR, user 2 by neither.
TEST(Association, BestSnrByHandOnTwoUabsAndThreeUsers) {
  std::vector<AgentState> agents(2);
  auto link = [](double snr, bool covered) {
    radio::LinkSample l;
    l.snr_db = snr;
    l.covered = covered;
    return l;
  };
  agents[0].links = {link(12.0, true), link(8.0, true), link(-3.0, false)};
  agents[1].links = {link(15.0, true), link(8.0, true), link(-1.0, false)};
  std::vector<int> server;
  associateBestSnr(agents, server);
  EXPECT_EQ(server, (std::vector<int>{1, 0, -1}));  // best SNR; tie to the lower index; none
  EXPECT_EQ(agents[0].served, (std::vector<std::uint8_t>{0, 1, 0}));
  EXPECT_EQ(agents[1].served, (std::vector<std::uint8_t>{1, 0, 0}));

  // eq. (3) per UABS: each receives the packets of the users it serves.
  radio::PacketScheduler scheduler(1.0, 10);
  Rng rng(1);
  rewardAgent(agents[0], {1, 1, 1}, scheduler, rng);
  rewardAgent(agents[1], {1, 1, 1}, scheduler, rng);
  EXPECT_EQ(agents[0].packets.received, (std::vector<std::uint8_t>{0, 1, 0}));
  EXPECT_EQ(agents[1].packets.received, (std::vector<std::uint8_t>{1, 0, 0}));
  rewardAgent(agents[0], {1, 0, 1}, scheduler, rng);  // user 1 made no packet
  EXPECT_EQ(agents[0].packets.received_count, 0);

  // One UABS: every covered user is its (the paper).
  std::vector<AgentState> one(1);
  one[0].links = agents[0].links;
  associateBestSnr(one, server);
  EXPECT_EQ(server, (std::vector<int>{0, 0, -1}));
}

// Two UABS hovering 100 m apart over three still users, mean LoS (SNR falls with the
// distance): the nearer UABS serves, the one half-way goes to UABS 0.
using fleet_test::StillTraffic;

TEST(Association, NearerUabsServesUnderMeanLos) {
  TaskParams p = fleet_test::fleetParams(5);
  p.radio.los_mode = radio::LosMode::Mean;
  p.c_max = 10;
  p.p_msg = 1.0;
  p.fleet.size = 2;
  p.uabs.start = {200.0, 200.0};
  p.fleet.starts = {{300.0, 200.0}};
  StillTraffic traffic({{0, {220.0, 200.0}}, {1, {250.0, 200.0}}, {2, {270.0, 210.0}}});
  FleetEnv env(p, traffic);
  env.reset(0, 0);
  const std::array<int, 2> hover{0, 0};
  env.step(hover);
  EXPECT_EQ(env.state().server, (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(env.reward(0), 2);
  EXPECT_EQ(env.reward(1), 1);
  EXPECT_EQ(env.agent(0).links[1].snr_db, env.agent(1).links[1].snr_db);  // the tie is exact
}

class RandomFleetActor final : public FleetActor {
 public:
  ActionChoice act(const Eigen::VectorXd&, const FleetEnv&, int, Rng& rng) override {
    return {static_cast<int>(rng.uniformInt(kNumActions)), 1.0 / kNumActions};
  }
};

class RandomActor final : public Actor {
 public:
  ActionChoice act(const Eigen::VectorXd&, const UabsEnv&, Rng& rng) override {
    return {static_cast<int>(rng.uniformInt(kNumActions)), 1.0 / kNumActions};
  }
};

TEST(FleetEpisode, OneUabsGivesRunEpisodesExperience) {
  const TaskParams p = fleet_test::fleetParams(400);
  const auto gues = fleet_test::randomGues(5, 20, p.area, 200);
  traffic::ScriptedTraffic a(gues), b(gues);
  UabsEnv single(p, a);
  FleetEnv fleet(p, b);
  auto enc = makeEncoder(EncoderConfig{});
  RandomActor actor;
  RandomFleetActor fleet_actor;
  const Experience e = runEpisode(single, *enc, actor, {4, 0, 6});
  const std::vector<Experience> f = runFleetEpisode(fleet, *enc, fleet_actor, {4, 0, 6});
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].states, e.states);
  EXPECT_EQ(f[0].actions, e.actions);
  EXPECT_EQ(f[0].rewards, e.rewards);
  EXPECT_EQ(f[0].behaviour, e.behaviour);
  EXPECT_EQ(f[0].trajectory, e.trajectory);
  EXPECT_EQ(f[0].packets_made, e.packets_made);
  EXPECT_EQ(f[0].packets_deliverable, e.packets_deliverable);
  EXPECT_EQ(f[0].vehicle_steps, e.vehicle_steps);
  EXPECT_EQ(f[0].covered_steps, e.covered_steps);
  EXPECT_GT(e.packets(), 0.0);
}

TEST(FleetEpisode, OneExperiencePerUabsWithTheFleetsCounts) {
  const TaskParams p = twoUabs(300);
  traffic::ScriptedTraffic traffic(fleet_test::randomGues(2, 25, p.area, 150));
  FleetEnv env(p, traffic);
  auto enc = makeEncoder(EncoderConfig{});
  RandomFleetActor actor;
  const std::vector<Experience> f = runFleetEpisode(env, *enc, actor, {1, 0, 2});
  ASSERT_EQ(f.size(), 2u);
  for (const auto& e : f) {
    EXPECT_EQ(e.steps(), 300);
    EXPECT_EQ(e.trajectory.size(), 301u);
    EXPECT_EQ(e.packets_made, f[0].packets_made);  // every GUE's packets, the same for both
    EXPECT_LE(e.packets(), static_cast<double>(e.packets_deliverable));
    EXPECT_LE(e.rewards.maxCoeff(), 2.0);
  }
  EXPECT_EQ(f[1].trajectory.front(), Vec2(100.0, 100.0));
  EXPECT_NE(f[0].actions, f[1].actions);  // each UABS acts on its own draws
  // A GUE's packet is deliverable to one UABS at most.
  EXPECT_LE(f[0].packets_deliverable + f[1].packets_deliverable, f[0].packets_made);
}

TEST(FleetEnv, ObservationsCarryTheAgentAndTheOthers) {
  TaskParams p = twoUabs(10);
  p.fleet.size = 3;
  p.fleet.starts = {{100.0, 100.0}, {500.0, 300.0}};
  StillTraffic traffic(traffic::VehicleFrame{});
  FleetEnv env(p, traffic);
  env.reset(0, 0);
  EXPECT_EQ(env.observation(1).agent, 1);
  EXPECT_EQ(env.observation(1).uabs, Vec2(100.0, 100.0));
  EXPECT_EQ(env.observation(1).others, (std::vector<Vec2>{{300.0, 200.0}, {500.0, 300.0}}));
  EXPECT_EQ(env.observation(2).others, (std::vector<Vec2>{{300.0, 200.0}, {100.0, 100.0}}));
  UabsEnv one(fleet_test::fleetParams(10), traffic);
  EXPECT_TRUE(one.observation().others.empty());
}

TEST(FleetEnv, StartsAndCountAreChecked) {
  StillTraffic traffic(traffic::VehicleFrame{});
  TaskParams p = twoUabs(10);
  EXPECT_THROW(UabsEnv(p, traffic), Error);  // the one-UABS env refuses a fleet
  p.fleet.starts = {{700.0, 100.0}};
  EXPECT_THROW(FleetEnv(p, traffic), Error);  // outside the area
  p.fleet.starts = {{1.0, 1.0}, {2.0, 2.0}};
  EXPECT_THROW(FleetEnv(p, traffic), Error);  // U - 1 = 1 entries needed
  p.fleet.starts.clear();
  EXPECT_THROW(FleetEnv(p, traffic), Error);  // none: the tasks layer draws them, the env does not guess
  p.fleet.starts = {{305.0, 200.0}};
  EXPECT_THROW(FleetEnv(p, traffic), Error);  // 5 m from UABS 0, closer than min_separation = 10 m
  p.fleet.min_separation = 5.0;
  FleetEnv close(p, traffic);  // exactly min_separation apart is allowed
  close.reset(0, 0);
  EXPECT_EQ(close.agent(1).position, Vec2(305.0, 200.0));
  p.fleet.c_max = {1, 2, 3};
  EXPECT_THROW(FleetEnv(p, traffic), Error);  // one C_max per UABS
  p.fleet.c_max = {1, 4};
  FleetEnv own(p, traffic);
  own.reset(0, 0);
  EXPECT_EQ(own.agent(0).c_max, 1);
  EXPECT_EQ(own.agent(1).c_max, 4);
  p.fleet.c_max.clear();
  p.fleet.association = "loudest";
  EXPECT_THROW(FleetEnv(p, traffic), Error);
}

TEST(FleetConfig, FleetKeysAreReadAndValidated) {
  auto err = [](const char* text) -> std::string {
    FleetConfig f;
    try {
      config::readConfig(config::Json::parse(text), f, "run.json", "fleet");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(err(R"({"size": 2, "starts": [[10, 20]], "c_max": [3, 4], "association": "nearest",
                    "channel": "co_channel", "min_separation": 50})"),
            "");
  EXPECT_NE(err(R"({"size": 3, "starts": [[10, 20]]})").find("fleet.starts"), std::string::npos);
  EXPECT_NE(err(R"({"size": 2, "c_max": [3]})").find("fleet.c_max"), std::string::npos);
  EXPECT_NE(err(R"({"association": "loudest"})").find("best_snr, nearest"), std::string::npos);
  EXPECT_NE(err(R"({"channel": "shared"})").find("orthogonal, co_channel"), std::string::npos);
  EXPECT_NE(err(R"({"size": 0})").find("fleet.size"), std::string::npos);
  EXPECT_NE(err(R"({"min_separation": -1})").find("fleet.min_separation"), std::string::npos);
  const FleetConfig d;  // the defaults: the paper's one UABS
  EXPECT_EQ(d.size, 1);
  EXPECT_EQ(d.association, "best_snr");
  EXPECT_EQ(d.channel, FleetChannel::Orthogonal);
  EXPECT_EQ(d.cMaxOf(0, 7), 7);
}

// task.uabs.count and other_starts were the fleet's keys before the fleet section: a stored
// configuration has them at 1 and [], which is read (and never written again); any other
// value names the new key.
TEST(FleetConfig, TheOldTaskKeysAreReadAtTheirOneUabsValuesOnly) {
  auto err = [](const char* text) -> std::string {
    TaskParams p = fleet_test::fleetParams(10);
    try {
      config::readConfig(config::Json::parse(text), p, "service.json", "config.task");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(err(R"({"uabs": {"count": 1, "other_starts": []}})"), "");
  EXPECT_NE(err(R"({"uabs": {"count": 2}})").find("config.task.uabs.count: is now fleet.size"), std::string::npos);
  EXPECT_NE(err(R"({"uabs": {"other_starts": [[1, 2]]}})").find("is now fleet.starts"), std::string::npos);
  const config::Json written = config::toJson(TaskParams{});
  EXPECT_FALSE(written["uabs"].contains("count"));
  EXPECT_FALSE(written["uabs"].contains("other_starts"));
  EXPECT_FALSE(written.contains("fleet"));  // the fleet is the configuration's own section
  for (const auto& row : config::describe<TaskParams>()) EXPECT_EQ(row.key.find("count"), std::string::npos) << row.key;
}

}  // namespace
