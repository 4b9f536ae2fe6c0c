#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "uabs/core/error.hpp"
#include "uabs/learn/experience_store.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace {

using namespace uabs;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("uabs_test_store_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

env::Experience randomEpisode(Rng& rng, int T, int dim) {
  env::Experience e;
  e.states = Eigen::MatrixXd::NullaryExpr(T, dim, [&] { return rng.normal(); }).cast<float>().cast<double>();
  for (int t = 0; t < T; ++t) e.actions.push_back(static_cast<int>(rng.uniformInt(9)));
  e.rewards = Eigen::VectorXd::NullaryExpr(T, [&] { return static_cast<double>(rng.uniformInt(11)); });
  e.behaviour = Eigen::VectorXd::NullaryExpr(T, [&] { return rng.uniform(0.01, 1.0); });
  return e;
}

TEST(ExperienceStore, RoundTripIsExactAndSurvivesReopening) {
  const auto folder = scratch("roundtrip");
  Rng rng(1);
  std::vector<env::Experience> set;
  for (int n = 0; n < 4; ++n) set.push_back(randomEpisode(rng, 17 + n, 6));
  {
    learn::ExperienceStore store(folder);
    store.add(42, set, 2);
    store.add(7, {set[0]}, 0);
  }
  learn::ExperienceStore store(folder);  // reopened: indexes the files on disk
  ASSERT_EQ(store.size(), 2u);
  EXPECT_EQ(store.episodeCount(42), 4);
  EXPECT_EQ(store.skilledIndex(42), 2);
  for (int n = 0; n < 4; ++n) {
    const auto e = store.loadEpisode(42, n);
    EXPECT_EQ(e.states, set[static_cast<std::size_t>(n)].states);
    EXPECT_EQ(e.actions, set[static_cast<std::size_t>(n)].actions);
    EXPECT_EQ(e.rewards, set[static_cast<std::size_t>(n)].rewards);
    EXPECT_EQ(e.behaviour, set[static_cast<std::size_t>(n)].behaviour);
  }
  EXPECT_EQ(store.loadSkilled(42).actions, set[2].actions);
  store.remove(7);
  EXPECT_FALSE(store.contains(7));
  EXPECT_FALSE(fs::exists(store.fileOf(7)));
}

TEST(ExperienceStore, CorruptFileIsNamed) {
  const auto folder = scratch("corrupt");
  { std::ofstream(folder / "task_000003.exp") << "not an experience file at all"; }
  try {
    learn::ExperienceStore store(folder);
    FAIL() << "expected an IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("task_000003.exp"), std::string::npos) << e.what();
  }
}

long residentKiB() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return pages_resident * (::sysconf(_SC_PAGESIZE) / 1024);
}

// CoMPS over 200 small synthetic tasks: the store grows on disk, the process does not.
TEST(ExperienceStore, MemoryStaysFlatOver200Tasks) {
  const auto folder = scratch("soak");
  env::TaskParams params;
  params.area = {0.0, 0.0, 100.0, 100.0};
  params.horizon_steps = 20;
  params.uabs.start = {50.0, 50.0};
  params.uabs.speed_mps = 5.0;
  env::EncoderConfig ec;
  ec.cells_x = 4;
  ec.cells_y = 4;
  const auto encoder = env::makeEncoder(ec);
  learn::MethodSetup setup;
  setup.method = std::string("comps");
  setup.input_dim = encoder->dim();
  setup.policy.hidden = {16};
  setup.settings["comps"] = {{"meta_iterations", 2}, {"meta_batch_tasks", 4}};
  setup.store_folder = folder;
  auto comps = learn::makeMethod(setup);
  long rss_after_warmup = 0;
  std::uint64_t disk_after_warmup = 0;
  learn::ExperienceStore view(folder);
  for (int i = 0; i < 200; ++i) {
    Rng rng(static_cast<std::uint64_t>(i));
    std::vector<traffic::ScriptedVehicle> vehicles;
    for (int g = 0; g < 5; ++g)
      vehicles.push_back({std::to_string(g), {{rng.uniform(0, 100), rng.uniform(0, 100)}, {rng.uniform(0, 100), rng.uniform(0, 100)}},
                          rng.uniform(1, 5), static_cast<int>(rng.uniformInt(5))});
    traffic::ScriptedTraffic traffic(vehicles);
    env::UabsEnv e(params, traffic);
    learn::TaskRun run;
    run.index = i;
    run.env = &e;
    run.encoder = encoder.get();
    run.episodes = 5;
    run.traffic_seed = [](int) { return 0; };
    comps->runTask(run);
    if (i == 19) {
      rss_after_warmup = residentKiB();
      disk_after_warmup = learn::ExperienceStore(folder).bytesOnDisk();
    }
  }
  const long rss_end = residentKiB();
  const std::uint64_t disk_end = learn::ExperienceStore(folder).bytesOnDisk();
  EXPECT_GT(disk_end, 9 * disk_after_warmup);          // 200 tasks stored vs 20
  EXPECT_LT(rss_end - rss_after_warmup, 2 * 1024) << "resident memory grew from " << rss_after_warmup << " KiB to "
                                                   << rss_end << " KiB";
}

}  // namespace
