#pragma once
// Internal: what CoMPS does at the end of a task, in two parts that the one-UABS learner
// (comps_learner.cpp) and the fleet learner (fleet_learner.cpp) share: keep the task's
// experience in a store, and meta-update an initialisation from a store alone.

#include <cstdint>
#include <vector>

#include "uabs/learn/comps.hpp"
#include "uabs/learn/experience_store.hpp"
#include "uabs/learn/reinforce.hpp"

namespace uabs::learn {

/// E_i and E*_i (eq. (11)-(12)) into `store` under `key`; with comps.max_stored_tasks > 0
/// a uniform reservoir over the keys 0..key seen so far (its draw from `seed` and `key`).
void keepTaskExperience(ExperienceStore& store, std::int64_t key, const std::vector<env::Experience>& full_set, int best,
                        const CompsConfig& comps, std::uint64_t seed);

/// eq. (15) I_meta times on `theta0` from `store` after task `task`, its draws from `seed`
/// and `task`; the optimiser's moments are reset first. Returns the extras line
/// {"iterations", "first_loss", "last_loss", "seconds"}.
config::Json metaUpdateAfterTask(const policy::MlpPolicy& policy, Eigen::VectorXd& theta0, const ExperienceStore& store,
                                 const CompsConfig& comps, const ReinforceConfig& reinforce, Optimizer& meta_optimizer,
                                 SkilledChooser& skilled, std::uint64_t seed, int task);

}  // namespace uabs::learn
