// The live mode's methods as one checkpointed learner state.
#include "learner_set.hpp"

#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/runner/setup.hpp"

namespace uabs::live {

namespace fs = std::filesystem;

std::vector<std::string> liveMethods(const runner::LiveConfig& live) {
  std::vector<std::string> names{live.deployed};
  names.insert(names.end(), live.shadows.begin(), live.shadows.end());
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string field = k == 0 ? "live.deployed" : "live.shadows[" + std::to_string(k - 1) + "]";
    if (learn::findMethod(names[k]) == nullptr)
      throw ConfigError(field, "", "unknown method \"" + names[k] + "\" (one of: " + learn::methodNames() + ")");
    for (std::size_t j = 0; j < k; ++j)
      if (names[j] == names[k]) throw ConfigError(field, "", "method \"" + names[k] + "\" is listed twice");
  }
  return names;
}

LearnerSet::LearnerSet(const runner::ExperimentConfig& config, std::uint64_t seed, int input_dim,
                       const fs::path& store_folder)
    : Method(runner::methodSetup(config, "live", seed, input_dim, store_folder)) {
  for (const auto& name : liveMethods(config.live))
    methods_.push_back(learn::makeMethod(runner::methodSetup(config, name, seed, input_dim, store_folder)));
  loaded_ = flying(0, runner::Handover::Initialisation);  // the fresh start, explicit
  current_ = loaded_;
}

bool LearnerSet::learns(std::size_t k) const {
  const auto* info = learn::findMethod(methods_[k]->name());
  return info != nullptr && info->learns;
}

Flying LearnerSet::flying(int version, runner::Handover handover) const {
  Flying f;
  f.version = version;
  for (const auto& m : methods_)
    f.thetas.push_back(m->deployable(handover == runner::Handover::Adapted));
  return f;
}

std::unique_ptr<env::Actor> LearnerSet::actor(std::size_t k, const Flying& flying, bool argmax) const {
  const auto& theta = flying.thetas.at(k);
  return methods_[k]->makeActor(theta ? &*theta : nullptr, argmax);
}

void LearnerSet::saveState(const fs::path& folder) const {
  for (std::size_t k = 0; k < methods_.size(); ++k) {
    const fs::path sub = folder / methods_[k]->name();
    makeDirectories(sub);
    methods_[k]->saveState(sub);
    if (current_.thetas[k]) writeVectorFile(sub / "flying.vec", *current_.thetas[k]);
  }
}

fs::path methodStateFolder(const fs::path& folder, const std::string& method) {
  const fs::path sub = folder / method;
  if (!fs::exists(sub))
    throw ConfigError((folder.parent_path() / "checkpoint.json").string(), "files",
                      "the checkpoint holds no state of method \"" + method +
                          "\": this state folder was made with other live.deployed / live.shadows");
  return sub;
}

void LearnerSet::loadState(const fs::path& folder) {
  for (std::size_t k = 0; k < methods_.size(); ++k) {
    const fs::path sub = methodStateFolder(folder, methods_[k]->name());
    methods_[k]->loadState(sub);
    if (fs::exists(sub / "flying.vec")) loaded_.thetas[k] = readVectorFile(sub / "flying.vec");
  }
  current_ = loaded_;
}

env::Actor& LearnerSet::actor() {
  throw Error("the live learner set is not a method that acts (use at(k))");
}

}  // namespace uabs::live
