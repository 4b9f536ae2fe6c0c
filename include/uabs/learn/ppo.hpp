#pragma once
/// \file ppo.hpp
/// PPO (Schulman et al. 2017) as a task-phase learner (task_phase.hpp): after each episode,
/// `epochs` ascent steps on the clipped surrogate
///   L(theta) = sum_t min(r_t A_t, clip(r_t, 1 - eps, 1 + eps) A_t),
///   r_t = pi_theta(a_t|s_t) / pi_old(a_t|s_t)   (pi_old: the policy that acted, e.behaviour)
/// whose gradient is sum_t [not clipped] A_t r_t grad log pi_theta(a_t|s_t), one
/// logProbGradient with weights A_t r_t. A_t is the generalised advantage estimate
///   delta_t = r[t] + gamma V(s_{t+1}) - V(s_t),   A_t = sum_l (gamma lambda)^l delta_{t+l},
/// V(s_T) = 0 at the horizon, with a linear value baseline V(s_t) = w . phi_t,
/// phi_t = [x_t, u, u^2, u^3, 1], u = t / T (the linear feature baseline of rllab/garage,
/// which the CoMPS prototype uses), fitted by ridge least squares to the discounted returns
/// G[t] (eq. (8)'s) of the task's last `baseline_episodes` episodes, after each update; the
/// first episode of a task has V = 0. The sum over t is kept (not a mean) so that eta means
/// what it means for eq. (9). The entropy bonus (reinforce.entropy_bonus) adds to the
/// ascent direction as for REINFORCE.

#include <Eigen/Core>
#include <deque>

#include "uabs/learn/optimizer.hpp"
#include "uabs/learn/reinforce.hpp"
#include "uabs/learn/task_phase.hpp"

namespace uabs::learn {

/// GAE advantages for one episode: values has T + 1 entries (values[T] = V at the end).
Eigen::VectorXd gaeAdvantages(const Eigen::VectorXd& rewards, const Eigen::VectorXd& values, double gamma, double lambda);

/// The linear value baseline V(s_t) = w . phi_t, fitted on the last K episodes.
class LinearBaseline {
 public:
  LinearBaseline(double ridge, int episodes) : ridge_(ridge), episodes_(episodes) {}
  void reset();
  bool fitted() const noexcept { return w_.size() > 0; }
  /// V(s_0..s_{T-1}) and V(s_T) = 0 (T + 1 entries; all zero before the first fit).
  Eigen::VectorXd values(const Eigen::MatrixXd& states) const;
  /// Adds the episode (its returns as targets) and refits on the last K episodes.
  void fit(const Eigen::MatrixXd& states, const Eigen::VectorXd& returns);
  /// phi_t for every row (T x (dim + 4)).
  static Eigen::MatrixXd features(const Eigen::MatrixXd& states);

 private:
  double ridge_;
  int episodes_;
  std::deque<Eigen::MatrixXd> gram_;  ///< phi^T phi of each kept episode
  std::deque<Eigen::VectorXd> rhs_;   ///< phi^T G of each kept episode
  Eigen::VectorXd w_;
};

class Ppo final : public TaskPhase {
 public:
  Ppo(const policy::MlpPolicy& policy, ReinforceConfig config);
  void beginTask() override;
  void update(Eigen::VectorXd& theta, const env::Experience& e) override;
  /// The ascent direction of the clipped surrogate at theta (plus the entropy bonus).
  Eigen::VectorXd surrogateGradient(const Eigen::VectorXd& theta, const env::Experience& e,
                                    const Eigen::VectorXd& advantages) const;
  /// The advantages the next update would use for episode e.
  Eigen::VectorXd advantages(const env::Experience& e) const;

 private:
  const policy::MlpPolicy& policy_;
  ReinforceConfig config_;
  Optimizer optimizer_;
  LinearBaseline baseline_;
};

}  // namespace uabs::learn
