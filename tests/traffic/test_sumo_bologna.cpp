// The acceptance tests on the real Bologna net (../shared/scenarios/bologna/joined,
// skipped with a message when absent): embedded == TraCI, replay == live, a synthetic
// 15-30 ground-user task through a full UABS episode, the penetration rate, and nothing
// written into the scenario folder.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sumo_test_util.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/radio/channel.hpp"
#include "uabs/traffic/penetration.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::traffic {
namespace {

using namespace testing;
using ::testing::HasSubstr;

constexpr int kT = 300;  // T (Table I: 300 s of 1 s steps)

/// The paper's operating area: 1500 m x 900 m, here centred on the joined net.
Area paperArea() { return Area{332.0, 508.0, 1832.0, 1408.0}; }

TEST(SumoBologna, EmbeddedAndTraciGiveIdenticalPositions) {
  UABS_REQUIRE_BOLOGNA();
  TempDir out;
  auto c = onScenario(bolognaJoined(), out.str());
  c.sumo_seed = 7;  // every vehicle of the scenario is a ground user (penetration 1)
  std::vector<NamedFrame> embedded, traci;
  {
    SumoTraffic s(c);
    embedded = run(s, 0, kT);
    EXPECT_THAT(s.warnings().at(0), HasSubstr("joined_detectors.add.xml: additional file left out"));
  }
  c.sumo.backend = SumoBackend::Traci;
  for (const auto fetch : {TraciPositions::Context, TraciPositions::Subscriptions}) {
    c.sumo.traci_positions = fetch;  // one context subscription for the net, or one per vehicle
    SumoTraffic s(c);
    traci = run(s, 0, kT);
    EXPECT_TRUE(sameFrames(embedded, traci)) << config::enumName(fetch);
  }
  EXPECT_GT(embedded.back().size(), 400u) << "Bologna joined has ~650 vehicles on the road at 300 s";
  EXPECT_GT(vehicleSteps(embedded), 100000u);
}

TEST(SumoBologna, ReplayEqualsLiveExactly) {
  UABS_REQUIRE_BOLOGNA();
  TempDir out, traces;
  auto c = onScenario(bolognaJoined(), out.str());
  c.penetration_rate = 0.5;
  c.selection_seed = 3;
  c.seed_policy = SumoSeedPolicy::PerEpisode;
  std::vector<NamedFrame> live;
  std::vector<VehicleFrame> live_ids;
  {
    SumoTraffic s(c);
    s.reset(11);
    live.push_back(named(s));
    live_ids.push_back(s.vehicles());
    for (int t = 0; t < kT; ++t) {
      s.step();
      live.push_back(named(s));
      live_ids.push_back(s.vehicles());
    }
  }
  c.mode = TrafficMode::Replay;
  c.trace_dir = traces.str();
  {
    auto r = makeSumoTraffic(c, kT);  // records seed 11 once, then replays it
    r->reset(11);
    for (int t = 0;; ++t) {
      ASSERT_EQ(named(*r), live[static_cast<std::size_t>(t)]) << "t=" << t;
      ASSERT_EQ(r->vehicles().size(), live_ids[static_cast<std::size_t>(t)].size());
      for (std::size_t k = 0; k < r->vehicles().size(); ++k)
        ASSERT_EQ(r->vehicles()[k].id, live_ids[static_cast<std::size_t>(t)][k].id) << "ids as the live source gave them";
      if (t == kT) break;
      r->step();
    }
  }
  // From the trace file alone (a new process would do the same).
  auto again = makeSumoTraffic(c, kT);
  EXPECT_TRUE(sameFrames(live, run(*again, 11, kT)));
}

TEST(SumoBologna, SyntheticTaskRunsAFullUabsEpisode) {
  UABS_REQUIRE_BOLOGNA();
  TempDir out;
  SyntheticDemandConfig demand;  // G in [15, 30], v_g ~ N(10, 1) m/s
  demand.area = paperArea();
  demand.depart_max_step = 60;
  SumoConfig sumo;
  sumo.sumocfg = bolognaJoined();
  sumo.output_dir = out.str();
  const auto tasks = generateSyntheticTasks(sumo, demand, 2, 42);
  ASSERT_EQ(tasks.size(), 2u);
  const auto& task = tasks[0];
  const std::size_t G = task.demand.vehicles.size();
  ASSERT_GE(G, 15u);
  ASSERT_LE(G, 30u);

  // The task's traffic: its ground users among Bologna's real traffic (background).
  SumoTrafficConfig base = onScenario(bolognaJoined(), out.str());
  auto c = synthesizedTaskConfig(base, task);
  auto source = makeSumoTraffic(c, kT);

  // A UABS episode as the env runs it (Section II): T steps, 9 actions, coverage by
  // eq. (1) with the channel of Section II-B, reward min(C_max, sum r_g).
  radio::Channel channel(radio::ChannelConfig{});
  const double altitude = 100.0, speed = 20.0;
  const int c_max = 10;
  Rng rng(5);
  Vec2 uabs = task.uabsStart();
  source->reset(0);
  double packets = 0.0;
  std::set<std::string> seen;
  for (int t = 1; t <= kT; ++t) {
    source->step();
    // A simple policy: fly towards the mean ground user.
    Vec2 target = uabs;
    if (!source->vehicles().empty()) {
      target = Vec2::Zero();
      for (const auto& v : source->vehicles()) target += v.position;
      target /= static_cast<double>(source->vehicles().size());
    }
    const Vec2 d = target - uabs;
    if (d.norm() > 1.0) uabs = task.area.clamp(uabs + d.normalized() * std::min(speed, d.norm()));
    int covered = 0;
    for (const auto& v : source->vehicles()) {
      seen.insert(source->name(v.id));
      const bool has_packet = rng.bernoulli(task.p_msg);
      if (channel.link(uabs, altitude, v.position, rng).covered && has_packet) ++covered;
    }
    packets += std::min(covered, c_max);
  }
  EXPECT_EQ(source->time(), kT);
  EXPECT_EQ(seen.size(), G) << "every ground user of the task takes part";
  EXPECT_GT(packets, 100.0);
  // Only the task's vehicles are ground users.
  std::set<std::string> ids;
  for (const auto& v : task.demand.vehicles) ids.insert(v.id);
  for (const auto& n : seen) EXPECT_EQ(ids.count(n), 1u) << n;
}

TEST(SumoBologna, PenetrationRateMarksTheRightFraction) {
  UABS_REQUIRE_BOLOGNA();
  TempDir out;
  auto c = onScenario(bolognaJoined(), out.str());
  c.penetration_rate = 0.3;
  c.selection_seed = 2024;
  SumoTraffic s(c);
  s.reset(0);
  std::set<std::string> gues;
  for (int t = 0; t < kT; ++t) {
    s.step();
    for (const auto& v : s.vehicles()) gues.insert(s.name(v.id));
  }
  const auto n = static_cast<double>(s.scenarioVehiclesDeparted());
  const auto k = static_cast<double>(s.scenarioGroundUsersDeparted());
  ASSERT_GT(n, 500.0);
  const double sigma = std::sqrt(0.3 * 0.7 / n);
  EXPECT_NEAR(k / n, 0.3, 4 * sigma) << k << " of " << n << " departed vehicles are ground users";
  // Exactly the selected vehicles are ground users, nobody else.
  for (const auto& name : gues) EXPECT_TRUE(isGroundUser(2024, name, 0.3)) << name;
  EXPECT_GE(static_cast<double>(gues.size()), k - 50) << "the selected vehicles appear in the frames";
  // The same task seed selects the same vehicles in another episode (other SUMO seed).
  s.close();  // one embedded simulation per process
  c.seed_policy = SumoSeedPolicy::PerEpisode;
  SumoTraffic other(c);
  for (const auto& f : run(other, 99, 60))
    for (const auto& [name, x, y] : f) EXPECT_TRUE(isGroundUser(2024, name, 0.3));
}

TEST(SumoBologna, NothingIsWrittenInsideTheScenarioFolder) {
  UABS_REQUIRE_BOLOGNA();
  TempDir out;
  const fs::path folder = fs::path(bolognaJoined()).parent_path();
  const auto before = snapshot(folder);
  for (const auto backend : {SumoBackend::Embedded, SumoBackend::Traci}) {
    auto c = onScenario(bolognaJoined(), out.str(), backend);
    SumoTraffic s(c);
    run(s, 0, 60);
    run(s, 1, 60);  // a reset by load too
  }
  {
    SumoConfig sumo;
    sumo.sumocfg = bolognaJoined();
    sumo.output_dir = out.str();
    SyntheticDemandConfig d;
    d.area = paperArea();
    generateSyntheticTasks(sumo, d, 1, 1);
  }
  EXPECT_EQ(before, snapshot(folder)) << "files appeared or changed in " << folder;
  EXPECT_FALSE(fs::exists(folder / "e1_output.xml"));
  EXPECT_FALSE(fs::exists(folder / "tripinfos.xml"));
  EXPECT_FALSE(fs::exists(folder / "sumo_log.txt"));
}

}  // namespace
}  // namespace uabs::traffic
