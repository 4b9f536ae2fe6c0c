// Live SUMO on the default scenario that ships with the repo (sumo_scenarios/default):
// both backends, synthetic tasks, seeds and replay. Real SUMO, no mocks. Its faults and
// errors: test_sumo_faults.cpp.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <thread>

#include "process.hpp"
#include "sumo_test_util.hpp"
#include "uabs/core/error.hpp"
#include "uabs/traffic/penetration.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::traffic {
namespace {

using namespace testing;
using ::testing::HasSubstr;

SyntheticDemandConfig smallDemand() {
  SyntheticDemandConfig d;  // the paper's: G in [15, 30], v_g ~ 10 m/s
  d.depart_max_step = 30;
  return d;
}

TEST(SumoDefault, EmbeddedRunIsRepeatableForTheSameSeed) {
  TempDir out;
  auto c = onScenario(defaultScenario(), out.str());
  SumoTraffic s(c);
  const auto a = run(s, 1, 150);
  const auto b = run(s, 1, 150);
  EXPECT_TRUE(sameFrames(a, b));
  EXPECT_GT(a.back().size(), 10u) << "the default scenario's background traffic should be on the road";
  EXPECT_EQ(s.sumoSeed(), 42u);  // fixed policy: sumo_seed
  // Positions lie in the net, frames are sorted by id.
  const Area net = s.area();
  for (const auto& v : s.vehicles()) EXPECT_TRUE(net.contains(v.position)) << s.name(v.id);
  EXPECT_TRUE(std::is_sorted(s.vehicles().begin(), s.vehicles().end(),
                             [](const GroundVehicle& x, const GroundVehicle& y) { return x.id < y.id; }));
  // The seed is always passed explicitly.
  const auto& args = s.arguments();
  const auto it = std::find(args.begin(), args.end(), "--seed");
  ASSERT_NE(it, args.end());
  EXPECT_EQ(*(it + 1), "42");
}

TEST(SumoDefault, PerEpisodeSeedsDrawNewTrafficAndAreRecorded) {
  TempDir out;
  auto c = onScenario(defaultScenario(), out.str());
  c.seed_policy = SumoSeedPolicy::PerEpisode;
  SumoTraffic s(c);
  EXPECT_FALSE(s.deterministic());
  const auto a = run(s, 1, 120);
  const std::uint32_t seed_a = s.sumoSeed();
  const auto b = run(s, 2, 120);
  EXPECT_NE(seed_a, s.sumoSeed());
  EXPECT_FALSE(sameFrames(a, b));
  const auto again = run(s, 1, 120);
  EXPECT_EQ(s.sumoSeed(), seed_a);
  EXPECT_TRUE(sameFrames(a, again));
  EXPECT_EQ(s.sumoSeedFor(1), seed_a);
}

TEST(SumoDefault, SyntheticTasksFollowThePaperDistribution) {
  SumoConfig sumo;
  sumo.sumocfg = defaultScenario();
  const auto cfg = smallDemand();
  const auto tasks = generateSyntheticTasks(sumo, cfg, 4, 2024);
  ASSERT_EQ(tasks.size(), 4u);
  std::set<std::size_t> sizes;
  for (const auto& t : tasks) {
    const auto g = t.demand.vehicles.size();
    EXPECT_GE(g, 15u);
    EXPECT_LE(g, 30u);
    sizes.insert(g);
    EXPECT_TRUE(t.area.contains(t.uabsStart()));
    EXPECT_EQ(t.p_msg, 1.0);
    for (const auto& v : t.demand.vehicles) {
      EXPECT_FALSE(v.edges.empty());
      EXPECT_GE(v.max_speed_mps, cfg.speed_min_mps);
      EXPECT_LE(v.max_speed_mps, cfg.speed_max_mps);
      EXPECT_GE(v.depart_s, cfg.depart_min_step);
      EXPECT_LE(v.depart_s, cfg.depart_max_step);
    }
  }
  // K tasks from one seed: the same seed gives the same stream.
  const auto again = generateSyntheticTasks(sumo, cfg, 4, 2024);
  EXPECT_EQ(tasksToJson(tasks).dump(), tasksToJson(again).dump());
  EXPECT_NE(tasksToJson(tasks).dump(), tasksToJson(generateSyntheticTasks(sumo, cfg, 4, 7)).dump());
}

TEST(SumoDefault, SyntheticGroundUsersRunAmongBackgroundTraffic) {
  TempDir out;
  SumoConfig sumo;
  sumo.sumocfg = defaultScenario();
  const auto tasks = generateSyntheticTasks(sumo, smallDemand(), 1, 5);
  auto base = onScenario(defaultScenario(), out.str());
  const auto c = synthesizedTaskConfig(base, tasks.front());
  EXPECT_EQ(c.penetration(), 0.0) << "with a demand, the scenario's own vehicles are background";
  SumoTraffic s(c);
  const auto frames = run(s, 0, 200);
  std::set<std::string> seen;
  for (const auto& f : frames)
    for (const auto& [name, x, y] : f) seen.insert(name);
  std::set<std::string> demand;
  for (const auto& v : tasks.front().demand.vehicles) demand.insert(v.id);
  EXPECT_EQ(seen, demand) << "exactly the task's ground users appear";
  EXPECT_GT(s.scenarioVehiclesDeparted(), 0u) << "background traffic runs";
  EXPECT_EQ(s.scenarioGroundUsersDeparted(), 0u);
  for (const auto& v : s.vehicles()) EXPECT_TRUE(s.isDemandVehicle(v.id));
}

TEST(SumoDefault, TraciLaunchGivesTheSamePositionsAsEmbedded) {
  TempDir out;
  SumoConfig sumo;
  sumo.sumocfg = defaultScenario();
  const auto task = generateSyntheticTasks(sumo, smallDemand(), 1, 11).front();
  auto c = synthesizedTaskConfig(onScenario(defaultScenario(), out.str()), task);
  c.penetration_rate = 0.5;  // some background vehicles are ground users too
  std::vector<NamedFrame> embedded, traci;
  {
    SumoTraffic s(c);
    embedded = run(s, 3, 200);
  }
  c.sumo.backend = SumoBackend::Traci;
  {
    SumoTraffic s(c);
    traci = run(s, 3, 200);
    EXPECT_GT(s.port(), 0);
    EXPECT_THAT(s.describe(), HasSubstr("traci"));
    // A second episode over TraCI (reset by load) matches too.
    EXPECT_TRUE(sameFrames(embedded, run(s, 3, 200)));
  }
  EXPECT_GT(vehicleSteps(embedded), 1000u);
  EXPECT_TRUE(sameFrames(embedded, traci));
}

TEST(SumoDefault, SyntheticTaskStreamIsWrittenOnceAndReadBack) {
  TempDir out;
  SumoTaskStreamConfig stream;
  stream.traffic = onScenario(defaultScenario(), out.str());
  stream.traffic.name = "default stream";
  stream.k = 3;
  stream.seed = 9;
  stream.area_size = std::array<double, 2>{1000.0, 600.0};
  stream.tasks_file = out.str() + "/tasks.json";
  const auto tasks = makeSumoTaskStream(stream);
  ASSERT_EQ(tasks.size(), 3u);
  ASSERT_TRUE(fs::exists(stream.tasks_file));
  for (const auto& t : tasks) {
    EXPECT_NEAR(t.task.area.width(), 1000.0, 1e-9);
    EXPECT_NEAR(t.task.area.height(), 600.0, 1e-9);
    EXPECT_TRUE(t.task.area.contains(t.task.uabsStart()));
    EXPECT_EQ(t.traffic.demand.vehicles.size(), t.task.demand.vehicles.size());
    EXPECT_THAT(t.traffic.name, HasSubstr("default stream task"));
  }
  // A second call reads the file: the same tasks, no routing.
  const auto again = makeSumoTaskStream(stream);
  for (std::size_t i = 0; i < tasks.size(); ++i)
    EXPECT_EQ(config::toJson(tasks[i].task).dump(), config::toJson(again[i].task).dump());
  // Task 1 runs.
  auto source = makeSumoTraffic(tasks[1].traffic, 50);
  const auto frames = run(*source, 0, 50);
  EXPECT_GT(vehicleSteps(frames), 0u);
}

TEST(SumoDefault, PenetrationTaskStreamSamplesPerTask) {
  TempDir out;
  SumoTaskStreamConfig stream;
  stream.traffic = onScenario(defaultScenario(), out.str());
  stream.traffic.penetration_rate = 0.2;
  stream.ground_users = GroundUsers::Scenario;
  stream.k = 2;
  const auto tasks = makeSumoTaskStream(stream);
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_NE(tasks[0].traffic.selection_seed, tasks[1].traffic.selection_seed);
  EXPECT_TRUE(tasks[0].traffic.demand.vehicles.empty());
  std::set<std::string> a, b;
  {
    SumoTraffic s(tasks[0].traffic);
    for (const auto& f : run(s, 0, 120))
      for (const auto& [n, x, y] : f) a.insert(n);
  }
  {
    SumoTraffic s(tasks[1].traffic);
    for (const auto& f : run(s, 0, 120))
      for (const auto& [n, x, y] : f) b.insert(n);
  }
  EXPECT_FALSE(a.empty());
  EXPECT_NE(a, b) << "each task selects its own ground users";
}

TEST(SumoDefault, WarmupPutsTrafficOnTheRoadAtTimeZero) {
  TempDir out;
  auto c = onScenario(defaultScenario(), out.str());
  c.sumo.warmup_s = 120;
  SumoTraffic s(c);
  s.reset(0);
  EXPECT_EQ(s.time(), 0);
  EXPECT_GT(s.vehicles().size(), 10u);
}

TEST(SumoDefault, ClipToAreaReportsOnlyVehiclesInside) {
  TempDir out;
  auto c = onScenario(defaultScenario(), out.str());
  c.area = Area{300, 200, 900, 600};
  c.clip_to_area = true;
  SumoTraffic s(c);
  s.reset(0);
  std::size_t n = 0;
  for (int k = 0; k < 150; ++k) {
    s.step();
    for (const auto& v : s.vehicles()) EXPECT_TRUE(c.area->contains(v.position));
    n += s.vehicles().size();
  }
  EXPECT_GT(n, 0u);
}

TEST(SumoDefault, ReplayModeRecordsOnceAndReplaysExactly) {
  TempDir out, traces;
  SumoConfig sumo;
  sumo.sumocfg = defaultScenario();
  const auto task = generateSyntheticTasks(sumo, smallDemand(), 1, 3).front();
  auto c = synthesizedTaskConfig(onScenario(defaultScenario(), out.str()), task);
  c.seed_policy = SumoSeedPolicy::PerEpisode;
  std::vector<NamedFrame> live1, live2;
  {
    SumoTraffic s(c);
    live1 = run(s, 1, 100);
    live2 = run(s, 2, 100);
  }
  c.mode = TrafficMode::Replay;
  c.trace_dir = traces.str();
  {
    auto r = makeSumoTraffic(c, 100);
    EXPECT_THAT(r->describe(), HasSubstr("replay"));
    EXPECT_TRUE(sameFrames(live1, run(*r, 1, 100)));
    EXPECT_TRUE(sameFrames(live2, run(*r, 2, 100)));
    EXPECT_TRUE(sameFrames(live1, run(*r, 1, 100)));
    r->reset(1);
    for (int k = 0; k < 100; ++k) r->step();
    EXPECT_THROW(r->step(), SimulationError) << "the trace holds the horizon only";
  }
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(traces.path())) files += e.path().extension() == ".uabstrace";
  EXPECT_EQ(files, 2u);
  // A new source finds the traces on disk and runs no SUMO: an embedded source may be live meanwhile.
  SumoTraffic blocker(onScenario(defaultScenario(), out.str()));
  blocker.reset(0);
  auto r = makeSumoTraffic(c, 100);
  EXPECT_TRUE(sameFrames(live2, run(*r, 2, 100)));
}

/// The env runs (seed, method) pairs in parallel, each with its own source over the same
/// traffic: replay sources from one factory, on several threads, record each SUMO seed once
/// and give the live traffic.
TEST(SumoDefault, FactoryMakesParallelReplaySourcesThatRecordOnce) {
  TempDir out;
  SumoConfig sumo;
  sumo.sumocfg = defaultScenario();
  const auto task = generateSyntheticTasks(sumo, smallDemand(), 1, 21).front();
  auto c = synthesizedTaskConfig(onScenario(defaultScenario(), out.str()), task);
  c.seed_policy = SumoSeedPolicy::Given;  // the env passes the SUMO seed itself
  std::vector<NamedFrame> live7, live8;
  {
    SumoTraffic s(c);
    live7 = run(s, 7, 60);
    EXPECT_EQ(s.sumoSeed(), 7u);
    live8 = run(s, 8, 60);
  }
  c.mode = TrafficMode::Replay;
  c.trace_dir = out.str() + "/traces";
  const SumoTrafficFactory factory(c, 60);
  std::vector<std::thread> threads;
  std::vector<int> ok(4, 0);
  for (int k = 0; k < 4; ++k) {
    threads.emplace_back([&, k] {
      auto source = factory.make();
      ok[static_cast<std::size_t>(k)] = sameFrames(run(*source, 7, 60), live7) && sameFrames(run(*source, 8, 60), live8) &&
                                        sameFrames(run(*source, 7, 60), live7);
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok, std::vector<int>(4, 1));
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(c.trace_dir)) files += e.path().extension() == ".uabstrace";
  EXPECT_EQ(files, 2u);
  EXPECT_EQ(TraceStore::forDir(c.trace_dir)->recorded(), 2u);
}

}  // namespace
}  // namespace uabs::traffic
