// The live mode's fleet methods as one checkpointed learner state.
#include "fleet_set.hpp"

#include "learner_set.hpp"
#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/runner/setup.hpp"

namespace uabs::live {

namespace fs = std::filesystem;

FleetSet::FleetSet(const runner::ExperimentConfig& config, std::uint64_t seed, int input_dim, const fs::path& store_folder)
    : Method(runner::methodSetup(config, "live", seed, input_dim, store_folder)) {
  const auto names = liveMethods(config.live);
  for (std::size_t k = 0; k < names.size(); ++k) {
    learn::requireFleetForm(names[k], config.fleet.size,
                            k == 0 ? "live.deployed" : "live.shadows[" + std::to_string(k - 1) + "]", "");
    methods_.push_back(std::make_unique<learn::FleetMethod>(
        runner::methodSetup(config, names[k], seed, input_dim, store_folder), config.fleet.learning, config.fleet.size));
  }
  loaded_ = flying(0, runner::Handover::Initialisation);
  current_ = loaded_;
}

FleetFlying FleetSet::flying(int version, runner::Handover handover) const {
  FleetFlying f;
  f.version = version;
  for (const auto& m : methods_) f.thetas.push_back(m->fleet().deployable(handover == runner::Handover::Adapted));
  return f;
}

std::unique_ptr<env::FleetActor> FleetSet::actor(std::size_t k, const FleetFlying& flying, bool argmax) const {
  const auto& thetas = flying.thetas.at(k);
  return at(k).makeActor(thetas.empty() ? nullptr : &thetas, argmax);
}

std::optional<Eigen::VectorXd> FleetSet::nextInitialisation() const { return methods_[0]->nextInitialisation(); }

void FleetSet::saveState(const fs::path& folder) const {
  for (std::size_t k = 0; k < methods_.size(); ++k) {
    const fs::path sub = folder / methods_[k]->name();
    makeDirectories(sub);
    methods_[k]->saveState(sub);
    const auto& thetas = current_.thetas[k];
    for (std::size_t u = 0; u < thetas.size(); ++u)
      writeVectorFile(sub / ("flying_" + std::to_string(u) + ".vec"), thetas[u]);
  }
}

void FleetSet::loadState(const fs::path& folder) {
  for (std::size_t k = 0; k < methods_.size(); ++k) {
    const fs::path sub = methodStateFolder(folder, methods_[k]->name());
    methods_[k]->loadState(sub);
    auto& thetas = loaded_.thetas[k];
    for (std::size_t u = 0; u < thetas.size(); ++u) {
      const fs::path f = sub / ("flying_" + std::to_string(u) + ".vec");
      if (!fs::exists(f))
        throw ConfigError((folder.parent_path() / "checkpoint.json").string(), "files",
                          "the checkpoint holds no policy of UABS " + std::to_string(u) + " of method \"" +
                              methods_[k]->name() + "\" (" + f.string() + "): it was made with another fleet.size");
      thetas[u] = readVectorFile(f);
    }
  }
  current_ = loaded_;
}

std::unique_ptr<env::Actor> FleetSet::makeActor(const Eigen::VectorXd*, bool) const {
  throw Error("the live fleet set flies fleet actors (use actor(k, flying, argmax))");
}

env::Actor& FleetSet::actor() { throw Error("the live fleet set is not a method that acts (use actor(k, ...))"); }

}  // namespace uabs::live
