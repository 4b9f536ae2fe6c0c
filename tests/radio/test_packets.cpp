#include <gtest/gtest.h>

#include <cmath>

#include "uabs/core/error.hpp"
#include "uabs/radio/packets.hpp"

namespace {

using uabs::radio::PacketScheduler;
using uabs::radio::PacketStep;

TEST(Packets, RewardNeverExceedsCmaxOrPacketsMade) {
  uabs::Rng rng(5);
  for (int c_max : {0, 1, 3, 10}) {
    for (double p : {0.0, 0.3, 1.0}) {
      PacketScheduler s(p, c_max);
      PacketStep out;
      for (int trial = 0; trial < 500; ++trial) {
        const auto n = static_cast<std::size_t>(rng.uniformInt(30));
        std::vector<std::uint8_t> covered(n);
        for (auto& c : covered) c = rng.bernoulli(0.6) ? 1 : 0;
        s.collect(covered, rng, out);
        int made = 0, received = 0, deliverable = 0;
        for (std::size_t g = 0; g < n; ++g) {
          made += out.made[g];
          received += out.received[g];
          deliverable += out.made[g] && covered[g];
          // eq. (3): r_g = 1 only for a GUE with a packet that is covered.
          if (out.received[g]) {
            EXPECT_TRUE(out.made[g] && covered[g]);
          }
        }
        EXPECT_EQ(received, out.received_count);
        EXPECT_EQ(deliverable, out.deliverable);
        EXPECT_EQ(out.received_count, std::min(c_max, deliverable));
        EXPECT_LE(out.received_count, c_max);
        EXPECT_LE(out.received_count, made);
      }
    }
  }
}

TEST(Packets, PacketProbabilityIsPMsg) {
  uabs::Rng rng(8);
  PacketScheduler s(0.3, 100);
  PacketStep out;
  const std::vector<std::uint8_t> covered(50, 1);
  long made = 0;
  const int steps = 4000;
  for (int t = 0; t < steps; ++t) {
    s.collect(covered, rng, out);
    for (auto m : out.made) made += m;
  }
  const double n = 50.0 * steps;
  EXPECT_NEAR(made / n, 0.3, 5.0 * std::sqrt(0.3 * 0.7 / n));
}

TEST(Packets, OverflowPicksAUniformlyRandomSubset) {
  uabs::Rng rng(13);
  PacketScheduler s(1.0, 3);
  PacketStep out;
  const std::vector<std::uint8_t> covered(12, 1);
  std::vector<int> picked(12, 0);
  const int steps = 30000;
  for (int t = 0; t < steps; ++t) {
    s.collect(covered, rng, out);
    ASSERT_EQ(out.received_count, 3);
    for (std::size_t g = 0; g < 12; ++g) picked[g] += out.received[g];
  }
  const double p = 3.0 / 12.0;
  for (int c : picked) EXPECT_NEAR(c / static_cast<double>(steps), p, 5.0 * std::sqrt(p * (1 - p) / steps));
}

TEST(Packets, RejectsBadParameters) {
  EXPECT_THROW(PacketScheduler(1.5, 3), uabs::Error);
  EXPECT_THROW(PacketScheduler(0.5, -1), uabs::Error);
}

}  // namespace
