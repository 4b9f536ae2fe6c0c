#pragma once
// Internal: what the three learners share - N episodes of REINFORCE (eqs. (8)-(9)) from
// theta_i^0 through the episode loop's hooks - with the choice of theta_i^0 and what is
// kept afterwards left to each.

#include <filesystem>
#include <string>
#include <vector>

#include "uabs/learn/actors.hpp"
#include "uabs/learn/method_registry.hpp"
#include "uabs/learn/reinforce.hpp"

namespace uabs::learn {

class PolicyLearner : public Method {
 public:
  /// `carried_file`: the learner carries one vector from task to task (carried_: transfer
  /// theta*_{i-1}, CoMPS theta^0), the next task's initialisation once set, saved in a
  /// checkpoint as <folder>/<carried_file>; empty for a learner that carries none
  /// (conventional RL).
  explicit PolicyLearner(const MethodSetup& setup, std::string carried_file = {});
  std::optional<Eigen::VectorXd> nextInitialisation() const override;
  bool replaceNextInitialisation(const Eigen::VectorXd& theta0) override;
  void saveState(const std::filesystem::path& folder) const override;
  void loadState(const std::filesystem::path& folder) override;
  std::optional<Eigen::VectorXd> deployable(bool adapted) const override;
  std::unique_ptr<env::Actor> makeActor(const Eigen::VectorXd* theta, bool argmax) const override;

 protected:
  /// theta_i^0.
  virtual Eigen::VectorXd initialisation(int task) = 0;
  /// Whether finishTask needs the episodes of the task.
  virtual bool keepsExperience() const { return false; }
  /// After the N episodes: theta_i^0, theta*_i and (if kept) the full experience set.
  virtual void finishTask(int task, const Eigen::VectorXd& theta0, const Eigen::VectorXd& theta_star,
                          std::vector<env::Experience>&& experiences, int best, TaskOutcome& outcome) = 0;

  /// A fresh initialisation for task i (conventional RL's, and everybody's at i = 0).
  Eigen::VectorXd freshInitialisation(int task) const;

  policy::MlpPolicy policy_;
  ReinforceConfig reinforce_config_;  ///< the reinforce section: eta, gamma, returns, the task-phase learner
  std::unique_ptr<TaskPhase> phase_;  ///< the within-task learner (reinforce.task_phase)
  Eigen::VectorXd carried_;  ///< the vector carried to the next task; empty until a task sets it

 private:
  void beginTask(const TaskRun& run, TaskOutcome& out) final;
  env::Actor& actor() final { return actor_; }
  void afterEpisode(env::Experience&& episode) final;
  void endTask(const TaskRun& run, TaskOutcome& out) final;

  std::string carried_file_;
  Eigen::VectorXd theta0_;
  Eigen::VectorXd theta_;  ///< theta_{i,n}: the policy of the current episode
  PolicyActor actor_;      ///< acts with theta_
  std::vector<env::Experience> kept_;
  Eigen::VectorXd last_adapted_;  ///< theta*_i of the last finished task
  int next_task_ = 0;             ///< i + 1 of the last finished task
};

}  // namespace uabs::learn
