// A stand-in for the distributed learner (issue 22): every rank starts from theta = 0 and,
// for W windows, adds a rank- and window-derived update (values over 30 orders of magnitude,
// so the order of a sum shows in its bits), gathers every rank's vector and keeps their
// rank-order average as the next theta. It prints, per window and rank,
//
//   window <w> rank <r> hash <16 hex digits of theta> bytes <bytes this rank sent so far>
//
// and tests/dist/test_mpi_probe.py checks that all ranks print the same hash at every window
// and that the serial mode (K virtual ranks in threads) prints the same ones.
//
//   mpirun -np K mpi_reduce_probe [--windows W]     (MPI; without a launcher: one serial rank)
//   mpi_reduce_probe --serial K [--windows W]       (K virtual ranks in this process)

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "uabs/core/rng.hpp"
#include "uabs/dist/group.hpp"
#include "uabs/dist/reduce.hpp"

namespace {

constexpr int kLength = 1001;  // odd: no SIMD lane lines up with the end

Eigen::VectorXd update(int rank, int window) {
  uabs::Rng rng(uabs::deriveSeed(static_cast<std::uint64_t>(rank) + 1, static_cast<std::uint64_t>(window)));
  Eigen::VectorXd v(kLength);
  for (int i = 0; i < kLength; ++i)
    v[i] = (rng.uniform() < 0.5 ? -1.0 : 1.0) * std::pow(10.0, 30.0 * rng.uniform() - 15.0);
  return v;
}

/// One rank's program; returns its lines (printed by the caller, so threads do not mix them).
std::vector<std::string> runRank(uabs::dist::Group& group, int windows) {
  std::vector<std::string> lines;
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(kLength);
  for (int w = 0; w < windows; ++w) {
    const Eigen::VectorXd mine = theta + update(group.rank(), w);
    theta = uabs::dist::averageInRankOrder(group.allGather(mine));
    lines.push_back("window " + std::to_string(w) + " rank " + std::to_string(group.rank()) + " hash " +
                    uabs::dist::hashText(uabs::dist::parameterHash(theta)) + " bytes " +
                    std::to_string(group.bytesSent()) + "\n");
  }
  group.barrier();
  lines.push_back("rank " + std::to_string(group.rank()) + " of " + std::to_string(group.size()) + " done: " +
                  group.describe() + "\n");
  return lines;
}

void print(const std::vector<std::string>& lines) {
  for (const auto& l : lines) std::fwrite(l.data(), 1, l.size(), stdout);  // one write per line
  std::fflush(stdout);
}

int serial(int k, int windows) {
  auto ranks = uabs::dist::SerialGroup::virtualRanks(k);
  std::vector<std::vector<std::string>> out(static_cast<std::size_t>(k));
  std::vector<std::thread> threads;
  for (int r = 0; r < k; ++r)
    threads.emplace_back([&, r] { out[static_cast<std::size_t>(r)] = runRank(*ranks[static_cast<std::size_t>(r)], windows); });
  for (auto& t : threads) t.join();
  for (const auto& lines : out) print(lines);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int windows = 30;
  int serial_ranks = 0;
  for (int a = 1; a < argc; ++a) {
    const bool has_value = a + 1 < argc;
    if (std::strcmp(argv[a], "--windows") == 0 && has_value) {
      windows = std::atoi(argv[++a]);
    } else if (std::strcmp(argv[a], "--serial") == 0 && has_value) {
      serial_ranks = std::atoi(argv[++a]);
    } else {
      std::fprintf(stderr, "mpi_reduce_probe: unknown argument '%s' (--windows W, --serial K)\n", argv[a]);
      return 2;
    }
  }
  try {
    if (serial_ranks > 0) return serial(serial_ranks, windows);
    const auto world = uabs::dist::worldFromEnvironment();
    print(runRank(*world, windows));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpi_reduce_probe: %s\n", e.what());
    return 1;
  }
}
