// Live SUMO on the default scenario that ships with the repo (sumo_scenarios/default):
// both backends, synthetic tasks, seeds, replay, errors. Real SUMO, no mocks.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>

#include <algorithm>
#include <chrono>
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

TEST(SumoDefault, UnknownEdgeIsReportedByNameWithTheTask) {
  TempDir out;
  auto c = onScenario(defaultScenario(), out.str());
  c.name = "tasks.json: task 7";
  DemandVehicle v;
  v.id = "gue7_0";
  v.from = "no_such_edge";
  v.to = "A0A1";
  c.demand.vehicles.push_back(v);
  SumoTraffic s(c);
  try {
    s.reset(0);
    FAIL() << "expected an error";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_edge"));
    EXPECT_THAT(e.what(), HasSubstr("tasks.json: task 7"));
    EXPECT_THAT(e.what(), HasSubstr("gue7_0"));
    EXPECT_THAT(e.what(), HasSubstr("default.net.xml.gz"));
  }
}

/// A net of two roads that do not meet, made with netconvert (argument vector, no shell).
std::string disconnectedNet(const fs::path& dir) {
  std::ofstream(dir / "n.nod.xml") << R"(<nodes><node id="a" x="0" y="0"/><node id="b" x="200" y="0"/>
<node id="c" x="0" y="500"/><node id="d" x="200" y="500"/></nodes>)";
  std::ofstream(dir / "n.edg.xml") << R"(<edges><edge id="ab" from="a" to="b" numLanes="1" speed="13.9"/>
<edge id="cd" from="c" to="d" numLanes="1" speed="13.9"/></edges>)";
  const std::string net = (dir / "two.net.xml").string();
  const auto netconvert = sumo_detail::findExecutable("netconvert");
  if (netconvert.empty()) throw std::runtime_error("netconvert not installed");
  sumo_detail::ServerProcess p(netconvert,
                               {"--node-files", (dir / "n.nod.xml").string(), "--edge-files", (dir / "n.edg.xml").string(),
                                "--no-turnarounds", "true", "-o", net},
                               dir.string(), (dir / "netconvert.log").string());
  p.stop(std::chrono::milliseconds(20000));
  if (!fs::exists(net)) throw std::runtime_error("netconvert failed: " + p.logTail());
  return net;
}

TEST(SumoDefault, UnroutableGroundUserIsSkippedWithAWarningOrFails) {
  TempDir out;
  SumoTrafficConfig c;
  c.sumo.net_file = disconnectedNet(out.path());
  c.sumo.output_dir = out.str();
  DemandVehicle ok, lost;
  ok.id = "ok";
  ok.from = ok.to = "ab";
  lost.id = "lost";
  lost.from = "ab";
  lost.to = "cd";
  DemandVehicle jump;  // an explicit route whose edges do not connect
  jump.id = "jump";
  jump.edges = {"ab", "cd"};
  c.demand.vehicles = {ok, lost, jump};
  {
    SumoTraffic s(c);
    s.reset(0);
    ASSERT_EQ(s.warnings().size(), 2u);
    EXPECT_THAT(s.warnings()[0], HasSubstr("lost"));
    EXPECT_THAT(s.warnings()[0], HasSubstr("cannot be routed"));
    EXPECT_THAT(s.warnings()[1], HasSubstr("ground user jump cannot be added"));
    std::set<std::string> seen;
    for (int k = 0; k < 10; ++k) {
      s.step();
      for (const auto& v : s.vehicles()) seen.insert(s.name(v.id));
    }
    EXPECT_EQ(seen, std::set<std::string>{"ok"});
  }
  c.unroutable = Unroutable::Fail;
  SumoTraffic s(c);
  try {
    s.reset(0);
    FAIL() << "expected an error";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("ground user lost cannot be routed"));
  }
}

TEST(SumoDefault, MissingAndMalformedFilesAreNamed) {
  TempDir out;
  auto expectConfigError = [&](const SumoTrafficConfig& c, const std::string& needle) {
    try {
      SumoTraffic s(c);
      s.reset(0);
      ADD_FAILURE() << "expected an error naming " << needle;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(needle));
    }
  };
  // A .sumocfg that does not exist.
  expectConfigError(onScenario(out.str() + "/nope.sumocfg", out.str()), "nope.sumocfg");
  // A malformed .sumocfg (names the line).
  std::ofstream(out.path() / "bad.sumocfg") << "<sumoConfiguration>\n  <input>\n    <net-file value=\"x.net.xml\">\n</sumoConfiguration>\n";
  expectConfigError(onScenario(out.str() + "/bad.sumocfg", out.str()), "bad.sumocfg: line 4");
  // A .sumocfg whose net does not exist.
  std::ofstream(out.path() / "nonet.sumocfg")
      << "<sumoConfiguration><input><net-file value=\"missing.net.xml\"/></input></sumoConfiguration>\n";
  expectConfigError(onScenario(out.str() + "/nonet.sumocfg", out.str()), "missing.net.xml does not exist");
  // A malformed net: SUMO's own message is passed on, with the file.
  std::ofstream(out.path() / "broken.net.xml") << "<net version=\"1.9\"><edge id=\"e\" from=</net>\n";
  SumoTrafficConfig c;
  c.sumo.net_file = out.str() + "/broken.net.xml";
  c.sumo.output_dir = out.str();
  expectConfigError(c, "broken.net.xml");
  c.sumo.backend = SumoBackend::Traci;
  expectConfigError(c, "broken.net.xml");
}

TEST(SumoDefault, OnlyOneLiveEmbeddedSimulationPerProcess) {
  TempDir out;
  SumoTraffic a(onScenario(defaultScenario(), out.str()));
  SumoTraffic b(onScenario(defaultScenario(), out.str()));
  a.reset(0);
  try {
    b.reset(0);
    FAIL() << "expected an error";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("one simulation per process"));
  }
  a.step();  // a is untouched
  a.close();
  EXPECT_NO_THROW(b.reset(0));
  // TraCI sources run next to an embedded one.
  SumoTraffic c(onScenario(defaultScenario(), out.str(), SumoBackend::Traci));
  EXPECT_NO_THROW(c.reset(0));
  c.step();
  b.step();
}

TEST(SumoDefault, MissingSumoBinaryIsAClearError) {
  TempDir out;
  auto c = onScenario(defaultScenario(), out.str(), SumoBackend::Traci);
  c.sumo.binary = "sumo-not-installed-here";
  try {
    SumoTraffic s(c);
    FAIL() << "expected an error";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("SUMO is not installed"));
    EXPECT_THAT(e.what(), HasSubstr("sumo-not-installed-here"));
  }
}

TEST(SumoDefault, ServerThatDiesMidEpisodeIsReportedAndResetRecovers) {
  TempDir out;
  SumoTraffic s(onScenario(defaultScenario(), out.str(), SumoBackend::Traci));
  s.reset(0);
  for (int k = 0; k < 5; ++k) s.step();
  ASSERT_GT(s.serverPid(), 0);
  ::kill(s.serverPid(), SIGKILL);
  try {
    s.step();
    s.step();
    FAIL() << "expected an error";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("died"));
    EXPECT_THAT(e.what(), HasSubstr("signal 9"));
  }
  EXPECT_THROW(s.step(), SimulationError);
  s.reset(0);  // a new server
  s.step();
  EXPECT_EQ(s.time(), 1);
}

TEST(SumoDefault, HungServerIsKilledByTheStepTimeout) {
  TempDir out;
  auto c = onScenario(defaultScenario(), out.str(), SumoBackend::Traci);
  c.sumo.step_timeout_s = 2.0;
  SumoTraffic s(c);
  s.reset(0);
  s.step();
  ::kill(s.serverPid(), SIGSTOP);  // the server stops answering
  const auto t0 = std::chrono::steady_clock::now();
  try {
    s.step();
    FAIL() << "expected an error";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no answer"));
    EXPECT_THAT(e.what(), HasSubstr("within 2 s"));
  }
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(waited, 1.9);
  EXPECT_LT(waited, 8.0);
}

/// Embedded libsumo cannot be interrupted: a call that does not return within its timeout
/// ends the process with kEmbeddedHangExitStatus and a message naming the call and the
/// keys. The slow call is real: SUMO loading a net much larger than the timeout allows.
TEST(SumoDefaultDeathTest, EmbeddedCallThatDoesNotReturnInTimeEndsTheProcess) {
  TempDir out;
  const std::string netgenerate = sumo_detail::findExecutable("netgenerate");
  if (netgenerate.empty()) GTEST_SKIP() << "netgenerate (package sumo) not installed";
  const std::string net = out.str() + "/big.net.xml";
  {
    sumo_detail::ServerProcess gen(netgenerate, {"--grid", "--grid.number", "60", "--grid.length", "100", "-o", net},
                                   out.str(), out.str() + "/netgenerate.log");
    gen.stop(std::chrono::milliseconds(120000));
    ASSERT_TRUE(std::filesystem::exists(net)) << gen.logTail();
  }
  std::ofstream(out.str() + "/big.sumocfg") << "<configuration><input><net-file value=\"big.net.xml\"/></input>"
                                               "<time><end value=\"100\"/></time></configuration>\n";
  auto c = onScenario(out.str() + "/big.sumocfg", out.str());
  c.sumo.connect_timeout_s = 0.1;  // loading this net takes seconds
  c.sumo.step_timeout_s = 0.1;
  EXPECT_EXIT(
      {
        SumoTraffic s(c);
        s.reset(0);
      },
      ::testing::ExitedWithCode(kEmbeddedHangExitStatus), "did not finish the start within 0.1 s \\(sumo.step_timeout_s");
}

TEST(SumoDefault, ConnectToNothingTimesOut) {
  TempDir out;
  auto c = onScenario(defaultScenario(), out.str(), SumoBackend::Traci);
  c.sumo.server = SumoServer::Connect;
  c.sumo.port = sumo_detail::freeTcpPort();
  c.sumo.connect_timeout_s = 1.5;
  SumoTraffic s(c);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    s.reset(0);
    FAIL() << "expected an error";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot connect"));
    EXPECT_THAT(e.what(), HasSubstr(std::to_string(c.sumo.port)));
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 6.0);
}

/// The agent as one TraCI client among two: a Python traci client (order 2) steps the
/// same server, as a network simulator or a signal controller would.
TEST(SumoDefault, RunsNextToAnotherTraciClient) {
  TempDir out;
  const std::string python = sumo_detail::findExecutable("python3");
  if (python.empty()) GTEST_SKIP() << "python3 not installed";
  const int port = sumo_detail::freeTcpPort();
  const fs::path script = out.path() / "client.py";
  std::ofstream(script) << "import sys\nsys.path.append('/usr/share/sumo/tools')\nimport traci\n"
                           "traci.init(port=int(sys.argv[1]), numRetries=30)\ntraci.setOrder(2)\n"
                           "steps = 0\n"
                           "while steps < 80:\n    traci.simulationStep()\n    steps += 1\n"
                           "print('python client stepped', steps, 'to', traci.simulation.getTime(), flush=True)\n"
                           "traci.close()\n";
  auto c = onScenario(defaultScenario(), out.str(), SumoBackend::Traci);
  c.sumo.port = port;
  c.sumo.num_clients = 2;
  c.sumo.client_order = 1;
  std::vector<NamedFrame> shared;
  {
    sumo_detail::ServerProcess client(python, {script.string(), std::to_string(port)}, out.str(), out.str() + "/client.log");
    SumoTraffic s(c);
    shared = run(s, 0, 50);
    s.close();
    client.stop(std::chrono::milliseconds(20000));
    EXPECT_THAT(client.logTail(), HasSubstr("python client stepped 80"));
  }
  // Sharing the server does not change the traffic.
  SumoTraffic alone(onScenario(defaultScenario(), out.str()));
  EXPECT_TRUE(sameFrames(shared, run(alone, 0, 50)));
}

/// Connected (not launched) to a server that stops answering: the watchdog shuts the
/// connection down, the step fails with a message instead of hanging.
TEST(SumoDefault, HungConnectedServerTimesOutWithoutKillingIt) {
  TempDir out;
  const int port = sumo_detail::freeTcpPort();
  sumo_detail::ServerProcess server(sumo_detail::findExecutable("sumo"),
                                    {"-c", defaultScenario(), "--remote-port", std::to_string(port), "--seed", "42",
                                     "--no-step-log", "true", "--no-warnings", "true"},
                                    out.str(), out.str() + "/server.log");
  auto c = onScenario(defaultScenario(), out.str(), SumoBackend::Traci);
  c.sumo.server = SumoServer::Connect;
  c.sumo.port = port;
  c.sumo.step_timeout_s = 2.0;
  SumoTraffic s(c);
  s.reset(0);  // adopts the server's simulation
  EXPECT_EQ(s.sumoSeed(), 42u) << "the adopted simulation's seed is read from the server";
  s.step();
  ::kill(server.pid(), SIGSTOP);
  try {
    s.step();
    FAIL() << "expected an error";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no answer"));
    EXPECT_THAT(e.what(), HasSubstr("connection was shut down"));
  }
  EXPECT_TRUE(server.alive()) << "a server we only connected to is not ours to kill";
  ::kill(server.pid(), SIGKILL);
}

TEST(SumoDefault, NothingIsWrittenIntoTheScenarioFolder) {
  TempDir out;
  const fs::path folder = fs::path(defaultScenario()).parent_path();
  const auto before = snapshot(folder);
  for (const auto backend : {SumoBackend::Embedded, SumoBackend::Traci}) {
    SumoTraffic s(onScenario(defaultScenario(), out.str(), backend));
    run(s, 0, 30);
    run(s, 1, 30);
  }
  EXPECT_EQ(before, snapshot(folder));
}

TEST(SumoDefault, ExtraArgumentsMayNotRepeatAnOptionUabsSets) {
  TempDir out;
  auto c = onScenario(defaultScenario(), out.str());
  c.sumo.extra_args = {"--time-to-teleport", "100", "--seed", "3"};
  try {
    SumoTraffic s(c);
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sumo.extra_args[2]"));
    EXPECT_THAT(e.what(), HasSubstr("--seed"));
  }
  c.sumo.extra_args = {"--time-to-teleport", "100"};
  SumoTraffic s(c);
  EXPECT_NO_THROW(s.reset(0));
}

}  // namespace
}  // namespace uabs::traffic
