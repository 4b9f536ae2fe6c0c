#pragma once
/// \file returns.hpp
/// Discounted returns G[t] = sum_{t' >= t} gamma^{t'-t} r[t'] (eq. (8)).

#include <Eigen/Core>

namespace uabs::learn {

/// G[t] for every t, computed backwards in one pass: G[t] = r[t] + gamma G[t+1].
Eigen::VectorXd discountedReturns(const Eigen::VectorXd& rewards, double gamma);

}  // namespace uabs::learn
