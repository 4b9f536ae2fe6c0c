// Live SUMO on the default scenario (sumo_scenarios/default) when something goes wrong:
// unknown edges, unroutable users, missing files and binaries, a server that dies, hangs
// or is not there, an embedded call that never returns, other TraCI clients, options that
// clash. Real SUMO, no mocks. What works: test_sumo_default.cpp.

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
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::traffic {
namespace {

using namespace testing;
using ::testing::HasSubstr;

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
