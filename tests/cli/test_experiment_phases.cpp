// `uabs experiment --prepare / --pair / --shard / --summarize`: the phases as separate
// invocations (a cluster's job array) give the results of one run.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

#include "process.hpp"
#include "service/process_util.hpp"
#include "uabs/core/config_fields.hpp"
#include "support/run_compare.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using uabs::testing_support::runUabs;

fs::path scratchRoot() { return uabs::run_compare::scratchRoot("phases"); }
[[maybe_unused]] ::testing::Environment* const kRemoveScratch = uabs::run_compare::removeWhenPassed(scratchRoot());
fs::path scratch(const std::string& name) { return uabs::run_compare::scratch(scratchRoot(), name); }
using uabs::run_compare::lines;
using uabs::run_compare::readText;
using uabs::run_compare::withoutWallTimes;

// 3 methods (two learners and a reference, listed reference first so that the pair
// index differs from the learners-first schedule of a plain run) x 2 seeds.
const std::vector<std::string> kGrid{"toy", "--methods", "random,conventional,comps", "--set", "experiment.seeds=[4,7]",
                                     "-K", "3", "-N", "4"};
const std::vector<std::pair<std::string, std::uint64_t>> kPairs{{"random", 4},       {"random", 7},
                                                                 {"conventional", 4}, {"conventional", 7},
                                                                 {"comps", 4},        {"comps", 7}};

std::vector<std::string> args(const fs::path& out, std::vector<std::string> extra) {
  std::vector<std::string> a{"experiment"};
  a.insert(a.end(), kGrid.begin(), kGrid.end());
  a.push_back("--out");
  a.push_back(out.string());
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

void expectSameResults(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(withoutWallTimes(json::parse(readText(a / "summary.json"))),
            withoutWallTimes(json::parse(readText(b / "summary.json"))));
  for (const auto& [method, seed] : kPairs) {
    const fs::path pa = a / method / ("seed_" + std::to_string(seed)), pb = b / method / ("seed_" + std::to_string(seed));
    EXPECT_EQ(lines(pa / "tasks.jsonl"), lines(pb / "tasks.jsonl")) << method << " " << seed;
    EXPECT_EQ(lines(pa / "episodes.jsonl"), lines(pb / "episodes.jsonl")) << method << " " << seed;
  }
}

fs::path plainRun() {
  static const fs::path out = [] {
    const fs::path p = scratch("plain");
    const auto r = runUabs(args(p, {}));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return p;
  }();
  return out;
}

TEST(ExperimentPhases, CountAndListPairsInTheDocumentedOrder) {
  const auto count = runUabs({"experiment", "toy", "--methods", "random,conventional,comps", "--set",
                              "experiment.seeds=[4,7]", "--count-pairs"});
  ASSERT_EQ(count.exit_code, 0) << count.output;
  EXPECT_EQ(count.output, "6\n");
  const fs::path out = scratch("list");
  const auto list = runUabs(args(out, {"--list-pairs"}));
  ASSERT_EQ(list.exit_code, 0) << list.output;
  std::string expected;
  for (std::size_t i = 0; i < kPairs.size(); ++i)
    expected += std::to_string(i) + "\t" + kPairs[i].first + "\t" + std::to_string(kPairs[i].second) + "\ttodo\n";
  EXPECT_EQ(list.output, expected);
  EXPECT_FALSE(fs::exists(out)) << "a query must not create the run folder";
}

TEST(ExperimentPhases, PairsInAnyOrderThenSummarizeEqualOneRun) {
  const fs::path out = scratch("pairs");
  const auto prepare = runUabs(args(out, {"--prepare"}));
  ASSERT_EQ(prepare.exit_code, 0) << prepare.output;
  EXPECT_NE(prepare.output.find("\n6\n"), std::string::npos) << prepare.output;  // P on stdout
  EXPECT_TRUE(fs::exists(out / "config.json"));
  EXPECT_TRUE(fs::exists(out / "tasks.json"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_EQ(readText(out / "tasks.json"), readText(plainRun() / "tasks.json"));

  std::vector<int> order{0, 1, 2, 3, 4, 5};
  std::shuffle(order.begin(), order.end(), std::mt19937(20261215));
  for (int i : order) {
    const auto r = runUabs(args(out, {"--pair", std::to_string(i)}));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto& [method, seed] = kPairs[static_cast<std::size_t>(i)];
    EXPECT_TRUE(fs::exists(out / method / ("seed_" + std::to_string(seed)) / "done.json")) << i;
    EXPECT_FALSE(fs::exists(out / "summary.json")) << "only --summarize writes the summary";
  }
  // A finished pair run again returns at once and changes nothing.
  const auto before = fs::last_write_time(out / "comps" / "seed_7" / "episodes.jsonl");
  const auto again = runUabs(args(out, {"--pair", "5"}));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("already done"), std::string::npos) << again.output;
  EXPECT_EQ(fs::last_write_time(out / "comps" / "seed_7" / "episodes.jsonl"), before);

  const auto summary = runUabs(args(out, {"--summarize"}));
  ASSERT_EQ(summary.exit_code, 0) << summary.output;
  expectSameResults(plainRun(), out);
  // A complete run's summary.json has exactly the keys it always had, in their order, and
  // is the plain run's text but for the wall and CPU times.
  auto text = [](const fs::path& run) {
    nlohmann::ordered_json s = nlohmann::ordered_json::parse(readText(run / "summary.json"));
    for (auto& [method, row] : s["methods"].items()) row["wall_seconds_per_pair"] = row["cpu_seconds_per_pair"] = 0;
    return s;
  };
  const auto s = text(out);
  std::vector<std::string> keys;
  for (auto& [k, v] : s.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"name", "tasks", "episodes", "skip_tasks", "metric", "methods", "paired"}));
  EXPECT_EQ(s.dump(2), text(plainRun()).dump(2));
  EXPECT_EQ(readText(out / "summary.md").find("Incomplete"), std::string::npos);
}

TEST(ExperimentPhases, ShardsEqualOneRun) {
  const fs::path out = scratch("shards");
  for (const char* shard : {"1/2", "0/2"}) {
    const auto r = runUabs(args(out, {"--shard", shard}));  // no --prepare: a shard prepares what it needs
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  ASSERT_EQ(runUabs(args(out, {"--summarize"})).exit_code, 0);
  expectSameResults(plainRun(), out);
  EXPECT_NE(runUabs(args(out, {"--shard", "2/2"})).exit_code, 0);
  EXPECT_NE(runUabs(args(out, {"--pair", "6"})).exit_code, 0);
  EXPECT_NE(runUabs(args(out, {"--pair", "1", "--summarize"})).exit_code, 0);
}

TEST(ExperimentPhases, AStoppedPairExits75AndResumesToTheSameResult) {
  const fs::path out = scratch("stopped");
  ASSERT_EQ(runUabs(args(out, {"--prepare"})).exit_code, 0);
  const fs::path pair = out / "comps" / "seed_4";
  auto child = uabs::test::spawnUabs(args(out, {"--pair", "4"}), out.parent_path() / "stopped.log");
  ASSERT_TRUE(uabs::test::waitUntil([&] { return fs::exists(pair / "episodes.jsonl"); }, 60));
  ::kill(child.pid, SIGTERM);  // as Slurm at the time limit, or scancel
  const int code = uabs::test::waitExit(child, 60);
  if (code == 75) {
    EXPECT_FALSE(fs::exists(pair / "done.json"));
  } else {
    EXPECT_EQ(code, 0) << child.output();  // it finished before the signal arrived
  }
  for (int i = 0; i < 6; ++i) ASSERT_EQ(runUabs(args(out, {"--pair", std::to_string(i)})).exit_code, 0) << i;
  ASSERT_EQ(runUabs(args(out, {"--summarize"})).exit_code, 0);
  expectSameResults(plainRun(), out);
}

TEST(ExperimentPhases, SummarizeNamesTheMissingPairs) {
  const fs::path out = scratch("missing");
  ASSERT_EQ(runUabs(args(out, {"--prepare"})).exit_code, 0);
  for (int i : {0, 1, 2, 4, 5}) ASSERT_EQ(runUabs(args(out, {"--pair", std::to_string(i)})).exit_code, 0) << i;
  const auto r = runUabs(args(out, {"--summarize"}));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("missing pair conventional s7 (pair 3)"), std::string::npos) << r.output;
  const json s = json::parse(readText(out / "summary.json"));
  ASSERT_TRUE(s.contains("missing_pairs")) << s.dump();
  EXPECT_EQ(s["missing_pairs"], json::parse(R"([{"pair": 3, "method": "conventional", "seed": 7}])"));
  EXPECT_EQ(s["methods"]["conventional"]["seeds"], 1);
  EXPECT_EQ(s["methods"]["comps"]["seeds"], 2);
  EXPECT_NE(readText(out / "summary.md").find("conventional s7 (pair 3)"), std::string::npos);
  // Once the pair is run, the summary is complete again.
  ASSERT_EQ(runUabs(args(out, {"--pair", "3"})).exit_code, 0);
  ASSERT_EQ(runUabs(args(out, {"--summarize"})).exit_code, 0);
  EXPECT_FALSE(json::parse(readText(out / "summary.json")).contains("missing_pairs"));
  expectSameResults(plainRun(), out);
  // Nothing to summarize in an empty folder.
  EXPECT_NE(runUabs(args(scratch("empty"), {"--summarize"})).exit_code, 0);
}

}  // namespace
