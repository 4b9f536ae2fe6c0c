// probabilities() and sample() must not touch the heap: the environment loop calls them
// once per step per UABS. Warm batch calls must not either, beyond their result (Eigen's
// GEMM packing buffers would otherwise go to the heap and cost page faults per call).
// Counts calls to malloc (which operator new and Eigen's allocator both end in) by
// interposing glibc's malloc in this test binary.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <vector>

#include "policy/helpers.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/policy/mlp.hpp"

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define UABS_COUNT_MALLOC 1
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_mallocs{0};
}  // namespace
extern "C" void* __libc_malloc(std::size_t size) noexcept;
extern "C" void* malloc(std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace uabs::policy {
namespace {

#ifdef UABS_COUNT_MALLOC
class MallocCounter {
 public:
  MallocCounter() {
    g_mallocs = 0;
    g_counting = true;
  }
  ~MallocCounter() { g_counting = false; }
  long count() const { return g_mallocs.load(); }
};

void* volatile g_sink = nullptr;

TEST(PolicyMlpAlloc, CounterSeesEigenAllocations) {
  // The probe itself: an Eigen vector and a new[] must both be counted.
  MallocCounter counter;
  Eigen::VectorXd v(1000);
  v.setOnes();
  g_sink = v.data();
  EXPECT_GE(counter.count(), 1);
  const long before = counter.count();
  int* p = new int[100];
  g_sink = p;
  delete[] p;
  EXPECT_GT(counter.count(), before);
}

TEST(PolicyMlpAlloc, SingleStatePassesDoNotAllocate) {
  for (const std::vector<int>& hidden : {std::vector<int>{}, std::vector<int>{64, 64}}) {
    const MlpPolicy pi(66, 9, MlpConfig{hidden, 0.5});
    Rng rng(41);
    const Eigen::VectorXd theta = pi.initialParameters(rng);
    // States as contiguous columns: a strided row would make Eigen::Ref copy it (in the caller).
    const Eigen::MatrixXd X = testing::randomInputs(rng, 66, 10);
    Eigen::VectorXd probs(9);
    Eigen::MatrixXd P(9, 10);
    double sum = 0.0;
    {
      MallocCounter counter;
      for (Eigen::Index t = 0; t < X.cols(); ++t) {
        pi.probabilities(theta, X.col(t), probs);
        sum += probs[0];
        double prob = 0.0;
        sum += pi.sample(theta, X.col(t), rng, &prob) + prob;
        pi.probabilities(theta, X.col(t), P.col(t));
      }
      EXPECT_EQ(counter.count(), 0) << "hidden layers: " << hidden.size();
    }
    EXPECT_TRUE(std::isfinite(sum));
  }
}

TEST(PolicyMlpAlloc, WarmBatchCallsAllocateNothingButTheirResult) {
  const MlpPolicy pi(66, 9, MlpConfig{{64, 64}, 0.01});
  Rng rng(42);
  const Eigen::VectorXd theta = pi.initialParameters(rng);
  const Eigen::Index T = 300;  // two chunks
  const Eigen::MatrixXd X = testing::randomInputs(rng, T, 66);
  const std::vector<int> actions = testing::randomActions(rng, T, 9);
  const Eigen::VectorXd alpha = testing::randomVector(rng, T);
  const Eigen::VectorXd v = testing::randomVector(rng, pi.numParameters());
  Eigen::VectorXd grad, hv, g_alpha;
  pi.logProbGradient(theta, X, actions, alpha, grad);  // warm-up: sizes the workspace
  pi.logProbHvp(theta, X, actions, alpha, alpha, v, hv, &g_alpha);
  MallocCounter counter;
  pi.logProbGradient(theta, X, actions, alpha, grad);
  pi.logProbHvp(theta, X, actions, alpha, alpha, v, hv, &g_alpha);
  EXPECT_EQ(counter.count(), 0);
  const Eigen::VectorXd l = pi.logProbabilities(theta, X, actions);
  EXPECT_EQ(counter.count(), 1);  // the returned vector
  g_sink = const_cast<double*>(l.data());
}
#else
TEST(PolicyMlpAlloc, SingleStatePassesDoNotAllocate) { GTEST_SKIP() << "malloc counting needs glibc"; }
#endif

}  // namespace
}  // namespace uabs::policy
