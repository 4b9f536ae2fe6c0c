// MlpPolicy micro-benchmarks at the shapes the learner uses: input 66, hidden {64, 64},
// 9 actions; batches of T = 300 steps (one episode).

#include <benchmark/benchmark.h>

#include <vector>

#include "uabs/core/rng.hpp"
#include "uabs/policy/mlp.hpp"

namespace {

using uabs::Rng;
using uabs::policy::MlpConfig;
using uabs::policy::MlpPolicy;

constexpr int kInput = 66;
constexpr int kActions = 9;

struct Setup {
  MlpPolicy pi{kInput, kActions, MlpConfig{{64, 64}, 0.01}};
  Eigen::VectorXd theta;
  Eigen::MatrixXd X;
  std::vector<int> actions;
  Eigen::VectorXd alpha, beta, v;

  explicit Setup(Eigen::Index T) {
    Rng rng(7);
    theta = pi.initialParameters(rng);
    X.resize(T, kInput);
    for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = rng.normal();
    actions.resize(static_cast<std::size_t>(T));
    for (auto& a : actions) a = static_cast<int>(rng.uniformInt(std::uint64_t{kActions}));
    alpha.resize(T);
    beta.resize(T);
    for (Eigen::Index t = 0; t < T; ++t) {
      alpha[t] = rng.normal();
      beta[t] = rng.normal();
    }
    v.resize(pi.numParameters());
    for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = rng.normal();
  }
};

void BM_Probabilities(benchmark::State& state) {
  Setup s(1);
  const Eigen::VectorXd x = s.X.row(0).transpose();
  Eigen::VectorXd probs(kActions);
  for (auto _ : state) {
    s.pi.probabilities(s.theta, x, probs);
    benchmark::DoNotOptimize(probs.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Probabilities);

void BM_Sample(benchmark::State& state) {
  Setup s(1);
  const Eigen::VectorXd x = s.X.row(0).transpose();
  Rng rng(8);
  for (auto _ : state) benchmark::DoNotOptimize(s.pi.sample(s.theta, x, rng));
}
BENCHMARK(BM_Sample);

void BM_LogProbabilities(benchmark::State& state) {
  Setup s(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(s.pi.logProbabilities(s.theta, s.X, s.actions));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_LogProbabilities)->Arg(300)->Unit(benchmark::kMicrosecond);

void BM_LogProbGradient(benchmark::State& state) {
  Setup s(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(s.pi.logProbGradient(s.theta, s.X, s.actions, s.alpha));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_LogProbGradient)->Arg(60)->Arg(300)->Unit(benchmark::kMicrosecond);

void BM_LogProbHvp(benchmark::State& state) {
  Setup s(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(s.pi.logProbHvp(s.theta, s.X, s.actions, s.alpha, s.beta, s.v));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_LogProbHvp)->Arg(60)->Arg(300)->Unit(benchmark::kMicrosecond);

// HVP plus the gradient of sum_t alpha_t l_t from the same pass (the CoMPS inner step).
void BM_LogProbHvpWithGradient(benchmark::State& state) {
  Setup s(state.range(0));
  Eigen::VectorXd g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.pi.logProbHvp(s.theta, s.X, s.actions, s.alpha, s.beta, s.v, &g));
    benchmark::DoNotOptimize(g.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_LogProbHvpWithGradient)->Arg(300)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
