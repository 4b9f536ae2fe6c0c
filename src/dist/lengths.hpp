#pragma once
// Inside the dist layer: the check every gather makes on the ranks' vector lengths.

#include <cstdint>
#include <string>
#include <vector>

#include "uabs/core/error.hpp"

namespace uabs::dist::detail {

/// Throws Error naming `where`, the first rank whose length differs from rank 0's, and both.
inline void requireEqualLengths(const std::vector<std::int64_t>& lengths, const std::string& where) {
  for (std::size_t r = 1; r < lengths.size(); ++r)
    if (lengths[r] != lengths[0])
      throw Error(where + ": rank " + std::to_string(r) + " gave a vector of " + std::to_string(lengths[r]) +
                  " doubles, rank 0 one of " + std::to_string(lengths[0]) + " (every rank must give the same length)");
}

}  // namespace uabs::dist::detail
