#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "uabs/core/rng.hpp"

namespace {

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  uabs::Rng a(42), b(42), c(43);
  bool differs = false;
  for (int k = 0; k < 100; ++k) {
    const auto x = a();
    EXPECT_EQ(x, b());
    differs = differs || x != c();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, UniformMomentsAndIntegerRange) {
  uabs::Rng r(7);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  std::vector<int> counts(6, 0);
  for (int k = 0; k < n; ++k) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
    const auto i = r.uniformInt(6);
    ASSERT_LT(i, 6u);
    ++counts[i];
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 12.0, 0.002);
  for (int c : counts) EXPECT_NEAR(c / static_cast<double>(n), 1.0 / 6.0, 0.005);
}

TEST(Rng, NormalMoments) {
  uabs::Rng r(9);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < n; ++k) {
    const double z = r.normal(3.0, 2.0);
    sum += z;
    sum2 += z * z;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 3.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 2.0, 0.02);
}

TEST(Rng, DerivedSeedsDiffer) {
  EXPECT_NE(uabs::deriveSeed(1, 0), uabs::deriveSeed(1, 1));
  EXPECT_NE(uabs::deriveSeed(1, 0), uabs::deriveSeed(2, 0));
  EXPECT_EQ(uabs::deriveSeed(5, 3), uabs::deriveSeed(5, 3));
}

}  // namespace
