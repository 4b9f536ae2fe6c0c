// A fleet learner as the one method a checkpoint saves (fleet_method.hpp).

#include "uabs/learn/fleet_method.hpp"

#include "uabs/core/error.hpp"
#include "uabs/learn/fleet_references.hpp"
#include "uabs/learn/method_registry.hpp"

namespace uabs::learn {

bool hasFleetForm(const std::string& method) { return isLearner(method) || isFleetReference(method); }

void requireFleetForm(const std::string& method, int fleet_size, const std::string& origin, const std::string& key) {
  if (hasFleetForm(method)) return;
  std::string forms;
  for (const auto& m : methodRegistry())
    if (hasFleetForm(m.name)) forms += (forms.empty() ? "" : ", ") + m.name;
  throw ConfigError(origin, key, "\"" + method + "\" has no fleet form (fleet.size = " + std::to_string(fleet_size) +
                                     "): a fleet flies " + forms);
}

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
