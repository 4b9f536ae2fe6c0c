#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "support/toy_fixture.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace {

using namespace uabs;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("uabs_test_methods_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// Scripted traffic that counts every call made to it.
class CountingTraffic final : public traffic::TrafficSource {
 public:
  CountingTraffic(std::vector<traffic::ScriptedVehicle> v, long& calls) : inner_(std::move(v)), calls_(calls) {}
  void reset(std::uint64_t seed) override {
    ++calls_;
    inner_.reset(seed);
  }
  void step() override {
    ++calls_;
    inner_.step();
  }
  int time() const override { return inner_.time(); }
  const traffic::VehicleFrame& vehicles() const override { return inner_.vehicles(); }
  const std::string& name(traffic::VehicleId id) const override { return inner_.name(id); }
  std::string describe() const override { return "counting"; }

 private:
  traffic::ScriptedTraffic inner_;
  long& calls_;
};

struct Stream {
  env::TaskParams params = fixture::toyTaskParams();
  std::unique_ptr<env::StateEncoder> encoder = env::makeEncoder(fixture::toyEncoder());
  learn::MethodSetup setup(const std::string& kind, const fs::path& store) const {
    learn::MethodSetup s;
    s.method = kind;
    s.input_dim = encoder->dim();
    s.seed = 5;
    s.store_folder = store;
    s.settings["comps"] = {{"meta_iterations", 3}, {"meta_batch_tasks", 2}};
    return s;
  }
  learn::TaskRun run(int i, env::UabsEnv& e, int episodes) const {
    learn::TaskRun r;
    r.index = i;
    r.env = &e;
    r.encoder = encoder.get();
    r.episodes = episodes;
    r.seed = 5;
    r.traffic_seed = [](int) { return 0; };
    r.initial_rollout = true;
    return r;
  }
};

TEST(Comps, NeverSimulatesAnOldTask) {
  Stream s;
  auto comps = learn::makeMethod(s.setup(std::string("comps"), scratch("store_old")));
  std::map<int, long> calls;
  std::map<int, long> calls_when_done;
  std::vector<std::unique_ptr<CountingTraffic>> sources;
  for (int i = 0; i < 6; ++i) {
    calls[i] = 0;
    sources.push_back(std::make_unique<CountingTraffic>(env::toyVehicles(env::ToyConfig{}, s.params.area, i % 2 == 0), calls[i]));
    env::UabsEnv e(s.params, *sources.back());
    const auto out = comps->runTask(s.run(i, e, 4));
    ASSERT_TRUE(out.extras.contains("meta_update"));
    EXPECT_EQ(out.extras["meta_update"]["iterations"], 3);
    calls_when_done[i] = calls[i];
    EXPECT_GT(calls[i], 0);
    for (int old = 0; old < i; ++old)
      EXPECT_EQ(calls[old], calls_when_done[old]) << "task " << old << " was simulated again during task " << i;
  }
}

TEST(Transfer, InitialisationIsThePreviousTasksResult) {
  Stream s;
  auto transfer = learn::makeMethod(s.setup(std::string("transfer"), {}));
  Eigen::VectorXd previous;
  for (int i = 0; i < 3; ++i) {
    traffic::ScriptedTraffic traffic(env::toyVehicles(env::ToyConfig{}, s.params.area, i % 2 == 0));
    env::UabsEnv e(s.params, traffic);
    const auto out = transfer->runTask(s.run(i, e, 5));
    ASSERT_TRUE(out.theta0 && out.theta_star);
    if (i > 0) {
      EXPECT_EQ(*out.theta0, previous) << "task " << i;
    }
    EXPECT_NE(*out.theta0, *out.theta_star);  // it did learn something on the task
    previous = *out.theta_star;
    EXPECT_EQ(*transfer->nextInitialisation(), previous);
  }
}

TEST(Conventional, FreshInitialisationPerTaskAndSharedTaskZero) {
  Stream s;
  auto conventional = learn::makeMethod(s.setup(std::string("conventional"), {}));
  auto transfer = learn::makeMethod(s.setup(std::string("transfer"), {}));
  auto comps = learn::makeMethod(s.setup(std::string("comps"), scratch("store_t0")));
  std::vector<Eigen::VectorXd> inits;
  std::vector<std::vector<double>> task0;
  for (auto* m : {conventional.get(), transfer.get(), comps.get()}) {
    traffic::ScriptedTraffic traffic(env::toyVehicles(env::ToyConfig{}, s.params.area, true));
    env::UabsEnv e(s.params, traffic);
    task0.push_back(m->runTask(s.run(0, e, 6)).packets);
  }
  // Every learner starts task 0 from the same initialisation and the same seeds.
  EXPECT_EQ(task0[0], task0[1]);
  EXPECT_EQ(task0[0], task0[2]);
  for (int i = 1; i < 3; ++i) {
    traffic::ScriptedTraffic traffic(env::toyVehicles(env::ToyConfig{}, s.params.area, true));
    env::UabsEnv e(s.params, traffic);
    inits.push_back(*conventional->runTask(s.run(i, e, 2)).theta0);
  }
  EXPECT_NE(inits[0], inits[1]);
  EXPECT_NEAR(inits[0].norm(), inits[1].norm(), 0.1 * inits[0].norm());  // the same distribution
}

TEST(Methods, StopFlagAbortsAfterTheCurrentEpisode) {
  Stream s;
  for (auto kind : {std::string("comps"), std::string("greedy")}) {
    auto m = learn::makeMethod(s.setup(kind, scratch("store_stop")));
    traffic::ScriptedTraffic traffic(env::toyVehicles(env::ToyConfig{}, s.params.area, true));
    env::UabsEnv e(s.params, traffic);
    std::atomic<bool> stop{true};
    auto run = s.run(0, e, 10);
    run.stop = &stop;
    const auto out = m->runTask(run);
    EXPECT_TRUE(out.aborted);
    EXPECT_EQ(out.packets.size(), 1u);
    EXPECT_FALSE(out.extras.contains("meta_update"));
  }
}

TEST(References, HoverAndGreedyBracketRandom) {
  Stream s;
  std::map<std::string, double> mean;
  for (auto kind : {std::string("hover"), std::string("random"), std::string("greedy")}) {
    auto m = learn::makeMethod(s.setup(kind, {}));
    traffic::ScriptedTraffic traffic(env::toyVehicles(env::ToyConfig{}, s.params.area, true));
    env::UabsEnv e(s.params, traffic);
    mean[kind] = m->runTask(s.run(0, e, 20)).meanPackets();
  }
  EXPECT_NEAR(mean[std::string("hover")], 18.0, 1.0);  // hand count: 6 steps x 3 GUEs
  EXPECT_GT(mean[std::string("greedy")], 100.0);       // it follows the GUEs
  EXPECT_GT(mean[std::string("greedy")], mean[std::string("random")]);
}

}  // namespace
