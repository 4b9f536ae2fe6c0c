#pragma once
// A fleet's steps.jsonl line (docs/logs.md) checked against the fleet model: every UABS's
// reward is the packets received from the vehicles it serves, at most its C_max; the
// line's reward is their sum; a vehicle's server covers it with the best SNR of the links
// that do (best_snr), a vehicle no link covers has none; a packet is received only when
// made and served; the UABS keep their separation.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

namespace uabs::test {

inline void expectFleetStepLine(const nlohmann::json& line, std::size_t fleet_size, int c_max, double min_separation) {
  const auto& uabs = line.at("uabs");
  ASSERT_EQ(uabs.size(), fleet_size) << line.dump();
  std::vector<int> received(fleet_size, 0);
  for (const auto& v : line.at("vehicles")) {
    const auto& links = v.at("links");
    ASSERT_EQ(links.size(), fleet_size) << v.dump();
    const int s = v.at("server").get<int>();
    bool covered = false;
    for (const auto& l : links) covered = covered || l.at("covered").get<bool>();
    EXPECT_EQ(s >= 0, covered) << "a covered vehicle has a server, an uncovered one none: " << v.dump();
    if (s >= 0) {
      EXPECT_TRUE(links[s].at("covered").get<bool>()) << v.dump();
      for (const auto& l : links)
        if (l.at("covered").get<bool>()) {
          EXPECT_GE(links[s].at("snr_db").get<double>(), l.at("snr_db").get<double>()) << v.dump();
        }
    }
    const bool got = v.at("packet_received").get<bool>();
    if (got) {
      EXPECT_TRUE(v.at("packet_made").get<bool>()) << v.dump();
      ASSERT_GE(s, 0) << v.dump();
      ++received[static_cast<std::size_t>(s)];
    }
  }
  int total = 0;
  for (std::size_t u = 0; u < fleet_size; ++u) {
    const int r = uabs[u].at("reward").get<int>();
    EXPECT_EQ(r, received[u]) << "UABS " << u << "'s reward is its served vehicles' packets: " << line.dump();
    EXPECT_LE(r, c_max) << line.dump();
    total += r;
    for (std::size_t w = u + 1; w < fleet_size; ++w) {
      const auto& p = uabs[u].at("pos");
      const auto& q = uabs[w].at("pos");
      const double d = std::hypot(p[0].get<double>() - q[0].get<double>(), p[1].get<double>() - q[1].get<double>());
      EXPECT_GE(d, min_separation - 2e-3) << "positions are logged to 1 mm: " << line.dump();
    }
  }
  EXPECT_EQ(line.at("reward").get<int>(), total) << line.dump();
}

}  // namespace uabs::test
