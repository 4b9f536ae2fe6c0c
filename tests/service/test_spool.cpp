// Spool scanning: the protocol and the arrival order (task files: tests/tasks/test_task_files.cpp).

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "support/test_util.hpp"
#include "uabs/service/spool.hpp"

namespace fs = std::filesystem;
using namespace uabs;
using namespace uabs::service;

TEST(Spool, TakesReadyFilesInArrivalOrder) {
  const auto dir = test::freshDir("spool_order");
  test::dropFile(dir, "zz.json", "{}");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  test::dropFile(dir, "aa.json", "{}");
  { std::ofstream(dir / ".hidden.json") << "{}"; }
  { std::ofstream(dir / "writing.json.part") << "{"; }
  { std::ofstream(dir / "x.tmp") << "{"; }
  { std::ofstream(dir / (takenName(3, "old.json"))) << "{}"; }
  fs::create_directories(dir / "sub");
  const auto files = scanSpool(dir, 0.0);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].name, "zz.json");  // renamed in first
  EXPECT_EQ(files[1].name, "aa.json");
  // A file modified just now is left while it settles.
  EXPECT_TRUE(scanSpool(dir, 30.0).empty());
}

TEST(Spool, TakenNamesRoundTrip) {
  const auto t = parseTakenName(takenName(42, "city-1.osm.xml.gz"));
  ASSERT_TRUE(t);
  EXPECT_EQ(t->seq, 42);
  EXPECT_EQ(t->name, "city-1.osm.xml.gz");
  EXPECT_FALSE(parseTakenName("a.json"));
  EXPECT_FALSE(parseTakenName(".uabs-taken-x-a.json"));
  EXPECT_EQ(seqName(7, "a.json"), "000007-a.json");
  EXPECT_TRUE(isInProgressName(takenName(1, "a.json")));
}
