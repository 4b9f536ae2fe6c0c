#pragma once
// Internal to `uabs live`: the deployed method and its shadows as one learner state, so
// that one checkpoint (checkpoint.hpp) commits them all at once after each window.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uabs/learn/method.hpp"
#include "uabs/runner/experiment_config.hpp"

namespace uabs::live {

/// The parameters each method flies, after `version` learned windows (null: a reference
/// method, or a learner flying its fresh initialisation).
struct Flying {
  int version = 0;
  std::vector<std::optional<Eigen::VectorXd>> thetas;  ///< per method, in LearnerSet order
};

class LearnerSet final : public learn::Method {
 public:
  /// The deployed method first, then the shadows; CoMPS's store in `store_folder`.
  LearnerSet(const runner::ExperimentConfig& config, std::uint64_t seed, int input_dim,
             const std::filesystem::path& store_folder);

  std::size_t size() const noexcept { return methods_.size(); }
  learn::Method& at(std::size_t k) { return *methods_[k]; }
  const learn::Method& at(std::size_t k) const { return *methods_[k]; }
  bool learns(std::size_t k) const;

  /// What every method flies now: theta*_i (adapted) or theta_{i+1}^0 (initialisation).
  Flying flying(int version, runner::Handover handover) const;
  /// An actor of method k over `flying` (learner thread only: it copies the network).
  std::unique_ptr<env::Actor> actor(std::size_t k, const Flying& flying, bool argmax) const;
  /// The flying parameters loaded with the last checkpoint (version = windows learned).
  const Flying& loaded() const noexcept { return loaded_; }
  void setFlying(Flying f) { current_ = std::move(f); }

  // learn::Method: the checkpoint of the whole set.
  std::optional<Eigen::VectorXd> nextInitialisation() const override { return methods_[0]->nextInitialisation(); }
  void saveState(const std::filesystem::path& folder) const override;
  void loadState(const std::filesystem::path& folder) override;
  std::unique_ptr<env::Actor> makeActor(const Eigen::VectorXd* theta, bool argmax) const override {
    return methods_[0]->makeActor(theta, argmax);
  }

 protected:
  env::Actor& actor() override;

 private:
  std::vector<std::unique_ptr<learn::Method>> methods_;
  Flying current_;  ///< saved with the checkpoint
  Flying loaded_;
};

/// The methods of a live run: deployed, then shadows (checked: registered, distinct).
std::vector<std::string> liveMethods(const runner::LiveConfig& live);

/// A live checkpoint's folder of method `method` (<folder>/<method>, as the sets save it);
/// ConfigError naming the checkpoint when it holds none (another live.deployed / shadows).
std::filesystem::path methodStateFolder(const std::filesystem::path& folder, const std::string& method);

}  // namespace uabs::live
