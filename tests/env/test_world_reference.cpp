// U = 1 of the world step is the single-UABS environment as it was: the step algorithm of
// UabsEnv before the fleet, copied here as the reference, against UabsEnv and FleetEnv.

#include <gtest/gtest.h>

#include <algorithm>

#include "fleet_support.hpp"
#include "uabs/env/fleet_env.hpp"
#include "uabs/env/uabs_env.hpp"

namespace {

using namespace uabs;
using namespace uabs::env;

// UabsEnv::step and PacketScheduler::collect as they were before the world step (one
// UABS, a concrete channel held by value, packets drawn and picked in one loop).
class ReferenceEnv {
 public:
  ReferenceEnv(const TaskParams& params, traffic::TrafficSource& traffic)
      : params_(params), traffic_(traffic), channel_(params.radio) {}

  void reset(std::uint64_t env_seed, std::uint64_t traffic_seed) {
    channel_rng_.reseed(deriveSeed(env_seed, 1));
    packet_rng_.reseed(deriveSeed(env_seed, 2));
    traffic_.reset(traffic_seed);
    uabs_ = params_.uabs.startPosition();
    links_.clear();
  }

  int step(int action) {
    uabs_ = moveUabs(uabs_, action, params_.uabs.speed_mps, params_.step_s, params_.uabs.diagonal, params_.area);
    traffic_.step();
    const auto& vehicles = traffic_.vehicles();
    links_.resize(vehicles.size());
    covered_.resize(vehicles.size());
    for (std::size_t g = 0; g < vehicles.size(); ++g) {
      links_[g] = channel_.link(uabs_, params_.uabs.altitude_m, vehicles[g].position, channel_rng_);
      covered_[g] = links_[g].covered ? 1 : 0;
    }
    collect();
    return received_count_;
  }

  Vec2 uabs() const { return uabs_; }
  const std::vector<radio::LinkSample>& links() const { return links_; }
  const std::vector<std::uint8_t>& made() const { return made_; }
  const std::vector<std::uint8_t>& received() const { return received_; }

 private:
  void collect() {
    const std::size_t n = covered_.size();
    made_.assign(n, 0);
    received_.assign(n, 0);
    candidates_.clear();
    for (std::size_t g = 0; g < n; ++g) {
      const bool made = params_.p_msg >= 1.0 || packet_rng_.bernoulli(params_.p_msg);
      made_[g] = made ? 1 : 0;
      if (made && covered_[g]) candidates_.push_back(static_cast<int>(g));
    }
    const int deliverable = static_cast<int>(candidates_.size());
    const int k = std::min(params_.c_max, deliverable);
    if (k < deliverable) {
      for (int j = 0; j < k; ++j) {
        const auto pick = j + static_cast<int>(packet_rng_.uniformInt(static_cast<std::uint64_t>(deliverable - j)));
        std::swap(candidates_[static_cast<std::size_t>(j)], candidates_[static_cast<std::size_t>(pick)]);
      }
    }
    for (int j = 0; j < k; ++j) received_[static_cast<std::size_t>(candidates_[static_cast<std::size_t>(j)])] = 1;
    received_count_ = k;
  }

  TaskParams params_;
  traffic::TrafficSource& traffic_;
  radio::AlHouraniChannel channel_;
  Rng channel_rng_;
  Rng packet_rng_;
  Vec2 uabs_ = Vec2::Zero();
  std::vector<radio::LinkSample> links_;
  std::vector<std::uint8_t> covered_, made_, received_;
  std::vector<int> candidates_;
  int received_count_ = 0;
};

// Steps the reference and the environment with the same random actions; every position,
// link and packet must be equal, bit for bit. Returns the reference's packets.
template <class Step>
long long compareEpisode(ReferenceEnv& ref, const FleetEnv& fleet, Step step, const std::vector<int>& actions) {
  long long packets = 0;
  for (std::size_t t = 0; t < actions.size(); ++t) {
    SCOPED_TRACE("t = " + std::to_string(t));
    const int r_ref = ref.step(actions[t]);
    const int r = step(actions[t]);
    const AgentState& a = fleet.agent(0);
    EXPECT_EQ(r, r_ref);
    EXPECT_EQ(a.position, ref.uabs());
    EXPECT_EQ(a.packets.made, ref.made());
    EXPECT_EQ(a.packets.received, ref.received());
    EXPECT_EQ(a.links.size(), ref.links().size());
    if (a.links.size() != ref.links().size()) return packets;
    for (std::size_t g = 0; g < a.links.size(); ++g) {
      EXPECT_EQ(a.links[g].snr_db, ref.links()[g].snr_db);  // exact: the same operations
      EXPECT_EQ(a.links[g].covered, ref.links()[g].covered);
      EXPECT_EQ(a.links[g].los, ref.links()[g].los);
    }
    packets += r_ref;
    if (::testing::Test::HasFailure()) return packets;
  }
  return packets;
}

std::vector<int> randomActions(std::uint64_t seed, int n) {
  Rng rng(seed);
  std::vector<int> a(static_cast<std::size_t>(n));
  for (auto& x : a) x = static_cast<int>(rng.uniformInt(static_cast<std::uint64_t>(kNumActions)));
  return a;
}

TEST(WorldStep, OneUabsEqualsTheSingleUabsStepOverALongEpisode) {
  const int T = 3000;
  for (const auto mode : {radio::LosMode::Draw, radio::LosMode::Mean}) {
    TaskParams p = fleet_test::fleetParams(T);
    p.radio.los_mode = mode;
    const auto gues = fleet_test::randomGues(17, 40, p.area, T - 200);
    traffic::ScriptedTraffic ref_traffic(gues), env_traffic(gues);
    ReferenceEnv ref(p, ref_traffic);
    UabsEnv env(p, env_traffic);
    for (std::uint64_t seed : {0u, 5u}) {
      ref.reset(seed, 0);
      env.reset(seed, 0);
      const long long packets =
          compareEpisode(ref, env.fleet(), [&](int a) { return env.step(a); }, randomActions(seed + 100, T));
      EXPECT_GT(packets, 100);  // the episode exercised coverage and the C_max picks
      EXPECT_TRUE(env.done());
    }
  }
}

TEST(WorldStep, FleetOfOneEqualsTheSingleUabsStep) {
  const int T = 1500;
  TaskParams p = fleet_test::fleetParams(T);
  p.c_max = 1;
  const auto gues = fleet_test::randomGues(3, 25, p.area, T / 2);
  traffic::ScriptedTraffic ref_traffic(gues), env_traffic(gues);
  ReferenceEnv ref(p, ref_traffic);
  FleetEnv env(p, env_traffic);  // directly, without the UabsEnv facade
  ref.reset(42, 0);
  env.reset(42, 0);
  auto step = [&](int a) {
    env.step(std::span<const int>(&a, 1));
    return env.reward(0);
  };
  EXPECT_GT(compareEpisode(ref, env, step, randomActions(9, T)), 100);
}

}  // namespace

namespace {

// With one UABS every fleet choice collapses to the paper: either association rule serves
// every covered user, co-channel has no interferer, the separation nobody to keep from.
TEST(WorldStep, OneUabsEqualsTheSingleUabsStepUnderEveryFleetChoice) {
  const int T = 1000;
  for (const char* rule : {"best_snr", "nearest"})
    for (const auto channel : {FleetChannel::Orthogonal, FleetChannel::CoChannel}) {
      SCOPED_TRACE(std::string(rule) + " " + config::enumName(channel));
      TaskParams p = fleet_test::fleetParams(T);
      p.fleet.association = rule;
      p.fleet.channel = channel;
      p.fleet.min_separation = 1000.0;
      p.fleet.c_max = {p.c_max};
      const auto gues = fleet_test::randomGues(23, 30, p.area, T / 2);
      traffic::ScriptedTraffic ref_traffic(gues), env_traffic(gues);
      ReferenceEnv ref(p, ref_traffic);
      UabsEnv env(p, env_traffic);
      ref.reset(8, 0);
      env.reset(8, 0);
      EXPECT_GT(compareEpisode(ref, env.fleet(), [&](int a) { return env.step(a); }, randomActions(31, T)), 100);
      EXPECT_EQ(env.fleet().separationHovers(), 0);
    }
}

}  // namespace
