// The held-out evaluation of `uabs experiment` (experiment/heldout.hpp): it never changes
// the stream's results, the learners' state or CoMPS's experience store, and logs one line
// per (method, seed, i, held-out task, n).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <unistd.h>

#include "uabs/core/error.hpp"
#include "uabs/experiment/experiment.hpp"
#include "uabs/runner/experiment_config.hpp"
#include "support/run_compare.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace uabs;

fs::path scratchRoot() { return run_compare::scratchRoot("heldout"); }
[[maybe_unused]] ::testing::Environment* const kRemoveScratch = run_compare::removeWhenPassed(scratchRoot());
fs::path scratch(const std::string& name) { return run_compare::scratch(scratchRoot(), name); }
using run_compare::lines;
using run_compare::readText;
using run_compare::withoutWallTimes;

/// Every file under `folder`, by relative path, with its bytes.
std::map<std::string, std::string> files(const fs::path& folder) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(folder))
    if (e.is_regular_file()) out[fs::relative(e.path(), folder).string()] = readText(e.path());
  return out;
}

const std::vector<std::string> kSmall{"experiment.tasks=6", "experiment.episodes=5", "experiment.seeds=[3]",
                                      "experiment.methods=[\"transfer\",\"comps\"]", "experiment.workers=1",
                                      "log.keep_experience=true"};

runner::ExperimentConfig small(std::vector<std::string> extra) {
  std::vector<std::string> o = kSmall;
  o.insert(o.end(), extra.begin(), extra.end());
  return runner::loadExperimentConfig("toy", o);
}

TEST(Heldout, OffByDefault) {
  EXPECT_EQ(runner::loadExperimentConfig("toy").heldout.tasks, 0);
  EXPECT_EQ(runner::loadExperimentConfig("urban").heldout.tasks, 0);
}

TEST(Heldout, ChangesNoStreamResultNorTheStoreAndLogsEveryCell) {
  const fs::path off = scratch("off");
  const fs::path on = scratch("on");
  experiment::runExperiment(small({}), off, {});
  experiment::runExperiment(
      small({"heldout.tasks=2", "heldout.after=[0,2,5]", "heldout.episodes=[0,1,3]"}), on, {});
  for (const std::string method : {"transfer", "comps"}) {
    const fs::path a = off / method / "seed_3";
    const fs::path b = on / method / "seed_3";
    ASSERT_TRUE(fs::exists(b / "done.json")) << method;
    // The stream's results, episode by episode, and the initialisations theta_i^0.
    EXPECT_EQ(lines(a / "tasks.jsonl"), lines(b / "tasks.jsonl")) << method;
    EXPECT_EQ(lines(a / "episodes.jsonl"), lines(b / "episodes.jsonl")) << method;
    EXPECT_EQ(files(a / "init"), files(b / "init")) << method;
    EXPECT_FALSE(fs::exists(a / "heldout.jsonl"));
    // 3 positions x 2 held-out tasks x 3 values of n.
    const auto h = lines(b / "heldout.jsonl");
    ASSERT_EQ(h.size(), 3u * 2u * 3u) << method;
    std::set<std::tuple<int, int, int>> cells;
    for (const auto& l : h) {
      EXPECT_EQ(l.at("method"), method);
      EXPECT_EQ(l.at("seed"), 3);
      EXPECT_GE(l.at("packets").get<double>(), 0.0);
      cells.insert({l.at("after_task").get<int>(), l.at("heldout_task").get<int>(), l.at("episodes_n").get<int>()});
    }
    EXPECT_EQ(cells.size(), h.size());
  }
  // CoMPS's experience store is byte-identical with and without the held-out evaluation.
  const auto store_off = files(off / "comps" / "seed_3" / "store");
  ASSERT_FALSE(store_off.empty());
  EXPECT_EQ(store_off, files(on / "comps" / "seed_3" / "store"));
  // The summary gains the held-out section and nothing else changes.
  json s_off = withoutWallTimes(json::parse(readText(off / "summary.json")));
  json s_on = withoutWallTimes(json::parse(readText(on / "summary.json")));
  ASSERT_TRUE(s_on.contains("heldout"));
  EXPECT_FALSE(s_off.contains("heldout"));
  EXPECT_EQ(s_on["heldout"]["rows"].size(), 2u * 3u * 3u);
  EXPECT_EQ(s_on["heldout"]["paired"].size(), 3u * 3u);
  s_on.erase("heldout");
  EXPECT_EQ(s_off, s_on);
  EXPECT_NE(readText(on / "summary.md").find("Packets after n episodes on unseen tasks"), std::string::npos);
  EXPECT_EQ(readText(off / "summary.md").find("unseen"), std::string::npos);
}

// A pair's cost is its own thread's CPU time, split into the stream and the held-out
// evaluation: with two pairs running at once, each pair's CPU seconds stay within its wall
// seconds (the process's CPU time would not), and the summary's per-method figure is the
// pairs' mean.
TEST(Heldout, CpuTimeIsThePairsOwnThread) {
  const fs::path out = scratch("cpu");
  experiment::runExperiment(small({"heldout.tasks=1", "heldout.after=[5]", "heldout.episodes=[0,2]",
                                "experiment.workers=2", "experiment.seeds=[3,4]"}),
                         out, {});
  const json s = json::parse(readText(out / "summary.json"));
  for (const std::string method : {"transfer", "comps"}) {
    double sum = 0;
    for (const int seed : {3, 4}) {
      const json done = json::parse(readText(out / method / ("seed_" + std::to_string(seed)) / "done.json"));
      const double cpu = done.at("cpu_seconds").get<double>();
      const double heldout_cpu = done.at("heldout_cpu_seconds").get<double>();
      EXPECT_GT(cpu, 0.0) << method;
      EXPECT_GT(heldout_cpu, 0.0) << method;
      EXPECT_LE(cpu + heldout_cpu, done.at("seconds").get<double>() + 0.002) << method << " seed " << seed;
      sum += cpu;
    }
    EXPECT_NEAR(s["methods"][method].at("cpu_seconds_per_pair").get<double>(), sum / 2, 0.001) << method;
    EXPECT_TRUE(s["methods"][method].contains("heldout_cpu_seconds_per_pair")) << method;
  }
  EXPECT_NE(readText(out / "summary.md").find("CPU s/pair"), std::string::npos);
}

TEST(Heldout, PositionsPastTheStreamAreRejected) {
  EXPECT_THROW(experiment::runExperiment(small({"heldout.tasks=1", "heldout.after=[6]"}), scratch("past"), {}),
               ConfigError);
  EXPECT_THROW(small({"heldout.tasks=1", "heldout.episodes=[3,1]"}), ConfigError);
}

}  // namespace
