#pragma once
/// \file optimizer.hpp
/// Parameter updates. The paper uses plain gradient steps (eq. (9), eq. (15)); Adam is
/// an option (docs/model.md). An optional cap on the gradient norm guards plain steps
/// against the occasional huge REINFORCE gradient.

#include <Eigen/Core>

#include "uabs/core/config_fields.hpp"

namespace uabs::learn {

enum class OptimizerKind { Sgd, Adam };

struct OptimizerConfig {
  OptimizerKind kind = OptimizerKind::Sgd;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  double max_gradient_norm = 0.0;  ///< 0 = no cap

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("kind", kind, any(), "sgd: theta += lr * g (the paper); adam: Adam with the betas below");
    v("beta1", beta1, between(0.0, 0.999999), "Adam first-moment decay");
    v("beta2", beta2, between(0.0, 0.999999999), "Adam second-moment decay");
    v("epsilon", epsilon, positive(), "Adam denominator constant");
    v("max_gradient_norm", max_gradient_norm, nonNegative(), "rescale gradients longer than this (0 = off)");
  }
};

/// Gradient ascent with a learning rate: theta <- theta + lr * step(g).
class Optimizer {
 public:
  Optimizer(OptimizerConfig config, double learning_rate);

  /// Forgets the moment estimates (called at the start of each task).
  void reset();
  /// theta <- theta + lr * g (SGD) or the Adam step along g; ascent on the objective
  /// whose gradient is g (pass -g to descend).
  void ascend(Eigen::VectorXd& theta, const Eigen::VectorXd& g);

  double learningRate() const noexcept { return lr_; }

 private:
  OptimizerConfig config_;
  double lr_;
  Eigen::VectorXd m_, v_;
  long steps_ = 0;
};

}  // namespace uabs::learn

template <>
struct uabs::config::EnumNames<uabs::learn::OptimizerKind> {
  static constexpr std::array<std::pair<uabs::learn::OptimizerKind, const char*>, 2> values{{
      {uabs::learn::OptimizerKind::Sgd, "sgd"},
      {uabs::learn::OptimizerKind::Adam, "adam"},
  }};
};
