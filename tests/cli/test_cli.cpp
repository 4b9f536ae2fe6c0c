#include <gtest/gtest.h>

#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "process.hpp"
#include "support/test_util.hpp"
#include "uabs/core/config_fields.hpp"
#include "uabs/core/files.hpp"
#include "uabs/runner/experiment_config.hpp"

namespace {

namespace fs = std::filesystem;
using uabs::testing_support::runUabs;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("uabs_test_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

std::vector<nlohmann::json> readLines(const fs::path& file) { return uabs::test::readJsonLines(file); }

TEST(Cli, RunWritesResolvedConfigAndEpisodeLogs) {
  const fs::path out = scratch("run");
  const auto r = runUabs({"run", "toy", "--method", "conventional", "--seed", "3", "-K", "2", "-N", "4", "--out", out.string(),
                          "--log-steps"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // config.json is complete: reading it back gives the same configuration.
  const auto config = uabs::runner::loadExperimentConfig((out / "config.json").string());
  EXPECT_EQ(config.experiment.seeds, std::vector<std::uint64_t>{3});
  EXPECT_EQ(config.experiment.tasks, 2);
  EXPECT_TRUE(config.task.radio.los_a.has_value());  // resolved preset constants
  EXPECT_EQ(uabs::runner::resolvedJson(config), uabs::config::loadJsonFile((out / "config.json").string()));
  const fs::path pair = out / "conventional" / "seed_3";
  const auto episodes = readLines(pair / "episodes.jsonl");
  ASSERT_EQ(episodes.size(), 8u);
  for (const auto& e : episodes) {
    EXPECT_EQ(e["trajectory"].size(), 61u);
    EXPECT_LE(e["packets"].get<double>(), e["packets_made"].get<double>());
  }
  EXPECT_EQ(episodes[5]["task"], 1);
  EXPECT_EQ(episodes[5]["episode"], 1);
  const auto steps = readLines(pair / "steps.jsonl");
  ASSERT_EQ(steps.size(), 8u * 60u);
  int received = 0;
  for (const auto& s : steps)
    for (const auto& v : s["vehicles"]) {
      received += v["packet_received"].get<bool>() ? 1 : 0;
      EXPECT_TRUE(v.contains("snr_db") && v.contains("elevation_deg") && v.contains("los") && v.contains("path_loss_db"));
      if (v["packet_received"].get<bool>()) {
        EXPECT_TRUE(v["covered"].get<bool>() && v["packet_made"].get<bool>());
      }
    }
  double packets = 0;
  for (const auto& e : episodes) packets += e["packets"].get<double>();
  EXPECT_EQ(received, static_cast<int>(packets));  // the step log accounts for every packet
  EXPECT_TRUE(fs::exists(pair / "done.json"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

TEST(Cli, RerunningAFinishedExperimentRedoesNothing) {
  const fs::path out = scratch("resume");
  ASSERT_EQ(runUabs({"experiment", "toy", "--methods", "hover,random", "--seeds", "2", "-K", "2", "-N", "3", "--out",
                     out.string()})
                .exit_code,
            0);
  const auto before = fs::last_write_time(out / "random" / "seed_1" / "episodes.jsonl");
  const auto r = runUabs({"experiment", "toy", "--methods", "hover,random", "--seeds", "2", "-K", "2", "-N", "3", "--out",
                          out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("0 (seed, method) pairs to run, 4 already done"), std::string::npos) << r.output;
  EXPECT_EQ(fs::last_write_time(out / "random" / "seed_1" / "episodes.jsonl"), before);
  // A different configuration in the same folder is refused, naming the file.
  const auto other = runUabs({"experiment", "toy", "--methods", "hover", "--seeds", "2", "-K", "3", "-N", "3", "--out",
                              out.string()});
  EXPECT_NE(other.exit_code, 0);
  EXPECT_NE(other.output.find("config.json"), std::string::npos) << other.output;
}

// A run folder written before the fleet section (task.uabs.count = 1 and other_starts = [],
// no fleet section, no encoder.other_uabs) and before other keys resumes: at one UABS and
// at their defaults they change nothing. A fleet in its place does not.
TEST(Cli, AFolderWrittenBeforeTheFleetSectionResumes) {
  const fs::path out = scratch("resume-fleet");
  const std::vector<std::string> args{"experiment", "toy", "--methods", "hover", "--seeds", "1", "-K", "2", "-N", "2",
                                      "--out", out.string()};
  ASSERT_EQ(runUabs(args).exit_code, 0);
  auto config = uabs::config::loadJsonFile((out / "config.json").string());
  config.erase("fleet");
  config["encoder"].erase("other_uabs");
  config["task"]["uabs"]["count"] = 1;
  config["task"]["uabs"]["other_starts"] = uabs::config::Json::array();
  config["experiment"].erase("baseline");  // any key added later stands at its default
  config["log"].erase("save_initialisations");
  uabs::writeFileAtomic(out / "config.json", config.dump(2) + "\n");
  const auto r = runUabs(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("0 (seed, method) pairs to run, 1 already done"), std::string::npos) << r.output;
  std::vector<std::string> fleet = args;
  fleet.insert(fleet.end(), {"--set", "fleet.size=2"});
  EXPECT_NE(runUabs(fleet).exit_code, 0);
}

// A registered method shows in the summary, in methods.json with its label and colour,
// and in the figure the plot script draws from them.
TEST(Cli, CentroidReferenceInSummaryAndPlot) {
  const auto out = scratch("centroid");
  const auto r = runUabs({"experiment", "toy", "--methods", "transfer,greedy,centroid", "--seeds", "2", "-K", "3", "-N",
                          "3", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream summary_in(out / "summary.json");
  const auto summary = nlohmann::json::parse(summary_in);
  ASSERT_TRUE(summary["methods"].contains("centroid")) << summary.dump();
  EXPECT_EQ(summary["methods"]["centroid"]["seeds"], 2);
  std::ifstream methods_in(out / "methods.json");
  const auto methods = nlohmann::json::parse(methods_in);
  ASSERT_EQ(methods.size(), 3u);
  EXPECT_EQ(methods[2]["name"], "centroid");
  EXPECT_EQ(methods[2]["learns"], false);
  EXPECT_FALSE(methods[2]["colour"].get<std::string>().empty());
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-matplotlib missing: the plot step is not checked";
  const std::string plot = "/usr/bin/python3 " + std::string(UABS_SOURCE_DIR) + "/tools/plot_results.py " + out.string() +
                           " --out " + (out / "fig").string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(plot.c_str()), 0);
  EXPECT_GT(fs::file_size(out / "fig_packets.png"), 1000u);
}

// experiment.baseline decides whom the summary compares every other method with.
TEST(Cli, SummaryPairsEveryMethodWithTheConfiguredBaseline) {
  const auto out = scratch("baseline");
  const auto r = runUabs({"experiment", "toy", "--methods", "hover,random,greedy", "--seeds", "2", "-K", "2", "-N", "2",
                          "--set", "experiment.baseline=greedy", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream summary_in(out / "summary.json");
  const auto summary = nlohmann::json::parse(summary_in);
  const auto& paired = summary["paired"];
  ASSERT_EQ(paired.size(), 2u) << paired.dump();
  for (const std::string other : {"hover", "random"}) {
    const auto& p = paired["greedy_vs_" + other];
    ASSERT_TRUE(p.contains("greedy_wins")) << paired.dump();
    EXPECT_EQ(p["seeds"], 2);
    const double difference = summary["methods"]["greedy"]["tasks_from_skip"]["mean"].get<double>() -
                              summary["methods"][other]["tasks_from_skip"]["mean"].get<double>();
    EXPECT_NEAR(p["mean_difference"].get<double>(), difference, 0.0021) << other;  // each rounded to 1/1000
  }
  std::ifstream md_in(out / "summary.md");
  const std::string md((std::istreambuf_iterator<char>(md_in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("| greedy wins |"), std::string::npos) << md;
  EXPECT_NE(md.find("| greedy_vs_random |"), std::string::npos) << md;
}

TEST(Cli, BadConfigurationsNameTheFileAndKey) {
  const fs::path dir = scratch("bad");
  fs::create_directories(dir);
  auto check = [&](const std::string& text, const std::string& expect) {
    const fs::path file = dir / "c.json";
    std::ofstream(file) << text;
    const auto r = runUabs({"config", file.string()});
    EXPECT_NE(r.exit_code, 0) << text;
    EXPECT_NE(r.output.find(file.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(expect), std::string::npos) << r.output;
  };
  check(R"({"preset": "toy", "task": {"c_maxx": 3}})", "task.c_maxx: unknown key");
  check(R"({"preset": "toy", "task": {"p_msg": 1.5}})", "task.p_msg: must be in [0, 1]");
  check(R"({"preset": "toy", "reinforce": {"discount": 0}})", "reinforce.discount");
  check(R"({"preset": "toy", "task": {"uabs": {"start": [99, 0]}}})", "task.uabs: start position lies outside the area");
  check(R"({"preset": "toy", "experiment": {"methods": ["comps", "maml"]}})", "experiment.methods[1]");
  check(R"({"preset": "nope"})", "unknown preset");
  check(R"({"preset": "toy",)", "not valid JSON");
  const auto missing = runUabs({"config", (dir / "missing.json").string()});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find("missing.json: cannot open"), std::string::npos) << missing.output;
  const auto set = runUabs({"config", "toy", "--set", "radio.bogus=1"});
  EXPECT_NE(set.exit_code, 0);
}

// Issue 9, item 12: `uabs preset urban > my.json`, then only "environment" changed, must
// not keep urban's propagation constants.
TEST(Cli, PresetCopyWithAnotherEnvironmentGetsThatEnvironmentsConstants) {
  const fs::path dir = scratch("preset_edit");
  fs::create_directories(dir);
  const auto preset = runUabs({"preset", "urban"});
  ASSERT_EQ(preset.exit_code, 0) << preset.output;
  auto j = nlohmann::json::parse(preset.output);
  EXPECT_TRUE(j["task"]["radio"]["los_a"].is_null()) << "derived constants are written as null (from the environment)";
  j["task"]["radio"]["environment"] = "suburban";
  { std::ofstream(dir / "my.json") << j.dump(2); }
  const auto config = uabs::runner::loadExperimentConfig((dir / "my.json").string());
  const auto resolved = uabs::runner::resolvedJson(config);
  EXPECT_EQ(resolved["task"]["radio"]["environment"], "suburban");
  EXPECT_DOUBLE_EQ(resolved["task"]["radio"]["los_a"].get<double>(), 4.88);
  EXPECT_DOUBLE_EQ(resolved["task"]["radio"]["los_b"].get<double>(), 0.43);
  EXPECT_DOUBLE_EQ(resolved["task"]["radio"]["eta_los_db"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(resolved["task"]["radio"]["eta_nlos_db"].get<double>(), 21.0);
  // The unedited copy is the preset: the same resolved configuration.
  { std::ofstream(dir / "same.json") << preset.output; }
  EXPECT_EQ(uabs::runner::resolvedJson(uabs::runner::loadExperimentConfig((dir / "same.json").string())),
            uabs::runner::resolvedJson(uabs::runner::loadExperimentConfig("urban")));
}

// A file that names a preset ({"preset": "urban", ...}, as tools/tune.py writes one per
// trial) keeps the preset's scenario, wherever the file is; a path the file sets itself is
// relative to the file.
TEST(Cli, AFileNamingAPresetKeepsThePresetsScenarioPaths) {
  const fs::path dir = scratch("preset_ref");
  fs::create_directories(dir);
  { std::ofstream(dir / "trial.json") << R"({"preset": "urban", "experiment": {"tasks": 3}})"; }
  const auto named = uabs::runner::resolvedJson(uabs::runner::loadExperimentConfig("urban"));
  const auto trial = uabs::runner::resolvedJson(uabs::runner::loadExperimentConfig((dir / "trial.json").string()));
  const auto sumocfg = [](const nlohmann::json& j) { return j["scenario"]["sumo"]["traffic"]["sumo"]["sumocfg"]; };
  EXPECT_EQ(sumocfg(trial), sumocfg(named));
  EXPECT_TRUE(fs::exists(sumocfg(trial).get<std::string>())) << sumocfg(trial);
  { std::ofstream(dir / "own.json") << R"({"preset": "urban", "scenario": {"sumo": {"traffic": {"sumo": {"sumocfg": "mine/x.sumocfg"}}}}})"; }
  const auto own = uabs::runner::resolvedJson(uabs::runner::loadExperimentConfig((dir / "own.json").string()));
  EXPECT_EQ(sumocfg(own).get<std::string>(), (dir / "mine/x.sumocfg").lexically_normal().string());
}

TEST(Cli, DescribeListsTableOneParameters) {
  const auto r = runUabs({"config", "--describe"});
  ASSERT_EQ(r.exit_code, 0);
  for (const char* key : {"task.c_max", "task.p_msg", "task.uabs.speed_mps", "task.radio.tx_power_dbm", "task.radio.noise_dbm",
                          "task.radio.tx_gain_db", "task.radio.rx_gain_db", "task.radio.snr_threshold_db",
                          "task.radio.carrier_ghz", "task.step_s", "reinforce.learning_rate", "reinforce.discount",
                          "comps.meta_learning_rate", "experiment.tasks", "experiment.episodes",
                          "scenario.toy.vehicle_speed_mps"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key;
}

}  // namespace

namespace {

// Conventional RL on a synthetic task stream over a SUMO scenario writes the same logs as
// the toy (issue 3): the default scenario always, Bologna "joined" when present.
void runUrbanConventional(const std::string& preset, const std::string& name) {
  const fs::path out = scratch(name);
  const auto r = runUabs({"run", preset, "--method", "conventional", "-K", "2", "-N", "3", "--set",
                          "task.horizon_steps=40", "--log-steps", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path pair = out / "conventional" / "seed_0";
  const auto episodes = readLines(pair / "episodes.jsonl");
  ASSERT_EQ(episodes.size(), 6u);
  for (const auto& e : episodes) {
    EXPECT_TRUE(e.contains("packets") && e.contains("return") && e.contains("coverage"));
    EXPECT_LE(e["packets"].get<double>(), 10.0 * 40.0);  // C_max per step
  }
  const auto tasks = readLines(pair / "tasks.jsonl");
  ASSERT_EQ(tasks.size(), 2u);
  const int g = tasks[0]["description"]["G"].get<int>();
  EXPECT_GE(g, 15);
  EXPECT_LE(g, 30);
  const auto steps = readLines(pair / "steps.jsonl");
  ASSERT_EQ(steps.size(), 6u * 40u);
  std::size_t most = 0;
  for (const auto& s : steps) most = std::max(most, s["vehicles"].size());
  EXPECT_GT(most, 0u);
  EXPECT_LE(most, static_cast<std::size_t>(30));  // only the ground users, not the background
  EXPECT_TRUE(fs::exists(out / "sumo_tasks.json"));
  // The same command again resumes: nothing to do.
  const auto again = runUabs({"run", preset, "--method", "conventional", "-K", "2", "-N", "3", "--set",
                              "task.horizon_steps=40", "--log-steps", "--out", out.string()});
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("1 already done"), std::string::npos) << again.output;
}

TEST(CliSumo, ConventionalRlOnTheDefaultScenario) { runUrbanConventional("urban", "urban_default"); }

TEST(CliSumo, ConventionalRlOnBolognaJoined) {
  if (!fs::exists(fs::path(UABS_SOURCE_DIR) / ".." / "shared" / "scenarios" / "bologna" / "joined" / "run.sumocfg"))
    GTEST_SKIP() << "../shared/scenarios/bologna/joined is absent (fetch it with tools/fetch_bologna.sh)";
  runUrbanConventional("urban-bologna", "urban_bologna");
}

}  // namespace

namespace {

// The conflicting urban preset: every ground user of a task on the same route, task 1 the
// way back of task 0 (its first edge is the opposite of task 0's last and vice versa).
TEST(CliSumo, ConflictingUrbanTasksGoBackAndForthOnOneCorridor) {
  runUrbanConventional("urban-conflicting", "urban_conflicting");
  const fs::path out = fs::temp_directory_path() / ("uabs_test_cli_" + std::to_string(::getpid())) / "urban_conflicting";
  const auto tasks = uabs::config::loadJsonFile((out / "sumo_tasks.json").string())["tasks"];
  ASSERT_EQ(tasks.size(), 2u);
  std::vector<std::vector<std::string>> routes;
  for (const auto& t : tasks) {
    const auto& vehicles = t["demand"]["vehicles"];
    ASSERT_GE(vehicles.size(), 15u);
    for (const auto& v : vehicles) EXPECT_EQ(v["edges"], vehicles[0]["edges"]) << v["id"];
    routes.push_back(vehicles[0]["edges"].get<std::vector<std::string>>());
  }
  EXPECT_NE(routes[0].front(), routes[1].front());
  // The default net names an edge by its junctions ("B1C1"); its opposite swaps them.
  const auto opposite = [](const std::string& e) { return e.substr(e.size() / 2) + e.substr(0, e.size() / 2); };
  EXPECT_EQ(routes[1].front(), opposite(routes[0].back()));
  EXPECT_EQ(routes[1].back(), opposite(routes[0].front()));
}

}  // namespace
