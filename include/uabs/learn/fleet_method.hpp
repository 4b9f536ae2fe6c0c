#pragma once
/// \file fleet_method.hpp
/// A fleet learner (fleet_learner.hpp) as a learn::Method, for what checkpoints one
/// method (service::writeCheckpoint and loadCheckpoint: `uabs serve` with a fleet, and
/// every method of `uabs live`'s fleet set): its name, saveState, loadState and
/// nextInitialisation delegate to the FleetLearner. It does not fly as a one-UABS method:
/// the fleet flies through fleet().runTask (runner::FleetTaskRunner).

#include <optional>
#include <string>

#include "uabs/learn/fleet_learner.hpp"
#include "uabs/learn/method.hpp"

namespace uabs::learn {

/// Whether `method` flies a fleet (FleetLearner takes it): a learner (comps, transfer,
/// conventional) or a reference with a fleet form (hover, random, greedy, centroid).
bool hasFleetForm(const std::string& method);
/// ConfigError(origin, key) naming the methods that have one, unless `method` has a fleet
/// form (a fleet of `fleet_size` UABS asked for it).
void requireFleetForm(const std::string& method, int fleet_size, const std::string& origin, const std::string& key);

class FleetMethod final : public Method {
 public:
  FleetMethod(const MethodSetup& setup, FleetLearning mode, int fleet_size);

  FleetLearner& fleet() noexcept { return fleet_; }
  const FleetLearner& fleet() const noexcept { return fleet_; }

  /// UABS 0's kept initialisation theta_{0,i+1}^0 (a checkpoint's init.vec); none for a
  /// method that keeps none (conventional, the references) or before it has one.
  std::optional<Eigen::VectorXd> nextInitialisation() const override;
  /// FleetLearner::saveState / loadState: theta0_<k>.vec, adapted_<u>.vec, fleet.json.
  void saveState(const std::filesystem::path& folder) const override { fleet_.saveState(folder); }
  void loadState(const std::filesystem::path& folder) override { fleet_.loadState(folder); }
  /// Throws: a fleet flies fleet actors (fleet().makeActor).
  std::unique_ptr<env::Actor> makeActor(const Eigen::VectorXd* theta, bool argmax) const override;

 protected:
  env::Actor& actor() override;

 private:
  FleetLearner fleet_;
};

}  // namespace uabs::learn
