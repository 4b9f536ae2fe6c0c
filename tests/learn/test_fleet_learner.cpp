// Fleet learning (fleet_learner.hpp): with one UABS every mode is the one-UABS learner
// exactly; federated never writes one UABS's experience into another's store; pooled puts
// every UABS's episodes into one store and one initialisation serves all; independent
// keeps one learner per UABS; a fleet's held-out adaptation with one UABS is the one-UABS
// adaptation.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "support/toy_fixture.hpp"
#include "uabs/core/error.hpp"
#include "uabs/env/fleet_env.hpp"
#include "uabs/learn/adaptation.hpp"
#include "uabs/learn/fleet_learner.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/traffic/scripted_traffic.hpp"

namespace {

using namespace uabs;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("uabs_test_fleet_learner_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

struct Fixture {
  env::TaskParams params = fixture::toyTaskParams();
  std::unique_ptr<env::StateEncoder> encoder;
  explicit Fixture(int fleet_size = 1) {
    params.fleet.size = fleet_size;
    if (fleet_size == 2) params.fleet.starts = {{-10.0, 30.0}};
    encoder = env::makeEncoder(fixture::toyEncoder(), fleet_size);
  }
  learn::MethodSetup setup(const std::string& method, const fs::path& store) const {
    learn::MethodSetup s;
    s.method = method;
    s.input_dim = encoder->dim();
    s.seed = 7;
    s.store_folder = store;
    s.settings["comps"] = {{"meta_iterations", 4}, {"meta_batch_tasks", 2}};
    return s;
  }
  /// Task i of N episodes on `e`, for the one-UABS learner (TaskRun) or the fleet's.
  template <class Run, class Env>
  Run taskRun(int i, Env& e, int episodes) const {
    Run r;
    r.index = i;
    r.env = &e;
    r.encoder = encoder.get();
    r.episodes = episodes;
    r.seed = 7;
    r.traffic_seed = [](int) { return 0; };
    return r;
  }
  learn::TaskRun run(int i, env::UabsEnv& e, int episodes) const { return taskRun<learn::TaskRun>(i, e, episodes); }
  learn::FleetTaskRun fleetRun(int i, env::FleetEnv& e, int episodes) const {
    return taskRun<learn::FleetTaskRun>(i, e, episodes);
  }
  std::vector<traffic::ScriptedVehicle> gues(int task) const {
    return env::toyVehicles(env::ToyConfig{}, params.area, task % 2 == 0);
  }
};

TEST(FleetLearner, EveryModeWithOneUabsIsTheOneUabsLearner) {
  const Fixture f;
  for (const char* method : {"comps", "transfer", "conventional"})
    for (const auto mode : {learn::FleetLearning::Independent, learn::FleetLearning::Pooled, learn::FleetLearning::Federated}) {
      SCOPED_TRACE(std::string(method) + " " + config::enumName(mode));
      const std::string tag = std::string(method) + "_" + config::enumName(mode);
      auto single = learn::makeMethod(f.setup(method, scratch(tag + "_single")));
      learn::FleetLearner fleet(f.setup(method, scratch(tag + "_fleet")), mode, 1);
      for (int i = 0; i < 4; ++i) {
        traffic::ScriptedTraffic ta(f.gues(i)), tb(f.gues(i));
        env::UabsEnv e(f.params, ta);
        env::FleetEnv fe(f.params, tb);
        const learn::TaskOutcome s = single->runTask(f.run(i, e, 4));
        const learn::FleetTaskOutcome o = fleet.runTask(f.fleetRun(i, fe, 4));
        ASSERT_EQ(o.packets.size(), 1u);
        EXPECT_EQ(o.packets[0], s.packets);
        EXPECT_EQ(o.fleet_packets, s.packets);
        EXPECT_EQ(o.best_episode[0], s.best_episode);
        EXPECT_TRUE(o.theta0[0] == *s.theta0);  // bit for bit
        EXPECT_TRUE(o.theta_star[0] == *s.theta_star);
        if (const auto next = single->nextInitialisation()) {
          EXPECT_TRUE(fleet.nextInitialisation(0) == *next);
        }
        if (s.extras.contains("meta_update")) {
          EXPECT_EQ(o.extras["meta_update"][0]["first_loss"], s.extras["meta_update"]["first_loss"]);
          EXPECT_EQ(o.extras["meta_update"][0]["last_loss"], s.extras["meta_update"]["last_loss"]);
        }
      }
    }
}

TEST(FleetLearner, OneUabsHeldOutAdaptationIsTheOneUabsAdaptation) {
  const Fixture f;
  for (const char* phase : {"reinforce", "ppo"}) {
    SCOPED_TRACE(phase);
    learn::MethodSetup setup = f.setup("transfer", scratch(std::string("adapt_") + phase));
    setup.settings["reinforce"] = {{"task_phase", phase}};
    const policy::MlpPolicy policy(setup.input_dim, env::kNumActions, setup.policy);
    const Eigen::VectorXd theta = learn::freshInitialisation(policy, 3, 0);
    traffic::ScriptedTraffic ta(f.gues(1)), tb(f.gues(1));
    env::UabsEnv e(f.params, ta);
    env::FleetEnv fe(f.params, tb);
    const std::vector<int> checkpoints{0, 1, 3};
    const auto one = learn::adaptAndEvaluate(setup, theta, f.run(5, e, 0), checkpoints);
    const auto fleet = learn::adaptFleetAndEvaluate(setup, {theta}, f.fleetRun(5, fe, 0), checkpoints);
    ASSERT_EQ(fleet.size(), checkpoints.size());
    for (std::size_t k = 0; k < checkpoints.size(); ++k) {
      ASSERT_EQ(fleet[k].size(), 1u);
      EXPECT_EQ(fleet[k][0], one[k]) << "checkpoint n = " << checkpoints[k];
    }
    EXPECT_NE(one.front(), one.back()) << "the adaptation moved the policy (else the test shows nothing)";
  }
}

/// Runs `tasks` tasks of N episodes on two UABS; returns every episode's experiences
/// [task][episode][uabs] as they were played.
std::vector<std::vector<std::vector<env::Experience>>> runTwo(const Fixture& f, learn::FleetLearner& fleet, int tasks,
                                                               int episodes, std::vector<learn::FleetTaskOutcome>* outs) {
  std::vector<std::vector<std::vector<env::Experience>>> played(static_cast<std::size_t>(tasks));
  for (int i = 0; i < tasks; ++i) {
    traffic::ScriptedTraffic t(f.gues(i));
    env::FleetEnv fe(f.params, t);
    learn::FleetTaskRun run = f.fleetRun(i, fe, episodes);
    run.on_episode = [&](int, const std::vector<env::Experience>& e) { played[static_cast<std::size_t>(i)].push_back(e); };
    const auto o = fleet.runTask(run);
    if (outs != nullptr) outs->push_back(o);
  }
  return played;
}

bool sameEpisode(const env::Experience& a, const env::Experience& b) {
  return a.actions == b.actions && a.rewards == b.rewards && a.behaviour == b.behaviour && a.states == b.states;
}

TEST(FleetLearner, FederatedNeverWritesOneUabssExperienceIntoAnothersStore) {
  const Fixture f(2);
  learn::FleetLearner fleet(f.setup("comps", scratch("federated")), learn::FleetLearning::Federated, 2);
  std::vector<learn::FleetTaskOutcome> outs;
  const auto played = runTwo(f, fleet, 3, 3, &outs);
  ASSERT_EQ(fleet.stores(), 2);
  EXPECT_NE(fleet.store(0).folder(), fleet.store(1).folder());
  int differing = 0;
  for (int k = 0; k < 2; ++k) {
    const learn::ExperienceStore& store = fleet.store(k);
    EXPECT_EQ(fleet.storeOf(k), k);
    EXPECT_EQ(store.keys(), (std::vector<std::int64_t>{0, 1, 2}));
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(store.episodeCount(i), 3);
      for (int n = 0; n < 3; ++n) {
        const env::Experience e = store.loadEpisode(i, n);
        const auto& mine = played[static_cast<std::size_t>(i)][static_cast<std::size_t>(n)];
        EXPECT_TRUE(sameEpisode(e, mine[static_cast<std::size_t>(k)])) << "store " << k << " task " << i << " episode " << n;
        EXPECT_FALSE(sameEpisode(e, mine[static_cast<std::size_t>(1 - k)]));  // never the other UABS's
        differing += mine[0].actions != mine[1].actions ? 1 : 0;
      }
    }
  }
  EXPECT_GT(differing, 0);
  // One averaged initialisation for both; the bytes of U uploads and U downloads per task.
  EXPECT_TRUE(fleet.nextInitialisation(0) == fleet.nextInitialisation(1));
  const auto P = static_cast<std::uint64_t>(outs[0].theta0[0].size());
  for (const auto& o : outs) {
    EXPECT_EQ(o.bytes_exchanged, 2u * 2u * P * 8u);
    EXPECT_TRUE(o.theta0[0] == o.theta0[1]);
    EXPECT_EQ(o.extras["meta_update"].size(), 2u);
  }
  EXPECT_FALSE(outs[1].theta0[0] == outs[0].theta0[0]);  // the average moved
}

TEST(FleetLearner, PooledPutsEveryUabssEpisodesIntoOneStore) {
  const Fixture f(2);
  learn::FleetLearner fleet(f.setup("comps", scratch("pooled")), learn::FleetLearning::Pooled, 2);
  std::vector<learn::FleetTaskOutcome> outs;
  const auto played = runTwo(f, fleet, 2, 3, &outs);
  ASSERT_EQ(fleet.stores(), 1);
  EXPECT_EQ(fleet.storeOf(1), 0);
  const learn::ExperienceStore& store = fleet.store(0);
  EXPECT_EQ(store.keys(), (std::vector<std::int64_t>{0, 1, 2, 3}));  // task i, UABS u: key 2 i + u
  for (int i = 0; i < 2; ++i)
    for (int u = 0; u < 2; ++u)
      for (int n = 0; n < 3; ++n)
        EXPECT_TRUE(sameEpisode(store.loadEpisode(2 * i + u, n),
                                played[static_cast<std::size_t>(i)][static_cast<std::size_t>(n)][static_cast<std::size_t>(u)]));
  for (const auto& o : outs) {
    EXPECT_TRUE(o.theta0[0] == o.theta0[1]);  // one initialisation serves all
    EXPECT_EQ(o.bytes_exchanged, 0u);
    EXPECT_EQ(o.extras["meta_update"].size(), 1u);
  }
  EXPECT_TRUE(fleet.nextInitialisation(0) == fleet.nextInitialisation(1));
}

TEST(FleetLearner, IndependentKeepsOneLearnerPerUabs) {
  const Fixture f(2);
  learn::FleetLearner fleet(f.setup("comps", scratch("independent")), learn::FleetLearning::Independent, 2);
  std::vector<learn::FleetTaskOutcome> outs;
  const auto played = runTwo(f, fleet, 2, 3, &outs);
  ASSERT_EQ(fleet.stores(), 2);
  for (int k = 0; k < 2; ++k)
    for (int n = 0; n < 3; ++n)
      EXPECT_TRUE(sameEpisode(fleet.store(k).loadEpisode(1, n), played[1][static_cast<std::size_t>(n)][static_cast<std::size_t>(k)]));
  EXPECT_FALSE(outs[0].theta0[0] == outs[0].theta0[1]);  // each its own fresh start
  EXPECT_FALSE(fleet.nextInitialisation(0) == fleet.nextInitialisation(1));
  for (std::size_t n = 0; n < outs[0].fleet_packets.size(); ++n)
    EXPECT_EQ(outs[0].fleet_packets[n], outs[0].packets[0][n] + outs[0].packets[1][n]);  // the fleet's packets: the sum
  EXPECT_THROW(learn::FleetLearner(f.setup("no-such-method", scratch("none")), learn::FleetLearning::Pooled, 2), ConfigError);
}

}  // namespace
