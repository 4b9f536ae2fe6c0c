#pragma once
// Internal to `uabs live` with a fleet (fleet.size = U > 1): the deployed method and its
// shadows as learn::FleetLearners, one learner state that one checkpoint commits after
// each window (as LearnerSet does for one UABS).

#include <filesystem>
#include <memory>
#include <vector>

#include "uabs/env/fleet_episode.hpp"
#include "uabs/learn/fleet_method.hpp"
#include "uabs/runner/experiment_config.hpp"

namespace uabs::live {

/// The parameters each method's UABS fly after `version` learned windows: per method, one
/// theta_u per UABS (empty: a reference method).
struct FleetFlying {
  int version = 0;
  std::vector<std::vector<Eigen::VectorXd>> thetas;  ///< [method][u], in FleetSet order
};

class FleetSet final : public learn::Method {
 public:
  /// The deployed method first, then the shadows (liveMethods), each with a fleet form;
  /// CoMPS's stores in `store_folder`/uabs_<u> (pooled: fleet).
  FleetSet(const runner::ExperimentConfig& config, std::uint64_t seed, int input_dim,
           const std::filesystem::path& store_folder);

  std::size_t size() const noexcept { return methods_.size(); }
  learn::FleetLearner& at(std::size_t k) { return methods_[k]->fleet(); }
  const learn::FleetLearner& at(std::size_t k) const { return methods_[k]->fleet(); }
  bool learns(std::size_t k) const { return at(k).learns(); }

  /// What every method's UABS fly now: theta*_{u,i} (adapted) or theta_{u,i+1}^0.
  FleetFlying flying(int version, runner::Handover handover) const;
  /// A self-contained fleet actor of method k over `flying`.
  std::unique_ptr<env::FleetActor> actor(std::size_t k, const FleetFlying& flying, bool argmax) const;
  const FleetFlying& loaded() const noexcept { return loaded_; }
  void setFlying(FleetFlying f) { current_ = std::move(f); }

  // learn::Method: the checkpoint of the whole set (init.vec: the deployed method's first
  // kept initialisation).
  std::optional<Eigen::VectorXd> nextInitialisation() const override;
  void saveState(const std::filesystem::path& folder) const override;
  void loadState(const std::filesystem::path& folder) override;
  std::unique_ptr<env::Actor> makeActor(const Eigen::VectorXd* theta, bool argmax) const override;

 protected:
  env::Actor& actor() override;

 private:
  std::vector<std::unique_ptr<learn::FleetMethod>> methods_;  ///< each saved as one method (fleet_method.hpp)
  FleetFlying current_;  ///< saved with the checkpoint
  FleetFlying loaded_;
};

}  // namespace uabs::live
