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
#include <map>
#include <optional>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/experience.hpp"
#include "uabs/learn/optimizer.hpp"
#include "uabs/learn/returns.hpp"
#include "uabs/policy/mlp.hpp"

namespace uabs::learn {

class ExperienceStore;

/// Which stored episodes of a task the behaviour-cloning loss (eq. (14)) imitates.
enum class SkilledSet {
  Best,    ///< n* = argmax_n packets, the paper's E*_i (stored with the task)
  Latest,  ///< n = N: the episode of the most adapted policy
  TopK,    ///< the k best episodes; each meta-step imitates one of them, drawn uniformly
};

/// The step rule of eq. (13)'s inner step.
enum class InnerStepRule {
  Sgd,        ///< theta0 + eta u (the paper)
  Optimizer,  ///< reinforce.optimizer's first step along u: Adam theta0 + eta u / (|u| + eps)
              ///< elementwise, SGD with a gradient cap theta0 + eta s u; the preconditioner D
              ///< (1 / (|u| + eps), or s) is held constant in the meta-gradient: g + eta H (D g)
};

struct CompsConfig {
  double meta_learning_rate = 1e-4;          ///< kappa (Table I)
  int meta_iterations = 400;                 ///< I_meta: meta-gradient steps after each task
  int meta_batch_tasks = 2;                  ///< B: tasks sampled per meta-gradient step
  std::optional<double> inner_learning_rate; ///< eta of eq. (13); null = REINFORCE's eta
  double importance_clip = 10.0;             ///< c: rho_t is truncated at c (0 = no truncation)
  bool second_order = true;                  ///< differentiate through the inner step
  OptimizerConfig meta_optimizer;            ///< update rule of eq. (15)
  int max_stored_tasks = 0;                  ///< 0 = keep every task; else a uniform reservoir of this size
  SkilledSet skilled = SkilledSet::Best;     ///< the skilled episodes of eq. (14)
  int skilled_k = 5;                         ///< k of SkilledSet::TopK
  InnerStepRule inner_step = InnerStepRule::Sgd;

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
    v("skilled", skilled, any(),
      "episodes eq. (14) imitates: best (argmax packets, the paper), latest (episode N), topk (one of the k best)");
    v("skilled_k", skilled_k, between(1, 100000), "k of skilled = topk");
    v("inner_step", inner_step, any(),
      "eq. (13)'s step: sgd (the paper) or optimizer (reinforce.optimizer's first step: Adam's or a capped one)");
  }
};

/// The inner step's preconditioner (InnerStepRule): none for the paper's SGD.
struct InnerRule {
  InnerStepRule rule = InnerStepRule::Sgd;
  OptimizerConfig optimizer;  ///< reinforce.optimizer, for InnerStepRule::Optimizer
};

/// The inner step of eq. (13) and what its derivative needs.
struct InnerStep {
  Eigen::VectorXd theta;   ///< theta~* = theta0 + eta u
  Eigen::VectorXd rho;     ///< untruncated importance ratios rho_t
  Eigen::VectorXd weight;  ///< G_t w_t (alpha of the HVP)
  Eigen::VectorXd curvature;  ///< G_t rho_t [rho_t < c] (beta of the HVP)
  Eigen::VectorXd scale;      ///< the preconditioner D (empty: the identity, the paper's step)
};

/// eq. (13) on one episode of the full set (states, actions, rewards, behaviour probs);
/// G_t weighted as REINFORCE weights it (`returns`).
InnerStep innerStep(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta0, const env::Experience& episode,
                    double gamma, double eta, double clip, ReturnWeights returns = ReturnWeights::Raw,
                    const InnerRule& rule = {});

/// eq. (14): - sum_t log pi_theta(a*_t | s*_t) on the skilled episode.
double behaviourCloningLoss(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta, const env::Experience& skilled);

/// Value and exact gradient of the meta-objective of one task, theta0 -> J~(theta~*(theta0)).
struct MetaGradient {
  double loss = 0.0;
  Eigen::VectorXd gradient;
};
MetaGradient metaGradient(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta0, const env::Experience& episode,
                          const env::Experience& skilled, double gamma, double eta, double clip, bool second_order,
                          ReturnWeights returns = ReturnWeights::Raw, const InnerRule& rule = {});

/// Chooses the skilled episode of a stored task for one meta-step (CompsConfig::skilled).
/// TopK ranks a task's episodes by packets once (loading each episode once) and keeps the
/// ranking; Best and Latest draw nothing from the rng.
class SkilledChooser {
 public:
  SkilledChooser(SkilledSet set, int k) : set_(set), k_(k) {}
  env::Experience choose(const ExperienceStore& store, std::int64_t key, Rng& rng);
  /// The candidate episode indices of a task (best first for TopK).
  std::vector<int> candidates(const ExperienceStore& store, std::int64_t key);

 private:
  SkilledSet set_;
  int k_;
  std::map<std::int64_t, std::vector<int>> ranked_;
};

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
                           const CompsConfig& config, double gamma, double eta, Optimizer& meta_optimizer, Rng& rng,
                           ReturnWeights returns = ReturnWeights::Raw, const InnerRule& rule = {},
                           SkilledChooser* skilled = nullptr);

}  // namespace uabs::learn

template <>
struct uabs::config::EnumNames<uabs::learn::SkilledSet> {
  static constexpr std::array<std::pair<uabs::learn::SkilledSet, const char*>, 3> values{{
      {uabs::learn::SkilledSet::Best, "best"},
      {uabs::learn::SkilledSet::Latest, "latest"},
      {uabs::learn::SkilledSet::TopK, "topk"},
  }};
};

template <>
struct uabs::config::EnumNames<uabs::learn::InnerStepRule> {
  static constexpr std::array<std::pair<uabs::learn::InnerStepRule, const char*>, 2> values{{
      {uabs::learn::InnerStepRule::Sgd, "sgd"},
      {uabs::learn::InnerStepRule::Optimizer, "optimizer"},
  }};
};
