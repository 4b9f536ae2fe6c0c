// PPO with a linear value baseline and GAE (ppo.hpp).

#include "uabs/learn/ppo.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "uabs/learn/entropy.hpp"

namespace uabs::learn {

Eigen::VectorXd gaeAdvantages(const Eigen::VectorXd& rewards, const Eigen::VectorXd& values, double gamma, double lambda) {
  const Eigen::Index T = rewards.size();
  Eigen::VectorXd A(T);
  double next = 0.0;
  for (Eigen::Index t = T - 1; t >= 0; --t) {
    const double delta = rewards[t] + gamma * values[t + 1] - values[t];
    next = delta + gamma * lambda * next;
    A[t] = next;
  }
  return A;
}

void LinearBaseline::reset() {
  gram_.clear();
  rhs_.clear();
  w_.resize(0);
}

Eigen::MatrixXd LinearBaseline::features(const Eigen::MatrixXd& states) {
  const Eigen::Index T = states.rows();
  const Eigen::Index d = states.cols();
  Eigen::MatrixXd phi(T, d + 4);
  phi.leftCols(d) = states;
  for (Eigen::Index t = 0; t < T; ++t) {
    const double u = T > 0 ? static_cast<double>(t) / static_cast<double>(T) : 0.0;
    phi(t, d) = u;
    phi(t, d + 1) = u * u;
    phi(t, d + 2) = u * u * u;
    phi(t, d + 3) = 1.0;
  }
  return phi;
}

Eigen::VectorXd LinearBaseline::values(const Eigen::MatrixXd& states) const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(states.rows() + 1);
  if (fitted() && states.rows() > 0) v.head(states.rows()) = features(states) * w_;
  return v;
}

void LinearBaseline::fit(const Eigen::MatrixXd& states, const Eigen::VectorXd& returns) {
  if (states.rows() == 0) return;
  const Eigen::MatrixXd phi = features(states);
  if (!gram_.empty() && gram_.front().rows() != phi.cols()) reset();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(phi.cols(), phi.cols());
  g.selfadjointView<Eigen::Lower>().rankUpdate(phi.transpose());
  Eigen::MatrixXd full = g.selfadjointView<Eigen::Lower>();
  gram_.push_back(std::move(full));
  rhs_.push_back(phi.transpose() * returns);
  while (static_cast<int>(gram_.size()) > episodes_) {
    gram_.pop_front();
    rhs_.pop_front();
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(phi.cols(), phi.cols());
  Eigen::VectorXd b = Eigen::VectorXd::Zero(phi.cols());
  for (std::size_t k = 0; k < gram_.size(); ++k) {
    A += gram_[k];
    b += rhs_[k];
  }
  // Ridge scaled to the features' size, as rllab's (reg_coeff * I), raised until solvable.
  for (double reg = ridge_; reg < 1e6; reg *= 10.0) {
    Eigen::MatrixXd M = A;
    M.diagonal().array() += reg;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(M);
    if (ldlt.info() != Eigen::Success) continue;
    Eigen::VectorXd w = ldlt.solve(b);
    if (w.allFinite()) {
      w_ = std::move(w);
      return;
    }
  }
}

Ppo::Ppo(const policy::MlpPolicy& policy, ReinforceConfig config)
    : policy_(policy),
      config_(std::move(config)),
      optimizer_(config_.optimizer, config_.learning_rate),
      baseline_(config_.ppo.baseline_ridge, config_.ppo.baseline_episodes) {}

void Ppo::beginTask() {
  optimizer_.reset();
  baseline_.reset();
}

Eigen::VectorXd Ppo::advantages(const env::Experience& e) const {
  Eigen::VectorXd A = gaeAdvantages(e.rewards, baseline_.values(e.states), config_.discount, config_.ppo.gae_lambda);
  if (config_.ppo.normalize_advantages && A.size() > 1) {
    const double mean = A.mean();
    const double sd = std::sqrt((A.array() - mean).square().mean());
    A = sd > 1e-12 ? Eigen::VectorXd((A.array() - mean) / sd) : Eigen::VectorXd::Zero(A.size());
  }
  return A;
}

Eigen::VectorXd Ppo::surrogateGradient(const Eigen::VectorXd& theta, const env::Experience& e,
                                       const Eigen::VectorXd& A) const {
  const Eigen::VectorXd l = policy_.logProbabilities(theta, e.states, e.actions);
  const double eps = config_.ppo.clip;
  Eigen::VectorXd w(A.size());
  for (Eigen::Index t = 0; t < A.size(); ++t) {
    const double r = std::exp(l[t] - std::log(e.behaviour[t]));
    // min(r A, clip(r) A) is the clipped constant exactly when r has left [1 - eps, 1 + eps]
    // on the side that A favours: its gradient is then zero.
    const bool clipped = A[t] >= 0.0 ? r > 1.0 + eps : r < 1.0 - eps;
    w[t] = clipped ? 0.0 : A[t] * r;
  }
  Eigen::VectorXd g = policy_.logProbGradient(theta, e.states, e.actions, w);
  if (config_.entropy_bonus > 0.0) g += config_.entropy_bonus * entropyGradient(policy_, theta, e.states);
  return g;
}

void Ppo::update(Eigen::VectorXd& theta, const env::Experience& e) {
  if (e.steps() == 0) return;
  const Eigen::VectorXd A = advantages(e);
  for (int k = 0; k < config_.ppo.epochs; ++k) optimizer_.ascend(theta, surrogateGradient(theta, e, A));
  baseline_.fit(e.states, env::discountedReturns(e.rewards, config_.discount));
}

TaskPhaseInfo ppoPhase() {
  return {"ppo", "PPO: clipped surrogate, GAE over a linear value baseline, reinforce.ppo.epochs steps per episode",
          [](const policy::MlpPolicy& policy, const ReinforceConfig& c) { return std::make_unique<Ppo>(policy, c); }};
}

}  // namespace uabs::learn
