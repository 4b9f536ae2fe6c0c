#include "uabs/learn/fleet_references.hpp"

#include "uabs/core/error.hpp"

namespace uabs::learn {

namespace {
class FleetHover final : public env::FleetActor {
 public:
  env::ActionChoice act(const Eigen::VectorXd&, const env::FleetEnv&, int, Rng&) override { return {0, 1.0}; }
};
}  // namespace

bool isFleetReference(const std::string& name) { return name == "hover"; }

std::unique_ptr<env::FleetActor> makeFleetReference(const std::string& name) {
  if (name == "hover") return std::make_unique<FleetHover>();
  throw ConfigError("", "experiment.methods", "no fleet form of \"" + name + "\"");
}

}  // namespace uabs::learn
