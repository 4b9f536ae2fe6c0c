#include "uabs/learn/fleet_references.hpp"

#include "uabs/core/error.hpp"
#include "uabs/env/world.hpp"

namespace uabs::learn {

env::ActionChoice PlannedFleetActor::act(const Eigen::VectorXd&, const env::FleetEnv& env, int agent, Rng&) {
  if (agent == 0 || env_ != &env || t_ != env.time() || actions_.size() != static_cast<std::size_t>(env.agents()))
    plan(env);
  return {actions_.at(static_cast<std::size_t>(agent)), 1.0};
}

void PlannedFleetActor::plan(const env::FleetEnv& env) {
  const auto& params = env.params();
  const double min_separation = params.fleet.min_separation;
  const auto U = static_cast<std::size_t>(env.agents());
  env_ = &env;
  t_ = env.time();
  actions_.assign(U, 0);
  planned_.resize(U);
  for (std::size_t u = 0; u < U; ++u) planned_[u] = env.agent(static_cast<int>(u)).position;
  beginPlan(env);
  MoveSet legal{};
  for (std::size_t u = 0; u < U; ++u) {
    const Vec2 from = planned_[u];
    for (int a = 0; a < env::kNumActions; ++a) {  // the world's separation rule (env::moveAgents)
      const Vec2 to = movedTo(params, from, a);
      legal[static_cast<std::size_t>(a)] = to == from || env::keepsSeparation(planned_, u, to, min_separation);
    }
    const int a = choose(env, static_cast<int>(u), planned_, legal);
    actions_[u] = a;
    const Vec2 to = movedTo(params, from, a);
    if (to == from || env::keepsSeparation(planned_, u, to, min_separation)) planned_[u] = to;
  }
}

void FleetGreedy::beginPlan(const env::FleetEnv& env) { open_.assign(env.traffic().vehicles().size(), 1.0); }

int FleetGreedy::choose(const env::FleetEnv& env, int u, const std::vector<Vec2>& planned, const MoveSet& legal) {
  const auto& params = env.params();
  const auto& gues = env.traffic().vehicles();
  const Vec2 from = planned[static_cast<std::size_t>(u)];
  const int a = greedyMove(params, env.channel(), from, gues, open_, &legal);
  // The GUEs this UABS is expected to cover are less open to the later ones: LoS draws are
  // independent per link, so P(no UABS up to u covers g) = prod_v (1 - P_cov(v, g)).
  const Vec2 to = movedTo(params, from, a);
  for (std::size_t g = 0; g < gues.size(); ++g)
    open_[g] *= 1.0 - env.channel().coverageProbability((to - gues[g].position).norm(), params.uabs.altitude_m);
  return a;
}

void FleetCentroid::beginPlan(const env::FleetEnv& env) {
  std::vector<Vec2> starts(static_cast<std::size_t>(env.agents()));
  for (int u = 0; u < env.agents(); ++u) starts[static_cast<std::size_t>(u)] = env.agent(u).position;
  centres_ = kMeansCentroids(env.traffic().vehicles(), env.params().area, std::move(starts), kLloydIterations, counts_);
}

int FleetCentroid::choose(const env::FleetEnv& env, int u, const std::vector<Vec2>& planned, const MoveSet& legal) {
  const auto k = static_cast<std::size_t>(u);
  if (counts_[k] == 0) return 0;  // no ground user is nearest to this UABS: it waits
  return moveToward(env.params(), planned[k], centres_[k], &legal);
}

const std::vector<std::string>& fleetReferenceNames() {
  static const std::vector<std::string> names{"hover", "random", "greedy", "centroid"};
  return names;
}

bool isFleetReference(const std::string& name) {
  for (const auto& n : fleetReferenceNames())
    if (n == name) return true;
  return false;
}

std::unique_ptr<env::FleetActor> makeFleetReference(const std::string& name) {
  if (name == "hover") return std::make_unique<FleetHover>();
  if (name == "random") return std::make_unique<FleetRandom>();
  if (name == "greedy") return std::make_unique<FleetGreedy>();
  if (name == "centroid") return std::make_unique<FleetCentroid>();
  throw ConfigError("", "method",
                    "\"" + name + "\" has no fleet form (the fleet reference policies: hover, random, greedy, centroid)");
}

}  // namespace uabs::learn
