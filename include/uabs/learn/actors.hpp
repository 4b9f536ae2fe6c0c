#pragma once
/// \file actors.hpp
/// Who chooses the UABS actions: the learned policy, and the reference policies that are
/// not in the paper but tell a reader what the learners' numbers mean.
///  - hover:  stays at p_u[0];
///  - random: uniform over the 9 actions;
///  - greedy: moves to the neighbouring position where the expected number of covered
///            GUEs (at their current positions, as the learners see them) is largest;
///            ties (typically: nobody within reach) go to the move that ends nearest to
///            the nearest GUE, and to hovering when there is no GUE.

#include <Eigen/Core>

#include <vector>

#include "uabs/env/experience.hpp"
#include "uabs/env/fleet_episode.hpp"
#include "uabs/policy/mlp.hpp"

namespace uabs::learn {

/// a ~ pi_theta(.|s) (or argmax when `greedy`), with its probability.
class PolicyActor final : public env::Actor {
 public:
  PolicyActor(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta, bool argmax = false);
  env::ActionChoice act(const Eigen::VectorXd& features, const env::UabsEnv& env, Rng& rng) override;

 private:
  const policy::MlpPolicy& policy_;
  const Eigen::VectorXd& theta_;
  bool argmax_;
  Eigen::VectorXd probs_;
};

/// A fleet's a_u ~ pi_{theta_u}(.|s_u): each UABS with its own parameters, as PolicyActor
/// draws; `thetas` is read at every step, so updates to it between episodes are flown.
class FleetPolicyActor final : public env::FleetActor {
 public:
  FleetPolicyActor(const policy::MlpPolicy& policy, const std::vector<Eigen::VectorXd>& thetas)
      : policy_(policy), thetas_(thetas) {}
  env::ActionChoice act(const Eigen::VectorXd& x, const env::FleetEnv& env, int agent, Rng& rng) override;

 private:
  const policy::MlpPolicy& policy_;
  const std::vector<Eigen::VectorXd>& thetas_;
};

class HoverActor final : public env::Actor {
 public:
  env::ActionChoice act(const Eigen::VectorXd&, const env::UabsEnv&, Rng&) override { return {0, 1.0}; }
};

class RandomActor final : public env::Actor {
 public:
  env::ActionChoice act(const Eigen::VectorXd& features, const env::UabsEnv& env, Rng& rng) override;
};

class GreedyActor final : public env::Actor {
 public:
  env::ActionChoice act(const Eigen::VectorXd& features, const env::UabsEnv& env, Rng& rng) override;
  /// Expected number of covered GUEs if the UABS were at p (sum of coverage probabilities).
  static double expectedCovered(const env::UabsEnv& env, const Vec2& p);
};

}  // namespace uabs::learn
