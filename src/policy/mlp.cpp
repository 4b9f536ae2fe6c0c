#include "uabs/policy/mlp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace uabs::policy {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using ConstMatMap = Eigen::Map<const MatrixXd>;
using ConstVecMap = Eigen::Map<const VectorXd>;
using MatMap = Eigen::Map<MatrixXd>;
using VecMap = Eigen::Map<VectorXd>;

[[noreturn]] void invalid(const std::string& message) { throw std::invalid_argument("MlpPolicy: " + message); }

// Eigen's GEMM packs blocks of its operands into buffers of up to (depth x width) scalars
// and takes them from the stack only below EIGEN_STACK_ALLOCATION_LIMIT (128 KiB);
// above, every product mallocs and frees them, and glibc's heap trimming then turns each
// call into page faults (measured: ~40% of a T = 300 gradient). Chunks of C columns with
// C * max(n_k) doubles under this bound keep the packed batch-sized operands on the stack;
// the packed weight blocks (n_k x n_{k-1}) are too as long as n_k n_{k-1} <= 16384
// (e.g. 128 x 128), which covers the networks this project uses.
constexpr Index kPackBytes = 120 * 1024;

/// Makes m at least rows x cols (exact rows; grows the columns only).
void ensure(MatrixXd& m, Index rows, Index cols) {
  if (m.rows() != rows || m.cols() < cols) m.resize(rows, cols);
}

/// Columns [t0, t0 + n) of the batch split into balanced chunks of at most `capacity`.
template <class F>
void forChunks(Index T, Index capacity, F&& f) {
  const Index chunks = std::max<Index>(1, (T + capacity - 1) / capacity);
  const Index size = (T + chunks - 1) / chunks;
  for (Index t0 = 0; t0 < T; t0 += size) f(t0, std::min(size, T - t0));
}

}  // namespace

MlpPolicy::MlpPolicy(int input_dim, int num_actions, MlpConfig config) : config_(std::move(config)) {
  if (input_dim < 1) invalid("input_dim must be >= 1 (got " + std::to_string(input_dim) + ")");
  if (num_actions < 1) invalid("num_actions must be >= 1 (got " + std::to_string(num_actions) + ")");
  if (!(config_.output_init_scale >= 0.0) || !std::isfinite(config_.output_init_scale))
    invalid("output_init_scale must be finite and >= 0");
  widths_.push_back(input_dim);
  for (int n : config_.hidden) {
    if (n < 1) invalid("hidden widths must be >= 1 (got " + std::to_string(n) + ")");
    widths_.push_back(n);
  }
  widths_.push_back(num_actions);
  Index offset = 0;
  for (int k = 1; k <= numLayers(); ++k) {
    offsets_.push_back(offset);
    offset += static_cast<Index>(widths_[k]) * widths_[k - 1] + widths_[k];
  }
  num_parameters_ = offset;
  const Index widest = *std::max_element(widths_.begin(), widths_.end());
  chunk_capacity_ = std::max<Index>(8, kPackBytes / (static_cast<Index>(sizeof(double)) * widest));
  for (int k = 1; k <= numLayers(); ++k) scratch_.emplace_back(VectorXd::Zero(widths_[k]));
}

Index MlpPolicy::weightOffset(int k) const {
  if (k < 1 || k > numLayers()) invalid("layer index " + std::to_string(k) + " out of range");
  return offsets_[k - 1];
}

Index MlpPolicy::biasOffset(int k) const {
  return weightOffset(k) + static_cast<Index>(widths_[k]) * widths_[k - 1];
}

void MlpPolicy::checkTheta(const VectorXd& theta) const {
  if (theta.size() != num_parameters_)
    invalid("theta has " + std::to_string(theta.size()) + " entries, expected " + std::to_string(num_parameters_));
}

void MlpPolicy::checkBatch(const MatrixXd& X, const std::vector<int>& actions) const {
  if (X.cols() != inputDim())
    invalid("X has " + std::to_string(X.cols()) + " columns, expected inputDim() = " + std::to_string(inputDim()));
  if (static_cast<Index>(actions.size()) != X.rows())
    invalid(std::to_string(actions.size()) + " actions for " + std::to_string(X.rows()) + " rows of X");
  for (int a : actions)
    if (a < 0 || a >= numActions()) invalid("action " + std::to_string(a) + " out of range");
}

void MlpPolicy::checkWeights(const MatrixXd& X, const VectorXd& w, const char* name) const {
  if (w.size() != X.rows())
    invalid(std::string(name) + " has " + std::to_string(w.size()) + " entries for " + std::to_string(X.rows()) +
            " rows of X");
}

VectorXd MlpPolicy::initialParameters(Rng& rng) const {
  VectorXd theta = VectorXd::Zero(num_parameters_);
  for (int k = 1; k <= numLayers(); ++k) {
    const int fan_in = widths_[k - 1];
    const int fan_out = widths_[k];
    double r = std::sqrt(6.0 / (fan_in + fan_out));
    if (k == numLayers()) r *= config_.output_init_scale;
    const Index off = offsets_[k - 1];
    const Index count = static_cast<Index>(fan_in) * fan_out;
    for (Index i = 0; i < count; ++i) theta[off + i] = rng.uniform(-r, r);  // biases stay 0
  }
  return theta;
}

void MlpPolicy::probabilities(const VectorXd& theta, const Eigen::Ref<const VectorXd>& x,
                              Eigen::Ref<VectorXd> probs) const {
  checkTheta(theta);
  if (x.size() != inputDim())
    invalid("x has " + std::to_string(x.size()) + " entries, expected " + std::to_string(inputDim()));
  if (probs.size() != numActions())
    invalid("probs has " + std::to_string(probs.size()) + " entries, expected " + std::to_string(numActions()));
  const int L = numLayers();
  for (int k = 1; k <= L; ++k) {
    const ConstMatMap W(theta.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    const ConstVecMap b(theta.data() + biasOffset(k), widths_[k]);
    VectorXd& out = scratch_[k - 1];
    if (k == 1)
      out.noalias() = W * x;
    else
      out.noalias() = W * scratch_[k - 2];
    out += b;
    if (k < L) detail::tanhInPlace(out.data(), out.size());
  }
  const VectorXd& z = scratch_[L - 1];
  const double m = z.maxCoeff();
  probs = (z.array() - m).exp();
  probs /= probs.sum();
}

int MlpPolicy::sample(const VectorXd& theta, const Eigen::Ref<const VectorXd>& x, Rng& rng, double* prob_out) const {
  // The logit buffer of the last layer is overwritten with the probabilities.
  VectorXd& p = scratch_.back();
  probabilities(theta, x, p);
  const double u = rng.uniform();
  const int A = numActions();
  int a = A - 1;
  double cumulative = 0.0;
  for (int i = 0; i < A; ++i) {
    cumulative += p[i];
    if (u < cumulative) {
      a = i;
      break;
    }
  }
  // Rounding may leave u >= the total; fall back to the last action with mass.
  while (a > 0 && p[a] <= 0.0) --a;
  if (prob_out != nullptr) *prob_out = p[a];
  return a;
}

void MlpPolicy::reserve(Index columns, bool second_order) const {
  const int L = numLayers();
  const auto n = static_cast<std::size_t>(L);
  ws_.h.resize(n - 1);
  ws_.d.resize(n);
  for (int k = 1; k <= L; ++k) {
    if (k < L) ensure(ws_.h[static_cast<std::size_t>(k - 1)], widths_[k], columns);
    ensure(ws_.d[static_cast<std::size_t>(k - 1)], widths_[k], columns);
  }
  ensure(ws_.z, numActions(), columns);
  ensure(ws_.p, numActions(), columns);
  if (ws_.logp.size() < columns) ws_.logp.resize(columns);
  if (!second_order) return;
  ws_.rh.resize(n - 1);
  ws_.q.resize(n);
  for (int k = 1; k <= L; ++k) {
    if (k < L) ensure(ws_.rh[static_cast<std::size_t>(k - 1)], widths_[k], columns);
    ensure(ws_.q[static_cast<std::size_t>(k - 1)], widths_[k], columns);
  }
  ensure(ws_.rz, numActions(), columns);
}

void MlpPolicy::forward(const VectorXd& theta, const MatrixXd& X, const std::vector<int>& actions, Index t0,
                        Index n) const {
  const int L = numLayers();
  for (int k = 1; k <= L; ++k) {
    const ConstMatMap W(theta.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    const ConstVecMap b(theta.data() + biasOffset(k), widths_[k]);
    auto out = (k < L ? ws_.h[static_cast<std::size_t>(k - 1)] : ws_.z).leftCols(n);
    if (k == 1)
      out.noalias() = W * X.middleRows(t0, n).transpose();  // a_1 = W_1 X^T + b_1 1^T
    else
      out.noalias() = W * ws_.h[static_cast<std::size_t>(k - 2)].leftCols(n);
    out.colwise() += b;
    if (k < L) detail::tanhInPlace(out.data(), out.size());  // leftCols of a column-major matrix: contiguous
  }
  // Stable log-softmax per column: l = z_a - (m + log sum exp(z - m)), m = max z.
  for (Index j = 0; j < n; ++j) {
    const auto z = ws_.z.col(j);
    auto p = ws_.p.col(j);
    const double m = z.maxCoeff();
    p = (z.array() - m).exp();
    const double sum = p.sum();
    p /= sum;
    ws_.logp[j] = z(actions[static_cast<std::size_t>(t0 + j)]) - m - std::log(sum);
  }
}

void MlpPolicy::backward(const VectorXd& theta, const MatrixXd& X, Index t0, Index n, VectorXd& grad) const {
  // With D_k = dG/da_k (n_k x n):  dG/dW_k = D_k h_{k-1}^T,  dG/db_k = D_k 1,
  //                                 D_{k-1} = (W_k^T D_k) .* (1 - h_{k-1}^2).
  for (int k = numLayers(); k >= 1; --k) {
    const auto D = ws_.d[static_cast<std::size_t>(k - 1)].leftCols(n);
    MatMap gW(grad.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    VecMap gb(grad.data() + biasOffset(k), widths_[k]);
    if (k == 1)
      gW.noalias() += D * X.middleRows(t0, n);  // h_0 = X^T
    else
      gW.noalias() += D * ws_.h[static_cast<std::size_t>(k - 2)].leftCols(n).transpose();
    gb += D.rowwise().sum();
    if (k == 1) break;
    const ConstMatMap W(theta.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    const auto h = ws_.h[static_cast<std::size_t>(k - 2)].leftCols(n);
    auto Dp = ws_.d[static_cast<std::size_t>(k - 2)].leftCols(n);
    Dp.noalias() = W.transpose() * D;
    Dp.array() *= 1.0 - h.array().square();
  }
}

VectorXd MlpPolicy::logProbabilities(const VectorXd& theta, const MatrixXd& X, const std::vector<int>& actions) const {
  checkTheta(theta);
  checkBatch(X, actions);
  VectorXd logp(X.rows());
  reserve(std::min(X.rows(), chunkCapacity()), false);
  forChunks(X.rows(), chunkCapacity(), [&](Index t0, Index n) {
    forward(theta, X, actions, t0, n);
    logp.segment(t0, n) = ws_.logp.head(n);
  });
  return logp;
}

VectorXd MlpPolicy::logProbGradient(const VectorXd& theta, const MatrixXd& X, const std::vector<int>& actions,
                                    const VectorXd& w) const {
  VectorXd grad;
  logProbGradient(theta, X, actions, w, grad);
  return grad;
}

void MlpPolicy::logProbGradient(const VectorXd& theta, const MatrixXd& X, const std::vector<int>& actions,
                                const VectorXd& w, VectorXd& grad) const {
  checkTheta(theta);
  checkBatch(X, actions);
  checkWeights(X, w, "w");
  if (&grad == &theta) invalid("grad must not be theta");
  grad.setZero(num_parameters_);
  reserve(std::min(X.rows(), chunkCapacity()), false);
  forChunks(X.rows(), chunkCapacity(), [&](Index t0, Index n) {
    forward(theta, X, actions, t0, n);
    // dG/dz_t = w_t (e_{a_t} - p_t).
    auto D = ws_.d.back().leftCols(n);
    for (Index j = 0; j < n; ++j) {
      D.col(j) = -w[t0 + j] * ws_.p.col(j);
      D(actions[static_cast<std::size_t>(t0 + j)], j) += w[t0 + j];
    }
    backward(theta, X, t0, n, grad);
  });
}

VectorXd MlpPolicy::logProbHvp(const VectorXd& theta, const MatrixXd& X, const std::vector<int>& actions,
                               const VectorXd& alpha, const VectorXd& beta, const VectorXd& v,
                               VectorXd* alpha_grad_out) const {
  VectorXd hv;
  logProbHvp(theta, X, actions, alpha, beta, v, hv, alpha_grad_out);
  return hv;
}

void MlpPolicy::logProbHvp(const VectorXd& theta, const MatrixXd& X, const std::vector<int>& actions,
                           const VectorXd& alpha, const VectorXd& beta, const VectorXd& v, VectorXd& hv,
                           VectorXd* alpha_grad_out) const {
  checkTheta(theta);
  checkBatch(X, actions);
  checkWeights(X, alpha, "alpha");
  checkWeights(X, beta, "beta");
  if (v.size() != num_parameters_)
    invalid("v has " + std::to_string(v.size()) + " entries, expected " + std::to_string(num_parameters_));
  if (&hv == &theta || &hv == &v || alpha_grad_out == &hv || alpha_grad_out == &theta || alpha_grad_out == &v)
    invalid("hv and alpha_grad_out must be distinct from each other and from theta and v");
  hv.setZero(num_parameters_);
  if (alpha_grad_out != nullptr) alpha_grad_out->setZero(num_parameters_);
  reserve(std::min(X.rows(), chunkCapacity()), true);

  forChunks(X.rows(), chunkCapacity(), [&](Index t0, Index n) {
    forward(theta, X, actions, t0, n);
    rForward(theta, X, v, t0, n);
    hvpSeeds(actions, alpha, beta, t0, n);
    rBackward(theta, X, v, t0, n, hv, alpha_grad_out);
  });
}

void MlpPolicy::rForward(const VectorXd& theta, const MatrixXd& X, const VectorXd& v, Index t0, Index n) const {
  const int L = numLayers();
  const auto hidden = [&](int k) { return ws_.h[static_cast<std::size_t>(k - 1)].leftCols(n); };
  const auto Rhidden = [&](int k) { return ws_.rh[static_cast<std::size_t>(k - 1)].leftCols(n); };

  // R-forward pass, R{.} = d/dr (.)(theta + r v) at r = 0, with (V_k, c_k) the blocks of v:
  //   R{a_k} = W_k R{h_{k-1}} + V_k h_{k-1} + c_k,   R{h_0} = 0
  //   R{h_k} = (1 - h_k^2) .* R{a_k},                R{z} = R{a_L}
  for (int k = 1; k <= L; ++k) {
    const ConstMatMap W(theta.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    const ConstMatMap V(v.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    const ConstVecMap c(v.data() + biasOffset(k), widths_[k]);
    auto out = k < L ? Rhidden(k) : ws_.rz.leftCols(n);
    if (k == 1) {
      out.noalias() = V * X.middleRows(t0, n).transpose();
    } else {
      out.noalias() = V * hidden(k - 1);
      out.noalias() += W * Rhidden(k - 1);
    }
    out.colwise() += c;
    if (k < L) out.array() *= 1.0 - hidden(k).array().square();
  }
}

void MlpPolicy::hvpSeeds(const std::vector<int>& actions, const VectorXd& alpha, const VectorXd& beta, Index t0,
                         Index n) const {
  // Softmax layer, s_t = p_t . R{z_t}:
  //   R{l_t} = R{z}_{a_t,t} - s_t = grad l_t . v,   R{p_t} = p_t .* (R{z_t} - s_t).
  // Seeds at z, for G = sum_t alpha_t l_t and gamma_t = beta_t R{l_t}:
  //   D = dG/dz = (E - P) diag(alpha)            (E: one-hot columns of the actions)
  //   Q = R{D} + (E - P) diag(gamma) = -P .* [gamma + alpha (R{z} - s)] + E diag(gamma)
  // The gamma term is the ordinary backprop of sum_t beta_t R{l_t} l_t (weights frozen),
  // i.e. the beta_t grad l_t (grad l_t . v) part of H v; backprop is linear in its seed,
  // so it rides along in Q through the R-backward recursion.
  auto D = ws_.d.back().leftCols(n);
  auto Q = ws_.q.back().leftCols(n);
  for (Index j = 0; j < n; ++j) {
    const Index t = t0 + j;
    const Index a = actions[static_cast<std::size_t>(t)];
    const auto p = ws_.p.col(j);
    const auto rz = ws_.rz.col(j);
    const double s = p.dot(rz);
    const double gamma = beta[t] * (rz(a) - s);
    D.col(j) = -alpha[t] * p;
    D(a, j) += alpha[t];
    Q.col(j) = -p.array() * (gamma + alpha[t] * (rz.array() - s));
    Q(a, j) += gamma;
  }
}

void MlpPolicy::rBackward(const VectorXd& theta, const MatrixXd& X, const VectorXd& v, Index t0, Index n,
                          VectorXd& hv, VectorXd* alpha_grad_out) const {
  const int L = numLayers();
  const auto hidden = [&](int k) { return ws_.h[static_cast<std::size_t>(k - 1)].leftCols(n); };
  const auto Rhidden = [&](int k) { return ws_.rh[static_cast<std::size_t>(k - 1)].leftCols(n); };

  // R-backward pass. dG/dW_k = D_k h_{k-1}^T, dG/db_k = D_k 1, D_{k-1} = B .* (1 - h^2)
  // with B = W_k^T D_k; applying R{.}:
  //   R{dG/dW_k} = Q_k h_{k-1}^T + D_k R{h_{k-1}}^T,   R{dG/db_k} = Q_k 1
  //   Q_{k-1} = (W_k^T Q_k + V_k^T D_k) .* (1 - h^2) - 2 B .* h .* R{h}
  for (int k = L; k >= 1; --k) {
    const auto Dk = ws_.d[static_cast<std::size_t>(k - 1)].leftCols(n);
    const auto Qk = ws_.q[static_cast<std::size_t>(k - 1)].leftCols(n);
    MatMap hW(hv.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    VecMap hb(hv.data() + biasOffset(k), widths_[k]);
    if (k == 1) {
      hW.noalias() += Qk * X.middleRows(t0, n);
    } else {
      hW.noalias() += Qk * hidden(k - 1).transpose();
      hW.noalias() += Dk * Rhidden(k - 1).transpose();
    }
    hb += Qk.rowwise().sum();
    if (alpha_grad_out != nullptr) {
      MatMap gW(alpha_grad_out->data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
      VecMap gb(alpha_grad_out->data() + biasOffset(k), widths_[k]);
      if (k == 1)
        gW.noalias() += Dk * X.middleRows(t0, n);
      else
        gW.noalias() += Dk * hidden(k - 1).transpose();
      gb += Dk.rowwise().sum();
    }
    if (k == 1) break;
    const ConstMatMap W(theta.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    const ConstMatMap V(v.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    const auto h = hidden(k - 1);
    const auto rh = Rhidden(k - 1);
    auto Dp = ws_.d[static_cast<std::size_t>(k - 2)].leftCols(n);
    auto Qp = ws_.q[static_cast<std::size_t>(k - 2)].leftCols(n);
    Dp.noalias() = W.transpose() * Dk;  // B, scaled below
    Qp.noalias() = W.transpose() * Qk;
    Qp.noalias() += V.transpose() * Dk;
    Qp.array() = Qp.array() * (1.0 - h.array().square()) - 2.0 * Dp.array() * h.array() * rh.array();
    Dp.array() *= 1.0 - h.array().square();
  }
}

namespace detail {

void tanhInPlace(double* data, Index n) noexcept {
  namespace ei = Eigen::internal;
  using Packet = ei::packet_traits<double>::type;
  constexpr Index kSize = ei::packet_traits<double>::size;
  // Odd Taylor series of tanh to x^13; at |x| < 0.1 the first omitted term
  // (929569 x^15 / 638512875) is < 2e-17 relative. Above, (1 - e) / (1 + e) loses
  // ~ eps e / (1 - e) to the rounding of e, < 6e-16 at |x| = 0.1.
  constexpr double c3 = -1.0 / 3.0, c5 = 2.0 / 15.0, c7 = -17.0 / 315.0, c9 = 62.0 / 2835.0,
                   c11 = -1382.0 / 155925.0, c13 = 21844.0 / 6081075.0;
  constexpr double kSmall = 0.1;
  Index i = 0;
  if constexpr (kSize > 1) {
    const Packet one = ei::pset1<Packet>(1.0);
    const Packet minus_two = ei::pset1<Packet>(-2.0);
    const Packet small = ei::pset1<Packet>(kSmall);
    const Packet sign_mask = ei::pset1<Packet>(-0.0);
    for (; i + kSize <= n; i += kSize) {
      const Packet x = ei::ploadu<Packet>(data + i);
      const Packet ax = ei::pabs(x);
      const Packet e = ei::pexp(ei::pmul(minus_two, ax));
      const Packet big = ei::pdiv(ei::psub(one, e), ei::padd(one, e));
      const Packet x2 = ei::pmul(ax, ax);
      Packet poly = ei::pset1<Packet>(c13);
      poly = ei::padd(ei::pmul(poly, x2), ei::pset1<Packet>(c11));
      poly = ei::padd(ei::pmul(poly, x2), ei::pset1<Packet>(c9));
      poly = ei::padd(ei::pmul(poly, x2), ei::pset1<Packet>(c7));
      poly = ei::padd(ei::pmul(poly, x2), ei::pset1<Packet>(c5));
      poly = ei::padd(ei::pmul(poly, x2), ei::pset1<Packet>(c3));
      poly = ei::padd(ei::pmul(poly, x2), one);
      const Packet taylor = ei::pmul(poly, ax);
      const Packet t = ei::pselect(ei::pcmp_lt(ax, small), taylor, big);
      ei::pstoreu(data + i, ei::por(t, ei::pand(x, sign_mask)));  // tanh is odd: copy the sign of x
    }
  }
  for (; i < n; ++i) data[i] = std::tanh(data[i]);
}

}  // namespace detail

}  // namespace uabs::policy
