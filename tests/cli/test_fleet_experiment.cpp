// `uabs experiment` with a fleet (fleet.size > 1): the logs' fleet totals are the sums of
// their per-UABS columns, the modes run, federated reports its bytes, a rerun resumes,
// the step log shows every UABS, and held-out curves carry every UABS.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "process.hpp"
#include "support/fleet_steps.hpp"
#include "support/test_util.hpp"
#include "uabs/core/config_fields.hpp"

namespace {

namespace fs = std::filesystem;
using uabs::testing_support::runUabs;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("uabs_test_fleet_exp_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

std::vector<nlohmann::json> readLines(const fs::path& file) { return uabs::test::readJsonLines(file); }

std::vector<std::string> fleetRun(const fs::path& out, const std::string& methods, const std::string& mode, int u) {
  return {"experiment", "toy", "-K", "3", "-N", "4", "--seeds", "1", "-o", out.string(), "--methods", methods,
          "--set", "fleet.size=" + std::to_string(u), "--set", "fleet.learning=" + mode, "--set",
          "log.save_initialisations=true"};
}

TEST(FleetExperiment, TotalsAreTheSumsOfThePerUabsColumns) {
  const fs::path out = scratch("sums");
  const auto r = runUabs(fleetRun(out, "comps,hover", "independent", 3));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string method : {"comps", "hover"}) {
    const fs::path pair = out / method / "seed_0";
    const auto episodes = readLines(pair / "episodes.jsonl");
    ASSERT_EQ(episodes.size(), 12u) << method;
    for (const auto& e : episodes) {
      ASSERT_EQ(e["uabs"].size(), 3u);
      double packets = 0.0, served = 0.0;
      std::int64_t deliverable = 0, held = 0;
      for (const auto& u : e["uabs"]) {
        packets += u["packets"].get<double>();
        served += u["served"].get<double>();
        deliverable += u["packets_deliverable"].get<std::int64_t>();
        held += u["separation_hovers"].get<std::int64_t>();
        EXPECT_LE(u["served"].get<double>(), u["coverage"].get<double>() + 1e-3) << "a UABS serves only users it covers";
      }
      EXPECT_EQ(e["packets"].get<double>(), packets);
      EXPECT_EQ(e["packets_deliverable"].get<std::int64_t>(), deliverable);
      EXPECT_EQ(e["separation_hovers"].get<std::int64_t>(), held);
      EXPECT_NEAR(e["coverage"].get<double>(), served, 2e-3) << "each user has at most one server (rounded columns)";
      EXPECT_LE(e["packets"].get<double>(), e["packets_deliverable"].get<double>());
    }
    const auto tasks = readLines(pair / "tasks.jsonl");
    ASSERT_EQ(tasks.size(), 3u);
    for (const auto& t : tasks) {
      for (std::size_t n = 0; n < 4; ++n) {
        double sum = 0.0;
        for (const auto& u : t["uabs"]) sum += u["packets"][n].get<double>();
        EXPECT_EQ(t["packets"][n].get<double>(), sum);
      }
      EXPECT_EQ(t["bytes_exchanged"], 0);
      EXPECT_NE(t["uabs"][0]["start"], t["uabs"][1]["start"]) << "each UABS has its own start";
    }
  }
  // The learner saved theta_{u,i}^0 for every UABS; a reference nothing.
  EXPECT_TRUE(fs::exists(out / "comps/seed_0/init/uabs_2/task_000002.vec"));
  EXPECT_FALSE(fs::exists(out / "hover/seed_0/init"));
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_TRUE(summary["methods"].contains("comps"));
  // A rerun redoes nothing.
  const auto again = runUabs(fleetRun(out, "comps,hover", "independent", 3));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("0 pairs run, 2 were already done"), std::string::npos) << again.output;
}

TEST(FleetExperiment, FederatedReportsItsBytesAndPooledOneMetaUpdate) {
  const fs::path fed = scratch("federated");
  const auto f = runUabs(fleetRun(fed, "comps,transfer", "federated", 2));
  ASSERT_EQ(f.exit_code, 0) << f.output;
  const auto comps = readLines(fed / "comps/seed_0/tasks.jsonl");
  const auto transfer = readLines(fed / "transfer/seed_0/tasks.jsonl");
  ASSERT_EQ(comps.size(), 3u);
  const auto bytes = comps[0]["bytes_exchanged"].get<std::uint64_t>();
  EXPECT_GT(bytes, 0u);
  EXPECT_EQ(bytes % (2 * 2 * 8), 0u) << "2 U P 8 bytes";
  EXPECT_EQ(transfer[0]["bytes_exchanged"].get<std::uint64_t>(), bytes) << "the same network, the same exchange";
  EXPECT_EQ(comps[0]["meta_update"].size(), 2u) << "one meta-update per UABS";
  const fs::path pooled = scratch("pooled");
  const auto p = runUabs(fleetRun(pooled, "comps", "pooled", 2));
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const auto pt = readLines(pooled / "comps/seed_0/tasks.jsonl");
  EXPECT_EQ(pt[0]["meta_update"].size(), 1u) << "one meta-learner";
  EXPECT_EQ(pt[0]["bytes_exchanged"], 0);
}

/// tasks.jsonl without its timings, for comparing two runs' streams.
std::vector<nlohmann::json> streamOf(const fs::path& file) {
  auto lines = readLines(file);
  for (auto& l : lines) {
    l.erase("seconds");
    if (l.contains("meta_update"))
      for (auto& m : l["meta_update"]) m.erase("seconds");
  }
  return lines;
}

TEST(FleetExperiment, HeldOutCurvesCarryEveryUabsAndChangeNoStreamNumber) {
  const fs::path plain = scratch("heldout_plain"), held = scratch("heldout");
  ASSERT_EQ(runUabs(fleetRun(plain, "comps,conventional,hover", "pooled", 2)).exit_code, 0);
  auto args = fleetRun(held, "comps,conventional,hover", "pooled", 2);
  args.insert(args.end(), {"--set", "heldout.tasks=2", "--set", "heldout.after=[0,2]", "--set", "heldout.episodes=[0,2]"});
  const auto r = runUabs(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string method : {"comps", "conventional"}) {
    SCOPED_TRACE(method);
    EXPECT_EQ(streamOf(held / method / "seed_0/tasks.jsonl"), streamOf(plain / method / "seed_0/tasks.jsonl"))
        << "the held-out evaluation touches no learner state";
    const auto lines = readLines(held / method / "seed_0/heldout.jsonl");
    ASSERT_EQ(lines.size(), 8u) << "2 positions x 2 held-out tasks x 2 checkpoints";
    for (const auto& l : lines) {
      ASSERT_EQ(l["uabs"].size(), 2u);
      EXPECT_EQ(l["packets"].get<double>(), l["uabs"][0].get<double>() + l["uabs"][1].get<double>());
    }
  }
  const auto hover = readLines(held / "hover/seed_0/heldout.jsonl");
  EXPECT_TRUE(hover.empty()) << "a reference learns nothing to adapt";
  const auto tasks = nlohmann::json::parse(std::ifstream(held / "heldout/tasks.json"));
  ASSERT_EQ(tasks.size(), 2u);
  for (const auto& t : tasks) EXPECT_TRUE(t.contains("fleet_starts")) << t.dump();
  const auto summary = nlohmann::json::parse(std::ifstream(held / "summary.json"));
  EXPECT_TRUE(summary.contains("heldout")) << "summarised as a single UABS's";
}

TEST(FleetExperiment, TheStepLogShowsEveryUabsAndEveryVehiclesServer) {
  const fs::path out = scratch("steps");
  const auto r = runUabs({"experiment", "toy", "-K", "2", "-N", "2", "--seeds", "1", "-o", out.string(), "--methods",
                          "greedy,comps", "--set", "fleet.size=2", "--set", "task.c_max=2", "--log-steps"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto config = nlohmann::json::parse(std::ifstream(out / "config.json"));
  const int T = config["task"]["horizon_steps"];
  const double separation = config["fleet"]["min_separation"];
  for (const std::string method : {"greedy", "comps"}) {
    const auto steps = readLines(out / method / "seed_0/steps.jsonl");
    const auto episodes = readLines(out / method / "seed_0/episodes.jsonl");
    ASSERT_EQ(steps.size(), episodes.size() * static_cast<std::size_t>(T)) << method << ": a line per step";
    std::vector<double> packets(2 * episodes.size(), 0.0);  // [episode line][u], from the steps
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const auto& line = steps[k];
      uabs::test::expectFleetStepLine(line, 2, 2, separation);
      EXPECT_EQ(line["t"], static_cast<int>(k % T) + 1);
      for (std::size_t u = 0; u < 2; ++u) packets[2 * (k / T) + u] += line["uabs"][u]["reward"].get<double>();
    }
    for (std::size_t e = 0; e < episodes.size(); ++e)
      for (std::size_t u = 0; u < 2; ++u)
        EXPECT_EQ(packets[2 * e + u], episodes[e]["uabs"][u]["packets"].get<double>())
            << method << " episode line " << e << " UABS " << u << ": the steps' rewards sum to its packets";
  }
}

}  // namespace
