// The dist layer: the rank-order reduction, the hash, the serial group (one rank and K
// virtual ranks in threads) and how a process learns that a launcher started it.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "uabs/core/error.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/dist/group.hpp"
#include "uabs/dist/reduce.hpp"

namespace uabs::dist {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

bool sameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

/// Rank r's vector of round w: values over 30 orders of magnitude, both signs, so that
/// sums in another order differ in their last bits.
Eigen::VectorXd rankVector(int r, int w, int n) {
  Rng rng(deriveSeed(static_cast<std::uint64_t>(r), static_cast<std::uint64_t>(w)));
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = (rng.uniform() < 0.5 ? -1.0 : 1.0) * std::pow(10.0, 30.0 * rng.uniform() - 15.0);
  return v;
}

TEST(DistReduce, SumsInRankOrderLeftToRight) {
  // 1e16 + 1 rounds back to 1e16 (the spacing of doubles there is 2), so
  // ((1e16 + 1) + -1e16) = 0 while ((1e16 + -1e16) + 1) = 1: the order shows in the bits.
  const std::vector<Eigen::VectorXd> ranks{vec({1e16, 3.0}), vec({1.0, 4.0}), vec({-1e16, 5.0})};
  const Eigen::VectorXd sum = sumInRankOrder(ranks);
  EXPECT_EQ(sum[0], 0.0);
  EXPECT_EQ(sum[1], 12.0);
  const std::vector<Eigen::VectorXd> other{ranks[0], ranks[2], ranks[1]};
  EXPECT_EQ(sumInRankOrder(other)[0], 1.0);
  EXPECT_FALSE(sameBits(sum, sumInRankOrder(other)));
  const Eigen::VectorXd mean = averageInRankOrder(ranks);
  EXPECT_EQ(mean[0], 0.0);
  EXPECT_EQ(mean[1], 4.0);
}

TEST(DistReduce, AverageOfOneRankIsTheVectorItself) {
  const Eigen::VectorXd v = vec({0.1, -0.0, 1e-310, -7.25, 1e300});
  EXPECT_TRUE(sameBits(averageInRankOrder({v}), v));
  EXPECT_TRUE(sameBits(sumInRankOrder({v}), v));
  EXPECT_TRUE(std::signbit(averageInRankOrder({v})[1]));
}

TEST(DistReduce, AverageIsTheOrderedSumOverK) {
  const std::vector<Eigen::VectorXd> ranks{vec({1.0, 2.0}), vec({2.0, 4.0}), vec({3.0, 9.0})};
  EXPECT_TRUE(sameBits(averageInRankOrder(ranks), vec({2.0, 5.0})));
  std::vector<Eigen::VectorXd> many;
  for (int r = 0; r < 5; ++r) many.push_back(rankVector(r, 0, 64));
  Eigen::VectorXd expected = many[0];
  for (int r = 1; r < 5; ++r)
    for (int i = 0; i < 64; ++i) expected[i] = expected[i] + many[static_cast<std::size_t>(r)][i];
  for (int i = 0; i < 64; ++i) expected[i] = expected[i] / 5.0;
  EXPECT_TRUE(sameBits(averageInRankOrder(many), expected));
}

TEST(DistReduce, BadInputsNameTheirSource) {
  EXPECT_THROW(sumInRankOrder({}), Error);
  try {
    sumInRankOrder({vec({1.0, 2.0}), vec({1.0, 2.0}), vec({1.0})});
    FAIL() << "a shorter vector was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("dist::sumInRankOrder: rank 2 gave a vector of 1 doubles, rank 0 one of 2"),
              std::string::npos)
        << e.what();
  }
}

TEST(DistHash, IsFnv1aOverTheDoublesBytes) {
  EXPECT_EQ(parameterHash(Eigen::VectorXd()), 0xcbf29ce484222325ULL);  // FNV-1a 64's offset basis
  EXPECT_EQ(parameterHash(vec({0.0})), 0xa8c7f832281a39c5ULL);          // eight zero bytes (Python)
  EXPECT_EQ(parameterHash(vec({-0.0})), 0xa8c7783228196045ULL);         // only the sign bit differs
  EXPECT_EQ(parameterHash(vec({1.0, 2.0})), 0x2f121cea1c5c97f8ULL);
  EXPECT_EQ(hashText(0xffULL), "00000000000000ff");
  EXPECT_EQ(hashText(0xa8c7f832281a39c5ULL), "a8c7f832281a39c5");
}

TEST(DistSerialGroup, OneRankGathersItsOwnVector) {
  SerialGroup group;
  EXPECT_EQ(group.rank(), 0);
  EXPECT_EQ(group.size(), 1);
  const auto all = group.allGather(vec({1.5, 2.5}));
  ASSERT_EQ(all.size(), 1u);
  EXPECT_TRUE(sameBits(all[0], vec({1.5, 2.5})));
  group.barrier();
  EXPECT_EQ(group.bytesSent(), 0u);
  EXPECT_EQ(group.describe(), "serial");
}

TEST(DistSerialGroup, VirtualRanksGatherInRankOrderAndReduceAsTheInputs) {
  constexpr int kRanks = 3, kRounds = 20, kLength = 33;
  auto ranks = SerialGroup::virtualRanks(kRanks);
  std::vector<std::vector<Eigen::VectorXd>> means(kRanks);
  std::vector<int> wrong(kRanks, 0);
  std::vector<std::thread> threads;
  for (int r = 0; r < kRanks; ++r)
    threads.emplace_back([&, r] {
      Group& g = *ranks[static_cast<std::size_t>(r)];
      for (int w = 0; w < kRounds; ++w) {
        const auto all = g.allGather(rankVector(r, w, kLength));
        for (int q = 0; q < kRanks; ++q) wrong[r] += !sameBits(all[static_cast<std::size_t>(q)], rankVector(q, w, kLength));
        means[static_cast<std::size_t>(r)].push_back(averageInRankOrder(all));
        if (w % 5 == 0) g.barrier();
      }
    });
  for (auto& t : threads) t.join();
  for (int r = 0; r < kRanks; ++r) {
    EXPECT_EQ(wrong[static_cast<std::size_t>(r)], 0) << "rank " << r << " got another rank's vector in a wrong slot";
    EXPECT_EQ(ranks[static_cast<std::size_t>(r)]->bytesSent(), std::uint64_t{kRounds} * (kRanks - 1) * (8 + 8 * kLength));
    for (int w = 0; w < kRounds; ++w) {
      std::vector<Eigen::VectorXd> inputs;
      for (int q = 0; q < kRanks; ++q) inputs.push_back(rankVector(q, w, kLength));
      EXPECT_TRUE(sameBits(means[static_cast<std::size_t>(r)][static_cast<std::size_t>(w)], averageInRankOrder(inputs)))
          << "rank " << r << " window " << w;
    }
  }
  EXPECT_EQ(ranks[1]->describe(), "serial (virtual rank 1 of 3)");
}

TEST(DistSerialGroup, ALengthThatDiffersThrowsOnEveryRank) {
  auto ranks = SerialGroup::virtualRanks(2);
  std::vector<int> threw(2, 0);
  std::vector<std::thread> threads;
  for (int r = 0; r < 2; ++r)
    threads.emplace_back([&, r] {
      try {
        ranks[static_cast<std::size_t>(r)]->allGather(Eigen::VectorXd::Zero(r == 0 ? 4 : 5));
      } catch (const Error& e) {
        threw[static_cast<std::size_t>(r)] = std::string(e.what()).find("rank 1 gave a vector of 5") != std::string::npos;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(threw, (std::vector<int>{1, 1}));
  EXPECT_THROW(SerialGroup::virtualRanks(0), Error);
}

TEST(DistSerialGroup, AllGatherAnyKeepsEachRanksLengthAndSplitKeepsTheStayersInOrder) {
  constexpr int kRanks = 4;
  auto ranks = SerialGroup::virtualRanks(kRanks);
  std::vector<std::vector<Eigen::Index>> lengths(kRanks);
  std::vector<int> new_rank(kRanks, -2), new_size(kRanks, 0);
  std::vector<std::vector<double>> after(kRanks);
  std::vector<std::thread> threads;
  for (int r = 0; r < kRanks; ++r)
    threads.emplace_back([&, r] {
      const auto k = static_cast<std::size_t>(r);
      for (const auto& v : ranks[k]->allGatherAny(Eigen::VectorXd::Constant(r + 1, r))) lengths[k].push_back(v.size());
      auto stayers = ranks[k]->split(r != 1 && r != 2);  // ranks 1 and 2 leave
      if (!stayers) {
        new_rank[k] = -1;
        return;
      }
      new_rank[k] = stayers->rank();
      new_size[k] = stayers->size();
      for (const auto& v : stayers->allGather(Eigen::VectorXd::Constant(1, 10.0 * r))) after[k].push_back(v[0]);
    });
  for (auto& t : threads) t.join();
  for (int r = 0; r < kRanks; ++r)
    EXPECT_EQ(lengths[static_cast<std::size_t>(r)], (std::vector<Eigen::Index>{1, 2, 3, 4})) << "rank " << r;
  EXPECT_EQ(new_rank, (std::vector<int>{0, -1, -1, 1}));  // the stayers in their old order
  EXPECT_EQ(new_size, (std::vector<int>{2, 0, 0, 2}));
  EXPECT_EQ(after[0], (std::vector<double>{0.0, 30.0}));
  EXPECT_EQ(after[3], (std::vector<double>{0.0, 30.0}));
  // bytes: to each of the 3 others, the length and the vector (rank 3: 4 doubles)
  EXPECT_EQ(ranks[3]->bytesSent(), std::uint64_t{3} * (8 + 8 * 4));
  SerialGroup one;
  EXPECT_EQ(one.split(true)->size(), 1);
  EXPECT_EQ(one.split(false), nullptr);
}

/// Sets an environment variable for one scope.
struct ScopedEnv {
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  const char* name_;
};

TEST(DistLaunch, LauncherVariablesAreRecognised) {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name) != nullptr) GTEST_SKIP() << name << " is set: this test runs under a launcher";
  EXPECT_FALSE(launchFromEnvironment().by_launcher);
  EXPECT_EQ(worldFromEnvironment()->describe(), "serial");
  {
    ScopedEnv pmix("PMIX_RANK", "1");
    const Launch launch = launchFromEnvironment();
    EXPECT_TRUE(launch.by_launcher);
    EXPECT_EQ(launch.variable, "PMIX_RANK=1");
    EXPECT_EQ(launch.size, 0);  // PMIx alone does not say how many
    ScopedEnv tasks("SLURM_STEP_NUM_TASKS", "3");
    EXPECT_EQ(launchFromEnvironment().size, 3);
  }
  {
    ScopedEnv size("OMPI_COMM_WORLD_SIZE", "1");
    EXPECT_EQ(launchFromEnvironment().size, 1);
    EXPECT_EQ(worldFromEnvironment()->describe(), "serial");  // one rank: no MPI, in any build
  }
  {
    ScopedEnv size("PMI_SIZE", "two");
    EXPECT_EQ(launchFromEnvironment().size, 0);
  }
  EXPECT_FALSE(launchFromEnvironment().by_launcher);
}

TEST(DistLaunch, ABuildWithoutMpiRefusesALauncher) {
  if (mpiBuilt()) GTEST_SKIP() << "this build has MPI (the error is for -DUABS_MPI=OFF)";
  ScopedEnv size("OMPI_COMM_WORLD_SIZE", "2");
  try {
    worldFromEnvironment();
    FAIL() << "a build without MPI accepted mpirun";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("OMPI_COMM_WORLD_SIZE=2) but this uabs was built without MPI"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace uabs::dist
