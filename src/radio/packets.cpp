#include "uabs/radio/packets.hpp"

#include <algorithm>

#include "uabs/core/error.hpp"

namespace uabs::radio {

PacketScheduler::PacketScheduler(double p_msg, int c_max) : p_msg_(p_msg), c_max_(c_max) {
  if (!(p_msg >= 0.0 && p_msg <= 1.0)) throw Error("packet scheduler: p_msg must be in [0, 1]");
  if (c_max < 0) throw Error("packet scheduler: C_max must be >= 0");
}

void PacketScheduler::collect(const std::vector<std::uint8_t>& covered, Rng& rng, PacketStep& out) {
  draw(covered.size(), rng, out.made);
  receive(covered, rng, out);
}

void PacketScheduler::draw(std::size_t n, Rng& rng, std::vector<std::uint8_t>& made) const {
  made.assign(n, 0);
  // A packet is drawn for every active GUE, covered or not, so that the packet stream
  // does not depend on where the UABS is.
  for (std::size_t g = 0; g < n; ++g) made[g] = (p_msg_ >= 1.0 || rng.bernoulli(p_msg_)) ? 1 : 0;
}

void PacketScheduler::receive(const std::vector<std::uint8_t>& eligible, int c_max, Rng& rng, PacketStep& out) {
  const std::size_t n = eligible.size();
  if (out.made.size() != n) throw Error("packet scheduler: packets and eligibility flags differ in size");
  out.received.assign(n, 0);
  candidates_.clear();
  for (std::size_t g = 0; g < n; ++g)
    if (out.made[g] && eligible[g]) candidates_.push_back(static_cast<int>(g));  // r_g = 1
  out.deliverable = static_cast<int>(candidates_.size());
  const int k = std::min(c_max, out.deliverable);  // eq. (3)
  // A uniformly random subset of size k: partial Fisher-Yates over the candidates.
  if (k < out.deliverable) {
    for (int j = 0; j < k; ++j) {
      const auto pick = j + static_cast<int>(rng.uniformInt(static_cast<std::uint64_t>(out.deliverable - j)));
      std::swap(candidates_[static_cast<std::size_t>(j)], candidates_[static_cast<std::size_t>(pick)]);
    }
  }
  for (int j = 0; j < k; ++j) out.received[static_cast<std::size_t>(candidates_[static_cast<std::size_t>(j)])] = 1;
  out.received_count = k;
}

}  // namespace uabs::radio
