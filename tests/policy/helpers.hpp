#pragma once
// Shared by the policy tests: random batches, and an independent reference forward pass
// (the documented parameter layout read index by index, plain loops, no Eigen products).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "uabs/core/rng.hpp"

namespace uabs::policy::testing {

/// T x d matrix of N(0, scale^2) entries.
inline Eigen::MatrixXd randomInputs(Rng& rng, Eigen::Index T, Eigen::Index d, double scale = 1.0) {
  Eigen::MatrixXd X(T, d);
  for (Eigen::Index j = 0; j < d; ++j)
    for (Eigen::Index t = 0; t < T; ++t) X(t, j) = scale * rng.normal();
  return X;
}

/// n entries of N(0, scale^2).
inline Eigen::VectorXd randomVector(Rng& rng, Eigen::Index n, double scale = 1.0) {
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = scale * rng.normal();
  return v;
}

/// T actions uniform in [0, A).
inline std::vector<int> randomActions(Rng& rng, Eigen::Index T, int A) {
  std::vector<int> a(static_cast<std::size_t>(T));
  for (auto& x : a) x = static_cast<int>(rng.uniformInt(static_cast<std::uint64_t>(A)));
  return a;
}

/// log pi(.|x) for every action, widths = {n_0, hidden..., n_L}.
inline std::vector<double> naiveLogProbs(const std::vector<int>& widths, const double* theta, const double* x) {
  std::vector<double> h(x, x + widths[0]);
  std::size_t off = 0;
  const std::size_t L = widths.size() - 1;
  for (std::size_t k = 1; k <= L; ++k) {
    const int n_out = widths[k];
    const int n_in = widths[k - 1];
    std::vector<double> a(static_cast<std::size_t>(n_out), 0.0);
    for (int i = 0; i < n_out; ++i) {
      double sum = 0.0;
      for (int j = 0; j < n_in; ++j)
        sum += theta[off + static_cast<std::size_t>(i + j * n_out)] * h[static_cast<std::size_t>(j)];
      sum += theta[off + static_cast<std::size_t>(n_out * n_in + i)];
      a[static_cast<std::size_t>(i)] = k < L ? std::tanh(sum) : sum;
    }
    off += static_cast<std::size_t>(n_out * n_in + n_out);
    h = std::move(a);
  }
  const double m = *std::max_element(h.begin(), h.end());
  double s = 0.0;
  for (double z : h) s += std::exp(z - m);
  const double lse = m + std::log(s);
  for (double& z : h) z -= lse;
  return h;
}

}  // namespace uabs::policy::testing
