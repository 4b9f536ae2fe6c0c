// Scenario preparation before SUMO runs (SUMO-free): the small XML reader, .sumocfg
// options, additional files that write outputs, and the command line uabs builds.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "scenario.hpp"
#include "sumo_test_util.hpp"
#include "uabs/core/error.hpp"

namespace uabs::traffic::sumo_detail {
namespace {

using ::testing::HasSubstr;
using uabs::traffic::testing::TempDir;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Xml, ScansElementsAttributesAndEntities) {
  const auto e = scanXml(R"(<?xml version="1.0"?>
<!-- a comment <with> tags -->
<!DOCTYPE x [<!ENTITY y "z">]>
<root a="1" b='two &amp; &lt;3&gt; &#65;&#x42;'>
  <child value="x"/>
  <child><![CDATA[ <not a tag> ]]></child>
</root>
)", "f.xml");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].name, "root");
  EXPECT_EQ(*e[0].attribute("b"), "two & <3> AB");
  EXPECT_EQ(e[0].line, 4);
  EXPECT_EQ(e[1].depth, 1);
  EXPECT_EQ(*e[1].attribute("value"), "x");
  EXPECT_EQ(e[2].attribute("value"), nullptr);
}

TEST(Xml, MalformedXmlNamesFileAndLine) {
  EXPECT_THAT(errorOf([] { scanXml("<a>\n<b>\n</a>", "f.xml"); }), HasSubstr("f.xml: line 3: malformed XML: closing tag </a> does not match <b>"));
  EXPECT_THAT(errorOf([] { scanXml("<a x=1/>", "f.xml"); }), HasSubstr("needs a quoted value"));
  EXPECT_THAT(errorOf([] { scanXml("<a>", "f.xml"); }), HasSubstr("never closed"));
  EXPECT_THAT(errorOf([] { scanXml("<a x=\"&nope;\"/>", "f.xml"); }), HasSubstr("unknown entity"));
  EXPECT_THAT(errorOf([] { scanXml("<a/><b/>", "f.xml"); }), HasSubstr("second root"));
  EXPECT_THAT(errorOf([] { scanXml("just text", "f.xml"); }), HasSubstr("no XML element"));
  EXPECT_THAT(errorOf([] { scanXml("<a x=\"1\" x=\"2\"/>", "f.xml"); }), HasSubstr("appears twice"));
}

struct Files {
  TempDir dir;
  std::string path(const std::string& name) const { return (dir.path() / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }
};

TEST(SumoCfg, ReadsOptionsSynonymsAndFileLists) {
  Files f;
  f.write("run.sumocfg", R"(<configuration>
  <input><net value="n.net.xml"/><route-files value="a.rou.xml, sub/b.rou.xml"/></input>
  <output><tripinfo-output value="trips.xml"/></output>
</configuration>)");
  const auto cfg = readSumoCfg(f.path("run.sumocfg"));
  ASSERT_NE(cfg.find("net-file"), nullptr);
  EXPECT_EQ(cfg.find("tripinfo-output")->section, "output");
  EXPECT_EQ(cfg.files("route-files"), (std::vector<std::string>{f.path("a.rou.xml"), f.path("sub/b.rou.xml")}));
  f.write("html.sumocfg", "<html><body/></html>");
  EXPECT_THAT(errorOf([&] { readSumoCfg(f.path("html.sumocfg")); }), HasSubstr("not a SUMO configuration"));
  EXPECT_THAT(errorOf([&] { readSumoCfg(f.path("none.sumocfg")); }), HasSubstr("none.sumocfg: SUMO configuration does not exist"));
}

TEST(SumoCfg, FindsAdditionalFilesThatWriteOutputs) {
  Files f;
  f.write("det.add.xml", R"(<additional><e1Detector id="d" lane="e_0" pos="5" freq="60" file="e1.xml"/></additional>)");
  f.write("vt.add.xml", R"(<additional><vType id="car"/><rerouter id="r" edges="e" file="defs.xml"/></additional>)");
  bool inspected = false;
  EXPECT_THAT(additionalOutput(f.path("det.add.xml"), inspected), HasSubstr("<e1Detector file=\"e1.xml\">"));
  EXPECT_TRUE(inspected);
  EXPECT_EQ(additionalOutput(f.path("vt.add.xml"), inspected), "");
}

TEST(SumoCfg, CommandLineKeepsOutputsOutOfTheScenarioFolder) {
  Files f;
  f.write("n.net.xml", "<net/>");
  f.write("r.rou.xml", "<routes/>");
  f.write("det.add.xml", R"(<additional><e1Detector id="d" lane="e_0" pos="5" freq="60" file="e1.xml"/></additional>)");
  f.write("vt.add.xml", R"(<additional><vType id="car"/></additional>)");
  f.write("run.sumocfg", R"(<sumoConfiguration>
  <input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/><additional-files value="vt.add.xml,det.add.xml"/></input>
  <output><tripinfo-output value="tripinfos.xml"/><save-state.prefix value="state"/></output>
  <report><log value="sumo_log.txt"/><no-step-log value="true"/></report>
</sumoConfiguration>)");
  SumoConfig c;
  c.sumocfg = f.path("run.sumocfg");
  const TempDir run;
  const auto s = prepareScenario(c, run.str(), run.str() + "/err.log", false);
  auto value = [&](const std::string& option) {
    const auto it = std::find(s.base_args.begin(), s.base_args.end(), "--" + option);
    return it == s.base_args.end() ? std::string("(absent)") : *(it + 1);
  };
  EXPECT_EQ(value("tripinfo-output"), "/dev/null");
  EXPECT_EQ(value("log"), "/dev/null");
  EXPECT_EQ(value("save-state.prefix"), run.str() + "/state");
  EXPECT_EQ(value("error-log"), run.str() + "/err.log");
  EXPECT_EQ(value("additional-files"), f.path("vt.add.xml")) << "the detector file is left out";
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_THAT(s.warnings[0], HasSubstr("det.add.xml: additional file left out"));
  EXPECT_EQ(value("step-length"), "1");
  EXPECT_EQ(s.net_file, f.path("n.net.xml"));
  const auto args = argumentsFor(s, 77);
  EXPECT_EQ(args[args.size() - 2], "--seed");
  EXPECT_EQ(args.back(), "77");

  // keep: the detector file is loaded; an extra additional file is appended.
  c.output_additionals = OutputAdditionals::Keep;
  c.additional_files = {f.path("vt.add.xml")};
  const auto k = prepareScenario(c, run.str(), run.str() + "/err.log", false);
  EXPECT_EQ(k.additional_files.size(), 3u);

  // Missing files are named with where they were named.
  std::filesystem::remove(f.path("r.rou.xml"));
  EXPECT_THAT(errorOf([&] { prepareScenario(c, run.str(), "e", false); }),
              HasSubstr("run.sumocfg: route-files (line 2): route file " + f.path("r.rou.xml") + " does not exist"));
  c.sumocfg.clear();
  c.net_file = f.path("nonet.net.xml");
  EXPECT_THAT(errorOf([&] { prepareScenario(c, run.str(), "e", false); }), HasSubstr("sumo.net_file: net file"));
}

TEST(SumoCfg, ConfigFieldsAreStrict) {
  SumoTrafficConfig c;
  const auto j = config::parseJson(R"({"sumo": {"sumocfg": "a.sumocfg", "backend": "traci", "port": 70000}})", "task.json");
  EXPECT_THAT(errorOf([&] { config::readConfig(j, c, "task.json"); }), HasSubstr("task.json: sumo.port: must be in [0, 65535]"));
  const auto k = config::parseJson(R"({"sumo": {"sumocfg": "a.sumocfg", "backend": "libsumo"}})", "task.json");
  EXPECT_THAT(errorOf([&] { config::readConfig(k, c, "task.json"); }), HasSubstr("choose one of: embedded, traci"));
  const auto m = config::parseJson(R"({"sumo": {"backend": "embedded"}})", "task.json");
  SumoTrafficConfig fresh;
  EXPECT_THAT(errorOf([&] { config::readConfig(m, fresh, "task.json"); }), HasSubstr("sumo.sumocfg: give a .sumocfg, a net_file or an osm_file"));
  const auto ok = config::parseJson(R"({"sumo": {"sumocfg": "a.sumocfg", "gui": {"enabled": true, "realtime": 2}},
    "penetration_rate": 0.25, "seed_policy": "per_episode", "mode": "replay"})", "task.json");
  c = SumoTrafficConfig{};
  config::readConfig(ok, c, "task.json");
  EXPECT_EQ(c.penetration(), 0.25);
  EXPECT_EQ(c.seed_policy, SumoSeedPolicy::PerEpisode);
  EXPECT_TRUE(c.sumo.gui.enabled);
  // The factory's view of a GUI task: TraCI, launched, live.
  const auto e = effectiveConfig(c);
  EXPECT_EQ(e.sumo.backend, SumoBackend::Traci);
  EXPECT_EQ(e.mode, TrafficMode::Live);
  // Written back with every field.
  EXPECT_EQ(config::toJson(c)["sumo"]["step_length_s"], 1.0);
  EXPECT_FALSE(config::describe<SumoTrafficConfig>().empty());
}

TEST(SumoCfg, SeedsAreInSumosRange) {
  EXPECT_EQ(sumoSeedFor(SumoSeedPolicy::Fixed, 42, 999), 42u);
  std::set<std::uint32_t> seen;
  for (std::uint64_t s = 0; s < 1000; ++s) {
    const auto v = sumoSeedFor(SumoSeedPolicy::PerEpisode, 42, s);
    EXPECT_LT(v, 2147483647u);
    seen.insert(v);
    EXPECT_EQ(v, sumoSeedFor(SumoSeedPolicy::PerEpisode, 42, s));
  }
  EXPECT_EQ(seen.size(), 1000u);
  EXPECT_EQ(sumoSeedFor(SumoSeedPolicy::Given, 42, 77), 77u);
}

TEST(SumoCfg, ResolvePathsMakesNamesAbsolute) {
  SumoConfig c;
  c.sumocfg = "scen/run.sumocfg";
  c.route_files = {"/abs/r.xml", "rel/r.xml"};
  c.binary = "sumo";
  resolvePaths(c, "/base");
  EXPECT_EQ(c.sumocfg, "/base/scen/run.sumocfg");
  EXPECT_EQ(c.route_files, (std::vector<std::string>{"/abs/r.xml", "/base/rel/r.xml"}));
  EXPECT_EQ(c.binary, "sumo");
  EXPECT_EQ(c.net_file, "");
}

// The operating area of the task streams and of `uabs live` (one rule, centredArea):
// centred in the net, a side longer than the net's is the net's side exactly.
TEST(OperatingArea, CentredInTheNetAndClippedToIt) {
  const Area net{0.0, 0.0, 1513.24, 916.5};  // sumo_scenarios/default's convBoundary
  const Area a = centredArea(net, std::array<double, 2>{1500.0, 900.0});
  EXPECT_NEAR(a.x_min, 6.62, 1e-9);  // 756.62 - 750
  EXPECT_NEAR(a.x_max, 1506.62, 1e-9);
  EXPECT_NEAR(a.y_min, 8.25, 1e-9);  // 458.25 - 450
  EXPECT_NEAR(a.y_max, 908.25, 1e-9);
  // Inside the net, no side is clipped: the centre minus (plus) half the size, the very
  // operations of the rule uabs live had before (so its areas keep their bits).
  EXPECT_EQ(a.x_min, 0.5 * (net.x_min + net.x_max) - 0.5 * 1500.0);
  EXPECT_EQ(a.y_max, 0.5 * (net.y_min + net.y_max) + 0.5 * 900.0);
  const Area wide = centredArea(Area{-3.83, -6.18, 1509.41, 910.32}, std::array<double, 2>{3000.0, 100.0});
  EXPECT_EQ(wide.x_min, -3.83);  // clipped: the net's own bounds, bit for bit
  EXPECT_EQ(wide.x_max, 1509.41);
  EXPECT_NEAR(wide.y_min, 402.07, 1e-9);
  EXPECT_NEAR(wide.y_max, 502.07, 1e-9);
  const Area whole = centredArea(net, std::nullopt);
  EXPECT_EQ(whole.x_min, net.x_min);
  EXPECT_EQ(whole.y_max, net.y_max);
}

TEST(OperatingArea, ScenarioFileIsTheSumocfgElseTheNetElseTheOsmExtract) {
  SumoConfig c;
  c.osm_file = "city.osm.xml";
  EXPECT_EQ(scenarioFile(c), "city.osm.xml");
  c.net_file = "city.net.xml";
  EXPECT_EQ(scenarioFile(c), "city.net.xml");
  c.sumocfg = "city.sumocfg";
  EXPECT_EQ(scenarioFile(c), "city.sumocfg");
}

}  // namespace
}  // namespace uabs::traffic::sumo_detail
