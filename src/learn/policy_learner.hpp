#pragma once
// Internal: the part shared by the three learners - N episodes of REINFORCE from
// theta_i^0 - with the choice of theta_i^0 and what is kept afterwards left to each.

#include "uabs/learn/method.hpp"

namespace uabs::learn {

class PolicyLearner : public Method {
 public:
  explicit PolicyLearner(const MethodSetup& setup);

  TaskOutcome runTask(const TaskRun& run) final;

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

  MethodSetup setup_;
  policy::MlpPolicy policy_;
  Reinforce reinforce_;
};

}  // namespace uabs::learn
