#pragma once
/// \file packets.hpp
/// Packet generation and reception at one step (Section II-A and eq. (3)): each active
/// GUE makes a packet with probability p_msg; a GUE with a packet that is covered
/// (eq. (1)) can deliver it; the UABS receives at most C_max packets, chosen uniformly
/// at random when more are deliverable. The reward is the number received:
///   eq. (3)  r = min(C_max, sum_g r_g).

#include <cstdint>
#include <vector>

#include "uabs/core/rng.hpp"

namespace uabs::radio {

/// Outcome of one step; the vectors are indexed like the active vehicles.
struct PacketStep {
  std::vector<std::uint8_t> made;      ///< GUE g made a packet this step
  std::vector<std::uint8_t> received;  ///< the UABS received GUE g's packet
  int deliverable = 0;                 ///< sum_g r_g: made and covered
  int received_count = 0;              ///< eq. (3)
};

class PacketScheduler {
 public:
  PacketScheduler(double p_msg, int c_max);

  /// Draws packets for the GUEs whose coverage flags are given (1 = covered) and picks
  /// which the UABS receives: draw() then receive(). Reuses `out`'s storage.
  void collect(const std::vector<std::uint8_t>& covered, Rng& rng, PacketStep& out);

  /// The packet of each of n active GUEs, made[g] = 1 with probability p_msg: one
  /// Bernoulli draw per GUE in order (none when p_msg = 1). Reuses `made`'s storage.
  void draw(std::size_t n, Rng& rng, std::vector<std::uint8_t>& made) const;

  /// Given out.made, picks which packets of the GUEs with eligible[g] = 1 the UABS
  /// receives (eq. (3)): at most C_max, a uniformly random subset (uniformInt draws only
  /// when more are deliverable). Fills received, deliverable and received_count.
  void receive(const std::vector<std::uint8_t>& eligible, Rng& rng, PacketStep& out) { receive(eligible, c_max_, rng, out); }
  /// The same for a receiver whose C_max is `c_max` (a UABS of a fleet).
  void receive(const std::vector<std::uint8_t>& eligible, int c_max, Rng& rng, PacketStep& out);

  double pMsg() const noexcept { return p_msg_; }
  int cMax() const noexcept { return c_max_; }

 private:
  double p_msg_;
  int c_max_;
  std::vector<int> candidates_;
};

}  // namespace uabs::radio
