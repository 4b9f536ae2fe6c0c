#include "uabs/dist/reduce.hpp"

#include <cstdio>
#include <string_view>

#include "lengths.hpp"
#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"

namespace uabs::dist {

Eigen::VectorXd sumInRankOrder(const std::vector<Eigen::VectorXd>& by_rank) {
  if (by_rank.empty()) throw Error("dist::sumInRankOrder: no vectors (a group has at least one rank)");
  std::vector<std::int64_t> lengths;
  lengths.reserve(by_rank.size());
  for (const auto& v : by_rank) lengths.push_back(static_cast<std::int64_t>(v.size()));
  detail::requireEqualLengths(lengths, "dist::sumInRankOrder");
  Eigen::VectorXd sum = by_rank[0];
  for (std::size_t r = 1; r < by_rank.size(); ++r) sum += by_rank[r];  // element by element, rank after rank
  return sum;
}

Eigen::VectorXd averageInRankOrder(const std::vector<Eigen::VectorXd>& by_rank) {
  if (by_rank.size() == 1) return by_rank[0];
  Eigen::VectorXd sum = sumInRankOrder(by_rank);
  sum /= static_cast<double>(by_rank.size());  // one correctly rounded division per element
  return sum;
}

std::uint64_t parameterHash(const Eigen::VectorXd& v) {
  const std::string_view bytes(reinterpret_cast<const char*>(v.data()),
                               static_cast<std::size_t>(v.size()) * sizeof(double));
  return fnv1a64(bytes);
}

std::string hashText(std::uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace uabs::dist
