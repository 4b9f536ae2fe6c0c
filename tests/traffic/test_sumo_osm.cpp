// A task on a net made from OpenStreetMap (../shared/scenarios/osm, skipped when absent):
// netconvert with an argument vector, then a synthetic task on the result.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "sumo_test_util.hpp"
#include "uabs/core/error.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::traffic {
namespace {

using namespace testing;
using ::testing::HasSubstr;

std::string osmExtract() { return std::string(UABS_SOURCE_DIR) + "/../shared/scenarios/osm/badhersfeld_bbox.osm.xml.gz"; }

TEST(SumoOsm, SyntheticTaskOnAConvertedOsmNet) {
  if (!fs::exists(osmExtract())) GTEST_SKIP() << "OSM extract not found at " << osmExtract();
  TempDir out;
  const fs::path folder = fs::path(osmExtract()).parent_path();
  const auto before = snapshot(folder);
  SumoTrafficConfig c;
  c.sumo.osm_file = osmExtract();
  c.sumo.output_dir = out.str();  // the converted net is cached here
  SyntheticDemandConfig d;
  d.g_min = d.g_max = 15;
  d.depart_max_step = 20;
  const auto tasks = generateSyntheticTasks(c.sumo, d, 1, 3);
  ASSERT_EQ(tasks.front().demand.vehicles.size(), 15u);
  SumoTraffic s(synthesizedTaskConfig(c, tasks.front()));
  const auto frames = run(s, 0, 100);
  EXPECT_GT(vehicleSteps(frames), 100u);
  std::size_t nets = 0;
  for (const auto& e : fs::directory_iterator(out.path())) nets += e.path().string().find("osm-") != std::string::npos && e.path().extension() == ".gz";
  EXPECT_EQ(nets, 1u) << "converted once, then reused";
  EXPECT_EQ(before, snapshot(folder));
}

TEST(SumoOsm, BadOsmFileIsReportedWithNetconvertsMessage) {
  TempDir out;
  const std::string bad = out.str() + "/bad.osm.xml";
  std::ofstream(bad) << "<osm><node id=\"1\" lat=\"x\"</osm>";
  try {
    convertOsm(bad, out.str() + "/bad.net.xml");
    FAIL() << "expected an error";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.osm.xml: netconvert failed"));
  }
  EXPECT_FALSE(fs::exists(out.str() + "/bad.net.xml"));
}

}  // namespace
}  // namespace uabs::traffic
