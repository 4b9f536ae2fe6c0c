// Penetration-rate selection of ground users by a hash of their SUMO id.
#include "uabs/traffic/penetration.hpp"

#include "uabs/core/binary_io.hpp"
#include "uabs/core/rng.hpp"

namespace uabs::traffic {

double selectionUniform(std::uint64_t seed, std::string_view name) noexcept {
  const std::uint64_t h = splitmix64(fnv1a64(name) ^ splitmix64(seed ^ 0x7E11E7A7105EEDULL));
  return static_cast<double>(h >> 11U) * 0x1.0p-53;
}

}  // namespace uabs::traffic
