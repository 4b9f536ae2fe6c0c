#pragma once
/// \file entropy.hpp
/// The entropy bonus: H(theta) = sum_t H(pi_theta(.|s_t)), H(p) = - sum_a p_a log p_a, and
/// its exact gradient. With l_a = log p_a and dH/dz_a = -p_a (l_a + H) for the logits z,
///   grad H = sum_t sum_a c_{t,a} grad l_{t,a},   c_{t,a} = -p_{t,a} (l_{t,a} + H_t),
/// since sum_a c_{t,a} = 0 makes the softmax's common term vanish. So it is one
/// logProbGradient over every (state, action) pair with weights c: no new derivative code.

#include <Eigen/Core>

#include "uabs/policy/mlp.hpp"

namespace uabs::learn {

/// sum_t H(pi_theta(.|x_t)) over the rows x_t of X.
double policyEntropy(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta, const Eigen::MatrixXd& X);

/// grad_theta of policyEntropy.
Eigen::VectorXd entropyGradient(const policy::MlpPolicy& policy, const Eigen::VectorXd& theta, const Eigen::MatrixXd& X);

}  // namespace uabs::learn
