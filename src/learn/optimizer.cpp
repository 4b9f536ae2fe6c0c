#include "uabs/learn/optimizer.hpp"

#include <cmath>

namespace uabs::learn {

Optimizer::Optimizer(OptimizerConfig config, double learning_rate) : config_(config), lr_(learning_rate) {}

void Optimizer::reset() {
  m_.resize(0);
  v_.resize(0);
  steps_ = 0;
}

void Optimizer::ascend(Eigen::VectorXd& theta, const Eigen::VectorXd& g_in) {
  Eigen::VectorXd g = g_in;
  if (config_.max_gradient_norm > 0.0) {
    const double n = g.norm();
    if (n > config_.max_gradient_norm) g *= config_.max_gradient_norm / n;
  }
  if (config_.kind == OptimizerKind::Sgd) {
    theta.noalias() += lr_ * g;
    return;
  }
  if (m_.size() != theta.size()) {
    m_ = Eigen::VectorXd::Zero(theta.size());
    v_ = Eigen::VectorXd::Zero(theta.size());
    steps_ = 0;
  }
  ++steps_;
  m_ = config_.beta1 * m_ + (1.0 - config_.beta1) * g;
  v_ = config_.beta2 * v_ + (1.0 - config_.beta2) * g.cwiseAbs2();
  const double c1 = 1.0 - std::pow(config_.beta1, static_cast<double>(steps_));
  const double c2 = 1.0 - std::pow(config_.beta2, static_cast<double>(steps_));
  theta.array() += lr_ * (m_.array() / c1) / ((v_.array() / c2).sqrt() + config_.epsilon);
}

}  // namespace uabs::learn
