#pragma once
/// \file task_phase.hpp
/// The within-task learner of the three policy learners (conventional, transfer, CoMPS):
/// what turns theta_i^0 into theta*_i over the N episodes of task i. The paper's is
/// REINFORCE (eqs. (8)-(9), reinforce.hpp); PPO with a learned baseline and GAE (ppo.hpp)
/// is the other one. The meta-update of CoMPS (eqs. (13)-(15)) does not depend on it.
///
/// A task-phase learner is one file plus one line in src/learn/task_phases.def, chosen by
/// `reinforce.task_phase`.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "uabs/env/experience.hpp"
#include "uabs/policy/mlp.hpp"

namespace uabs::learn {

struct ReinforceConfig;

class TaskPhase {
 public:
  virtual ~TaskPhase() = default;
  /// Starts a task: forgets the optimizer's moments and anything fitted on the last task.
  virtual void beginTask() = 0;
  /// One update of theta from episode e, sampled by pi_theta itself (e.behaviour).
  virtual void update(Eigen::VectorXd& theta, const env::Experience& e) = 0;
};

struct TaskPhaseInfo {
  std::string name;  ///< the value of reinforce.task_phase
  std::string doc;   ///< one line for `uabs config --describe`
  std::function<std::unique_ptr<TaskPhase>(const policy::MlpPolicy&, const ReinforceConfig&)> make;
};

/// Every task-phase learner of this build (task_phases.def).
const std::vector<TaskPhaseInfo>& taskPhaseRegistry();
/// "reinforce, ppo".
std::string taskPhaseNames();
bool isTaskPhase(const std::string& name);
/// The task-phase learner named by config.task_phase (ConfigError naming the key if unknown).
std::unique_ptr<TaskPhase> makeTaskPhase(const policy::MlpPolicy& policy, const ReinforceConfig& config);

}  // namespace uabs::learn
