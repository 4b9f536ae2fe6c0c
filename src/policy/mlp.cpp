#include "uabs/policy/mlp.hpp"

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

}  // namespace

// Batched intermediates. Samples are columns (column t = row x_t of X), so every layer is
// one product W_k H_{k-1} of an (n_k x n_{k-1}) by an (n_{k-1} x T) matrix.
struct MlpPolicy::Batch {
  std::vector<MatrixXd> h;  ///< h[k-1] = h_k = tanh(a_k), n_k x T, k = 1..L-1
  MatrixXd p;               ///< softmax(z), A x T
  VectorXd logp;            ///< l_t
};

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
  if (x.size() != inputDim()) invalid("x has " + std::to_string(x.size()) + " entries, expected " + std::to_string(inputDim()));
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
    if (k < L) out = out.array().tanh();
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

void MlpPolicy::forward(const VectorXd& theta, const MatrixXd& X, const std::vector<int>& actions, Batch& batch) const {
  const int L = numLayers();
  const Index T = X.rows();
  batch.h.resize(static_cast<std::size_t>(L - 1));
  MatrixXd z;
  for (int k = 1; k <= L; ++k) {
    const ConstMatMap W(theta.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    const ConstVecMap b(theta.data() + biasOffset(k), widths_[k]);
    MatrixXd& out = k < L ? batch.h[static_cast<std::size_t>(k - 1)] : z;
    if (k == 1)
      out.noalias() = W * X.transpose();
    else
      out.noalias() = W * batch.h[static_cast<std::size_t>(k - 2)];
    out.colwise() += b;
    if (k < L) out = out.array().tanh();
  }
  // Stable log-softmax per column: l = z_a - (m + log sum exp(z - m)), m = max z.
  const Eigen::RowVectorXd m = z.colwise().maxCoeff();
  batch.p = (z.rowwise() - m).array().exp();
  const Eigen::RowVectorXd s = batch.p.colwise().sum();
  batch.p.array().rowwise() /= s.array();
  batch.logp.resize(T);
  for (Index t = 0; t < T; ++t) batch.logp[t] = z(actions[static_cast<std::size_t>(t)], t) - m[t] - std::log(s[t]);
}

VectorXd MlpPolicy::logProbabilities(const VectorXd& theta, const MatrixXd& X, const std::vector<int>& actions) const {
  checkTheta(theta);
  checkBatch(X, actions);
  Batch batch;
  forward(theta, X, actions, batch);
  return batch.logp;
}

VectorXd MlpPolicy::logProbGradient(const VectorXd& theta, const MatrixXd& X, const std::vector<int>& actions,
                                    const VectorXd& w) const {
  checkTheta(theta);
  checkBatch(X, actions);
  checkWeights(X, w, "w");
  Batch batch;
  forward(theta, X, actions, batch);
  const int L = numLayers();
  const Index T = X.rows();

  // dF/dz_t = w_t (e_{a_t} - p_t): D = -(P diag w), then + w_t at (a_t, t).
  MatrixXd D = -(batch.p.array().rowwise() * w.transpose().array()).matrix();
  for (Index t = 0; t < T; ++t) D(actions[static_cast<std::size_t>(t)], t) += w[t];

  VectorXd grad(num_parameters_);
  for (int k = L; k >= 1; --k) {
    MatMap gW(grad.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    VecMap gb(grad.data() + biasOffset(k), widths_[k]);
    if (k == 1) {
      gW.noalias() = D * X;  // dF/dW_1 = D H_0^T, H_0 = X^T
    } else {
      const MatrixXd& hp = batch.h[static_cast<std::size_t>(k - 2)];
      gW.noalias() = D * hp.transpose();
    }
    gb.noalias() = D.rowwise().sum();
    if (k > 1) {
      // dF/da_{k-1} = (W_k^T D) .* (1 - h_{k-1}^2)
      const ConstMatMap W(theta.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
      const MatrixXd& hp = batch.h[static_cast<std::size_t>(k - 2)];
      MatrixXd next(widths_[k - 1], T);
      next.noalias() = W.transpose() * D;
      next.array() *= 1.0 - hp.array().square();
      D.swap(next);
    }
  }
  return grad;
}

VectorXd MlpPolicy::logProbHvp(const VectorXd& theta, const MatrixXd& X, const std::vector<int>& actions,
                               const VectorXd& alpha, const VectorXd& beta, const VectorXd& v,
                               VectorXd* alpha_grad_out) const {
  checkTheta(theta);
  checkBatch(X, actions);
  checkWeights(X, alpha, "alpha");
  checkWeights(X, beta, "beta");
  if (v.size() != num_parameters_)
    invalid("v has " + std::to_string(v.size()) + " entries, expected " + std::to_string(num_parameters_));
  Batch batch;
  forward(theta, X, actions, batch);
  const int L = numLayers();
  const Index T = X.rows();
  const auto hidden = [&](int k) -> const MatrixXd& { return batch.h[static_cast<std::size_t>(k - 1)]; };

  // R-forward pass, R{.} = d/dr (.)(theta + r v) at r = 0, with (V_k, c_k) the blocks of v:
  //   R{a_k} = W_k R{h_{k-1}} + V_k h_{k-1} + c_k,   R{h_0} = 0
  //   R{h_k} = (1 - h_k^2) .* R{a_k},                R{z} = R{a_L}
  std::vector<MatrixXd> Rh(static_cast<std::size_t>(L - 1));
  MatrixXd Rz;
  for (int k = 1; k <= L; ++k) {
    const ConstMatMap W(theta.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    const ConstMatMap V(v.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    const ConstVecMap c(v.data() + biasOffset(k), widths_[k]);
    MatrixXd& out = k < L ? Rh[static_cast<std::size_t>(k - 1)] : Rz;
    if (k == 1) {
      out.noalias() = V * X.transpose();
    } else {
      out.noalias() = V * hidden(k - 1);
      out.noalias() += W * Rh[static_cast<std::size_t>(k - 2)];
    }
    out.colwise() += c;
    if (k < L) out.array() *= 1.0 - hidden(k).array().square();
  }

  // Softmax layer. With s_t = p_t . R{z_t}:
  //   R{l_t} = R{z}_{a_t,t} - s_t = grad l_t . v,   R{p_t} = p_t .* (R{z_t} - s_t)
  const MatrixXd& P = batch.p;
  const Eigen::RowVectorXd s = (P.array() * Rz.array()).colwise().sum();
  VectorXd Rl(T);
  for (Index t = 0; t < T; ++t) Rl[t] = Rz(actions[static_cast<std::size_t>(t)], t) - s[t];
  // E - P, E the one-hot columns of the actions (dl_t/dz_t = e_{a_t} - p_t).
  MatrixXd EP = -P;
  for (Index t = 0; t < T; ++t) EP(actions[static_cast<std::size_t>(t)], t) += 1.0;

  // Backprop seeds at z. D = dG/dz for G = sum_t alpha_t l_t:   D = (E - P) diag(alpha).
  // Q = R{D} + (beta term) = -R{P} diag(alpha) + (E - P) diag(beta .* R{l}); the beta term
  // is the ordinary backprop of sum_t beta_t R{l_t} l_t (weights frozen), which is linear
  // in its seed, so it rides along in Q through the R-backward recursion below.
  MatrixXd D = (EP.array().rowwise() * alpha.transpose().array()).matrix();
  const Eigen::RowVectorXd gamma = (beta.array() * Rl.array()).transpose();
  MatrixXd Q = (EP.array().rowwise() * gamma.array()).matrix();
  Q.array() -= (P.array() * (Rz.rowwise() - s).array()).rowwise() * alpha.transpose().array();

  VectorXd hv(num_parameters_);
  if (alpha_grad_out != nullptr) alpha_grad_out->resize(num_parameters_);
  MatrixXd B, RB;
  for (int k = L; k >= 1; --k) {
    MatMap hW(hv.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    VecMap hb(hv.data() + biasOffset(k), widths_[k]);
    // dG/dW_k = D h_{k-1}^T  =>  R{dG/dW_k} = R{D} h_{k-1}^T + D R{h_{k-1}}^T; dG/db_k = D 1.
    if (k == 1) {
      hW.noalias() = Q * X;
    } else {
      hW.noalias() = Q * hidden(k - 1).transpose();
      hW.noalias() += D * Rh[static_cast<std::size_t>(k - 2)].transpose();
    }
    hb.noalias() = Q.rowwise().sum();
    if (alpha_grad_out != nullptr) {
      MatMap gW(alpha_grad_out->data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
      VecMap gb(alpha_grad_out->data() + biasOffset(k), widths_[k]);
      if (k == 1)
        gW.noalias() = D * X;
      else
        gW.noalias() = D * hidden(k - 1).transpose();
      gb.noalias() = D.rowwise().sum();
    }
    if (k == 1) break;
    // B = dG/dh_{k-1} = W_k^T D,       R{B} = W_k^T R{D} + V_k^T D
    // dG/da_{k-1} = B .* (1 - h^2),    R{.} = R{B} .* (1 - h^2) - 2 B .* h .* R{h}
    const ConstMatMap W(theta.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    const ConstMatMap V(v.data() + offsets_[k - 1], widths_[k], widths_[k - 1]);
    const MatrixXd& h = hidden(k - 1);
    const MatrixXd& rh = Rh[static_cast<std::size_t>(k - 2)];
    B.resize(widths_[k - 1], T);
    RB.resize(widths_[k - 1], T);
    B.noalias() = W.transpose() * D;
    RB.noalias() = W.transpose() * Q;
    RB.noalias() += V.transpose() * D;
    const auto dh = 1.0 - h.array().square();
    Q = RB.array() * dh - 2.0 * B.array() * h.array() * rh.array();
    D = B.array() * dh;
  }
  return hv;
}

}  // namespace uabs::policy
