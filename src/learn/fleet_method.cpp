// A fleet learner as the one method a checkpoint saves (fleet_method.hpp).

#include "uabs/learn/fleet_method.hpp"

#include "uabs/core/error.hpp"
#include "uabs/learn/fleet_references.hpp"
#include "uabs/learn/method_registry.hpp"

namespace uabs::learn {

bool hasFleetForm(const std::string& method) { return isLearner(method) || isFleetReference(method); }

FleetMethod::FleetMethod(const MethodSetup& setup, FleetLearning mode, int fleet_size)
    : Method(setup), fleet_(setup, mode, fleet_size) {}

std::optional<Eigen::VectorXd> FleetMethod::nextInitialisation() const {
  if (fleet_.initialisations() == 0) return std::nullopt;
  Eigen::VectorXd theta = fleet_.nextInitialisation(0);
  if (theta.size() == 0) return std::nullopt;
  return theta;
}

std::unique_ptr<env::Actor> FleetMethod::makeActor(const Eigen::VectorXd*, bool) const {
  throw Error("fleet method " + name() + ": a fleet flies fleet actors (FleetLearner::makeActor)");
}

env::Actor& FleetMethod::actor() { throw Error("fleet method " + name() + ": a fleet flies through FleetLearner::runTask"); }

}  // namespace uabs::learn
