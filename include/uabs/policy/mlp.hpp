#pragma once
/// \file mlp.hpp
/// A softmax multilayer-perceptron policy pi_theta(a|s) over an explicit flat parameter
/// vector theta, with exact first and second derivatives of log pi.
///
/// Network (L = hidden.size() + 1 affine layers, tanh between them):
///   h_0 = x,   a_k = W_k h_{k-1} + b_k,   h_k = tanh(a_k)  (k = 1..L-1),   z = a_L
///   pi(a|x) = softmax(z)_a,   l = log pi(a|x) = z_a - logsumexp(z)
/// logsumexp is evaluated as max(z) + log sum exp(z - max(z)), so no logit overflows.
///
/// Parameter layout of theta (numParameters() doubles), layer by layer k = 1..L:
///   [ W_1 (n_1 x n_0, column-major) | b_1 (n_1) | W_2 (n_2 x n_1) | b_2 | ... | W_L | b_L ]
/// with n_0 = inputDim(), n_k = hidden[k-1], n_L = numActions(). W_k(i, j) is therefore
/// theta[offset_k + i + j * n_k]; an Eigen::Map<const MatrixXd>(theta.data() + offset_k,
/// n_k, n_{k-1}) views it without copying.
///
/// Derivatives (all batched over the T rows x_t of a matrix X with Eigen products):
///   logProbGradient   grad F,  F(theta) = sum_t w_t l_t                 (backprop)
///   logProbHvp        H v,     H = Hessian of Phi(theta) = sum_t c_t phi_t(l_t)
///                     H v = sum_t [ alpha_t (Hess l_t) v + beta_t grad l_t (grad l_t . v) ]
///                     with alpha_t = c_t phi_t'(l_t), beta_t = c_t phi_t''(l_t); computed
///                     exactly by Pearlmutter's R-operator (forward-over-reverse): an
///                     R-forward pass for R{a_k}, R{h_k}, R{z}, then an R-backward pass.
///                     Since grad l_t . v = R{l_t}, the beta term is one extra backprop
///                     with weights beta_t R{l_t}, merged into the R-backward pass.
///
/// Why (CoMPS inner step): theta' = theta0 + eta sum_t rho_t(theta0) G_t grad l_t(theta0),
/// rho_t = pi_theta0(a_t|s_t) / pi_b,t, is eta times the gradient of
/// Phi = sum_t (G_t / pi_b,t) exp(l_t). Its Jacobian d theta'/d theta0 = I + eta H with
/// alpha_t = beta_t = G_t rho_t (phi = exp, phi' = phi'' = exp); when rho is clipped (a
/// constant weight) alpha_t = G_t clip(rho_t), beta_t = 0. The meta-gradient through the
/// inner step is (I + eta H) g = g + eta logProbHvp(..., v = g) (H is symmetric).

#include <Eigen/Core>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/core/rng.hpp"

namespace uabs::policy {

/// Architecture and initialisation of an MlpPolicy.
struct MlpConfig {
  std::vector<int> hidden{64, 64};  ///< hidden layer widths (empty = linear softmax)
  double output_init_scale = 0.01;  ///< multiplies the initial last-layer weights

  template <class V>
  void fields(V& v) {
    using namespace uabs::config;
    v("hidden", hidden, between(1, 1 << 16), "hidden layer widths (tanh); [] = linear softmax policy");
    v("output_init_scale", output_init_scale, nonNegative(),
      "scale of the initial output-layer weights (small = near-uniform initial policy)");
  }
};

/// Softmax MLP policy. Holds only the architecture: theta is passed to every call.
///
/// Not thread-safe: every call writes into mutable scratch buffers, so that
/// probabilities() and sample() never allocate, and batch calls, once a first call has
/// sized the buffers, allocate only the vector they return (nothing for the out-parameter
/// overloads). Use one instance per thread (copies are independent).
///
/// Preconditions, checked (std::invalid_argument): theta.size() == numParameters(),
/// inputs have inputDim() entries (columns of X), actions lie in [0, numActions()),
/// per-step weight vectors have X.rows() entries, v has numParameters() entries.
class MlpPolicy {
 public:
  /// input_dim >= 1, num_actions >= 1, every hidden width >= 1.
  MlpPolicy(int input_dim, int num_actions, MlpConfig config = {});

  int inputDim() const noexcept { return widths_.front(); }
  int numActions() const noexcept { return widths_.back(); }
  Eigen::Index numParameters() const noexcept { return num_parameters_; }
  const MlpConfig& config() const noexcept { return config_; }

  /// Layer widths n_0 = inputDim(), n_1.. (hidden), n_L = numActions().
  const std::vector<int>& widths() const noexcept { return widths_; }
  /// Offset in theta of W_k (k = 1..L); b_k starts at weightOffset(k) + n_k n_{k-1}.
  Eigen::Index weightOffset(int k) const;
  /// Offset in theta of b_k (k = 1..L).
  Eigen::Index biasOffset(int k) const;

  /// Glorot-uniform weights W_k(i,j) ~ U(-r, r), r = sqrt(6 / (n_{k-1} + n_k)); zero
  /// biases; the output layer's weights multiplied by output_init_scale.
  Eigen::VectorXd initialParameters(Rng& rng) const;

  /// pi(.|x) for one state into probs (numActions() entries). No heap allocation, as long
  /// as x and probs are contiguous (a strided x, e.g. a row of a column-major matrix,
  /// makes Eigen::Ref copy it into a temporary at the call site).
  void probabilities(const Eigen::VectorXd& theta, const Eigen::Ref<const Eigen::VectorXd>& x,
                     Eigen::Ref<Eigen::VectorXd> probs) const;

  /// Draws a ~ pi(.|x) by inverse CDF with one rng.uniform(); writes pi(a|x) to *prob_out
  /// when given. No heap allocation.
  int sample(const Eigen::VectorXd& theta, const Eigen::Ref<const Eigen::VectorXd>& x, Rng& rng,
             double* prob_out = nullptr) const;

  /// l_t = log pi(a_t | x_t) for the rows x_t of X (T x inputDim()).
  Eigen::VectorXd logProbabilities(const Eigen::VectorXd& theta, const Eigen::MatrixXd& X,
                                   const std::vector<int>& actions) const;

  /// grad_theta of F(theta) = sum_t w_t l_t.
  Eigen::VectorXd logProbGradient(const Eigen::VectorXd& theta, const Eigen::MatrixXd& X,
                                  const std::vector<int>& actions, const Eigen::VectorXd& w) const;
  /// The same into grad (resized to numParameters(); no allocation if already that size).
  /// grad must not be theta.
  void logProbGradient(const Eigen::VectorXd& theta, const Eigen::MatrixXd& X, const std::vector<int>& actions,
                       const Eigen::VectorXd& w, Eigen::VectorXd& grad) const;

  /// Exact H v, H = sum_t [ alpha_t Hess(l_t) + beta_t grad(l_t) grad(l_t)^T ] (see the file
  /// comment). When alpha_grad_out is given, also writes grad of sum_t alpha_t l_t (the
  /// same as logProbGradient(theta, X, actions, alpha)) from the same pass.
  Eigen::VectorXd logProbHvp(const Eigen::VectorXd& theta, const Eigen::MatrixXd& X,
                             const std::vector<int>& actions, const Eigen::VectorXd& alpha,
                             const Eigen::VectorXd& beta, const Eigen::VectorXd& v,
                             Eigen::VectorXd* alpha_grad_out = nullptr) const;
  /// The same into hv (resized to numParameters(); no allocation if already that size).
  /// hv and *alpha_grad_out must be distinct from each other and from theta and v.
  void logProbHvp(const Eigen::VectorXd& theta, const Eigen::MatrixXd& X, const std::vector<int>& actions,
                  const Eigen::VectorXd& alpha, const Eigen::VectorXd& beta, const Eigen::VectorXd& v,
                  Eigen::VectorXd& hv, Eigen::VectorXd* alpha_grad_out = nullptr) const;

 private:
  /// Batch buffers, reused across calls. Samples are columns: column j of an (n_k x C)
  /// buffer is row t0 + j of X. A batch is processed in chunks of C <= chunkCapacity()
  /// columns, so that Eigen's GEMM packing buffers (about n x C doubles) stay below its
  /// stack-allocation limit: no heap traffic in the hot path (see mlp.cpp).
  struct Workspace {
    std::vector<Eigen::MatrixXd> h;   ///< h[k-1] = h_k (hidden k = 1..L-1)
    std::vector<Eigen::MatrixXd> rh;  ///< rh[k-1] = R{h_k}
    std::vector<Eigen::MatrixXd> d;   ///< d[k-1] = dG/da_k, G = sum_t w_t l_t (k = 1..L)
    std::vector<Eigen::MatrixXd> q;   ///< q[k-1] = R{dG/da_k} + beta-term seed
    Eigen::MatrixXd z;                ///< logits a_L, A x C
    Eigen::MatrixXd p;                ///< softmax(z), A x C
    Eigen::MatrixXd rz;               ///< R{z}
    Eigen::VectorXd logp;             ///< l_t of the chunk
  };

  int numLayers() const noexcept { return static_cast<int>(widths_.size()) - 1; }
  void checkTheta(const Eigen::VectorXd& theta) const;
  void checkBatch(const Eigen::MatrixXd& X, const std::vector<int>& actions) const;
  void checkWeights(const Eigen::MatrixXd& X, const Eigen::VectorXd& w, const char* name) const;
  /// Largest chunk of columns processed at once.
  Eigen::Index chunkCapacity() const noexcept { return chunk_capacity_; }
  /// Sizes the workspace for chunks of up to `columns` columns (grows only).
  void reserve(Eigen::Index columns, bool second_order) const;
  /// Forward pass over rows [t0, t0 + n) of X into the first n columns of ws_.
  void forward(const Eigen::VectorXd& theta, const Eigen::MatrixXd& X, const std::vector<int>& actions,
               Eigen::Index t0, Eigen::Index n) const;
  /// Adds the backprop of the seed in ws_.d[L-1] (first n columns) to grad.
  void backward(const Eigen::VectorXd& theta, const Eigen::MatrixXd& X, Eigen::Index t0, Eigen::Index n,
                Eigen::VectorXd& grad) const;
  /// H v over rows [t0, t0 + n), after forward(): the R-forward pass (ws_.rh, ws_.rz), the
  /// seeds at z (ws_.d[L-1], ws_.q[L-1]), then the R-backward pass adding to hv and, when
  /// given, to *alpha_grad_out.
  void rForward(const Eigen::VectorXd& theta, const Eigen::MatrixXd& X, const Eigen::VectorXd& v, Eigen::Index t0,
                Eigen::Index n) const;
  void hvpSeeds(const std::vector<int>& actions, const Eigen::VectorXd& alpha, const Eigen::VectorXd& beta,
                Eigen::Index t0, Eigen::Index n) const;
  void rBackward(const Eigen::VectorXd& theta, const Eigen::MatrixXd& X, const Eigen::VectorXd& v, Eigen::Index t0,
                 Eigen::Index n, Eigen::VectorXd& hv, Eigen::VectorXd* alpha_grad_out) const;

  MlpConfig config_;
  std::vector<int> widths_;                 ///< n_0 .. n_L
  std::vector<Eigen::Index> offsets_;       ///< offsets_[k-1] = weightOffset(k)
  Eigen::Index num_parameters_ = 0;
  Eigen::Index chunk_capacity_ = 1;
  mutable std::vector<Eigen::VectorXd> scratch_;  ///< per-layer outputs of the single-state pass
  mutable Workspace ws_;
};

namespace detail {
/// tanh of n doubles in place, vectorised with Eigen's packet exp (Eigen 3.4 has no packet
/// tanh for double): |x| >= 0.1: (1 - e) / (1 + e) with e = exp(-2|x|), sign restored;
/// |x| < 0.1: the odd Taylor series to x^13. Relative error < 1e-15 (tested).
void tanhInPlace(double* data, Eigen::Index n) noexcept;
}  // namespace detail

}  // namespace uabs::policy
