#pragma once
/// \file fleet_references.hpp
/// The reference policies for a fleet of U UABS (docs/model.md, "Fleet reference
/// policies"), as env::FleetActor. With U = 1 each chooses what its one-UABS form
/// (actors.hpp, centroid.cpp) chooses on every step (tested).
///  - hover:    every UABS stays at its own start;
///  - random:   uniform over the 9 actions per UABS, from the episode's actor stream in
///              UABS index order;
///  - greedy:   UABS 0, 1, ..., U-1 in turn; each maximises the expected number of GUEs it
///              covers and no earlier UABS covers, each GUE weighted by the probability
///              that no earlier UABS's chosen position covers it;
///  - centroid: k-means of the GUEs in the area with k = U, started from the UABS's
///              positions; UABS u flies toward the centre of cluster u.
/// greedy and centroid choose only moves the world keeps under fleet.min_separation.

#include <memory>
#include <string>
#include <vector>

#include "uabs/env/fleet_episode.hpp"
#include "uabs/learn/reference_moves.hpp"

namespace uabs::learn {

class FleetHover final : public env::FleetActor {
 public:
  env::ActionChoice act(const Eigen::VectorXd&, const env::FleetEnv&, int, Rng&) override { return {0, 1.0}; }
};

class FleetRandom final : public env::FleetActor {
 public:
  env::ActionChoice act(const Eigen::VectorXd&, const env::FleetEnv&, int, Rng& rng) override {
    return uniformAction(rng);
  }
};

/// A fleet policy that plans the whole fleet's moves of a step at once, UABS 0..U-1 in
/// turn, each seeing where the earlier ones will be (the world's index order). The plan
/// is made at UABS 0's turn and read at the others' (runFleetEpisode's order); a call for
/// another env or step than the plan's makes it again. Draws nothing.
class PlannedFleetActor : public env::FleetActor {
 public:
  env::ActionChoice act(const Eigen::VectorXd& features, const env::FleetEnv& env, int agent, Rng& rng) final;

 protected:
  /// Called once per plan, before UABS 0's choice.
  virtual void beginPlan(const env::FleetEnv& env) = 0;
  /// UABS u's action, given `planned` (UABS 0..u-1 where they will be, u..U-1 where they
  /// are) and the moves the world keeps (`legal`; hover always).
  virtual int choose(const env::FleetEnv& env, int u, const std::vector<Vec2>& planned, const MoveSet& legal) = 0;

 private:
  void plan(const env::FleetEnv& env);

  const env::FleetEnv* env_ = nullptr;
  int t_ = -1;
  std::vector<int> actions_;
  std::vector<Vec2> planned_;
};

class FleetGreedy final : public PlannedFleetActor {
 protected:
  void beginPlan(const env::FleetEnv& env) override;
  int choose(const env::FleetEnv& env, int u, const std::vector<Vec2>& planned, const MoveSet& legal) override;

 private:
  std::vector<double> open_;  ///< per GUE: P(no earlier UABS of this step covers it)
};

class FleetCentroid final : public PlannedFleetActor {
 protected:
  void beginPlan(const env::FleetEnv& env) override;
  int choose(const env::FleetEnv& env, int u, const std::vector<Vec2>& planned, const MoveSet& legal) override;

 private:
  std::vector<Vec2> centres_;
  std::vector<int> counts_;
};

/// The names makeFleetReference knows: hover, random, greedy, centroid.
const std::vector<std::string>& fleetReferenceNames();
bool isFleetReference(const std::string& name);
/// The fleet form of reference policy `name`; ConfigError naming it otherwise.
std::unique_ptr<env::FleetActor> makeFleetReference(const std::string& name);

}  // namespace uabs::learn
