#pragma once
/// \file comps.hpp
/// Continual Meta Policy Search (Section III-B; Berseth et al. 2021), the pieces:
///   eq. (13) off-policy inner step   theta~*_i(theta0) = theta0 + eta sum_t rho_t
///                                      grad log pi_theta0(a_t|s_t) G_t,
///            rho_t = pi_theta0(a_t|s_t) / pi_{theta_{i,n}}(a_t|s_t) (truncated, see below)
///   eq. (14) behaviour-cloning loss  J~_i(theta) = - sum_t log pi_theta(a*_t | s*_t)
///            on the skilled episode n* of task i
///   eq. (15) meta-update             theta0 <- theta0 - kappa / B sum_{b} grad_theta0 J~_b(theta~*_b(theta0))
///            over B tasks sampled from those seen (the paper's 1/(i+1) sum, estimated).
///
/// The meta-gradient goes through the inner step exactly (second order):
///   d/dtheta0 J~(theta0 + eta u(theta0)) = (I + eta du/dtheta0)^T g,  g = grad J~(theta~*),
/// where u = sum_t G_t w_t grad l_t, w_t = min(rho_t, c) and l_t = log pi_theta0(a_t|s_t).
///   du/dtheta0 = sum_t G_t [ w_t Hess l_t + [rho_t < c] rho_t grad l_t grad l_t^T ]
/// (d rho_t = rho_t d l_t; a truncated ratio is a constant). It is symmetric, so the
/// meta-gradient is g + eta * policy.logProbHvp(alpha = G w, beta = G rho [rho < c], v = g).
/// The first-order variant drops the second term: the meta-gradient is g.

#include <Eigen/Core>
#include <optional>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/experience.hpp"
#include "uabs/learn/optimizer.hpp"
#include "uabs/policy/mlp.hpp"

namespace uabs::learn {

class ExperienceStore;

struct CompsConfig {
  double meta_learning_rate = 1e-4;          ///< kappa (Table I)
  int meta_iterations = 400;                 ///< I_meta: meta-gradient steps after each task
  int meta_batch_tasks = 2;                  ///< B: tasks sampled per meta-gradient step
  std::optional<double> inner_learning_rate; ///< eta of eq. (13); null = REINFORCE's eta
  double importance_clip = 10.0;             ///< c: rho_t is truncated at c (0 = no truncation)
  bool second_order = true;                  ///< differentiate through the inner step
  OptimizerConfig meta_optimizer;            ///< update rule of eq. (15)
  int max_stored_tasks = 0;                  ///< 0 = keep every task; else a uniform reservoir of this size

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("meta_learning_rate", meta_learning_rate, positive(), "kappa (Table I): meta learning rate, eq. (15)");
    v("meta_iterations", meta_iterations, between(0, 100000), "I_meta: meta-gradient steps after each task");
    v("meta_batch_tasks", meta_batch_tasks, between(1, 100000), "B: tasks sampled per meta-gradient step");
    v("inner_learning_rate", inner_learning_rate, positive(), "eta of eq. (13); null = reinforce.learning_rate");
    v("importance_clip", importance_clip, nonNegative(), "truncate rho_t at this value (0 = no truncation)");
    v("second_order", second_order, any(), "meta-gradient through the inner step (false = first order)");
    v("meta_optimizer", meta_optimizer, any(), "update rule of eq. (15)");
    v("max_stored_tasks", max_stored_tasks, between(0, 100000000),
      "tasks kept in the experience store (0 = all; else a uniform reservoir)");
  }
};

/// The inner step of eq. (13) and what its derivative needs.
struct InnerStep {
  Eigen::VectorXd theta;   ///< theta~* = theta0 + eta u
  Eigen::VectorXd rho;     ///< untruncated importance ratios rho_t
  Eigen::VectorXd weight;  ///< G_t w_t (alpha of the HVP)
  Eigen::VectorXd curvature;  ///< G_t rho_t [rho_t < c] (beta of the HVP)
};

/// eq. (13) on one episode of the full set (states, actions, rewards, behaviour probs).
InnerStep innerStep(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta0, const env::Experience& episode,
                    double gamma, double eta, double clip);

/// eq. (14): - sum_t log pi_theta(a*_t | s*_t) on the skilled episode.
double behaviourCloningLoss(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta, const env::Experience& skilled);

/// Value and exact gradient of the meta-objective of one task, theta0 -> J~(theta~*(theta0)).
struct MetaGradient {
  double loss = 0.0;
  Eigen::VectorXd gradient;
};
MetaGradient metaGradient(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta0, const env::Experience& episode,
                          const env::Experience& skilled, double gamma, double eta, double clip, bool second_order);

/// Statistics of one meta-update (after one task).
struct MetaUpdateStats {
  int iterations = 0;
  double first_loss = 0.0;  ///< mean meta-objective over the first batch
  double last_loss = 0.0;   ///< mean meta-objective over the last batch
  double seconds = 0.0;
};

/// eq. (15), I_meta times: each step samples B tasks from the store (uniformly, without
/// replacement when the store has at least B), one episode of each full set uniformly,
/// and descends the mean meta-gradient. Uses only stored experience.
MetaUpdateStats metaUpdate(const policy::MlpPolicy& policy, Eigen::VectorXd& theta0, const ExperienceStore& store,
                           const CompsConfig& config, double gamma, double eta, Optimizer& meta_optimizer, Rng& rng);

}  // namespace uabs::learn
