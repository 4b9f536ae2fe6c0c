#pragma once
/// \file reduce.hpp
/// The one reduction of the distributed learner (docs/cluster.md, "MPI"): vectors in rank
/// order 0..K-1, summed left to right, then divided by K. It is a pure function of the
/// ordered list, so a serial run of K simulations in one process and K MPI ranks that
/// gathered the same vectors (Group::allGather) compute the same bits. A plain
/// floating-point MPI_Allreduce is not used: its summation order may depend on the
/// library, the process layout and the message sizes.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace uabs::dist {

/// ((v_0 + v_1) + v_2) + ... + v_{K-1}, element by element; throws Error when the list is
/// empty or a vector's length differs from rank 0's (naming the rank and both lengths).
Eigen::VectorXd sumInRankOrder(const std::vector<Eigen::VectorXd>& by_rank);

/// sumInRankOrder(by_rank) / K; for K = 1 the vector itself, bit for bit.
Eigen::VectorXd averageInRankOrder(const std::vector<Eigen::VectorXd>& by_rank);

/// FNV-1a 64 (core fnv1a64) over the doubles' bytes in memory order (little-endian host):
/// equal hashes on two ranks mean bit-identical vectors, up to a collision.
std::uint64_t parameterHash(const Eigen::VectorXd& v);

/// A hash as 16 lower-case hex digits, zero-padded ("00000000000000ff").
std::string hashText(std::uint64_t hash);

}  // namespace uabs::dist
