#pragma once
/// \file group.hpp
/// A group of ranks that exchange parameter vectors (docs/cluster.md, "MPI"): one rank's
/// view of it. Two implementations:
///
///   SerialGroup  no MPI: one rank (size 1), or K virtual ranks in one process, each used
///                from its own thread (SerialGroup::virtualRanks); allGather waits until
///                every virtual rank has given its vector, as MPI_Allgather does
///   MpiGroup     MPI_COMM_WORLD (mpi_group.hpp; only built with UABS_MPI)
///
/// Both hand every rank every rank's vector in rank order, and the caller reduces them
/// with dist::averageInRankOrder (reduce.hpp): the same function, so the same bits.
/// A caller that drives K simulations one after the other in one thread (lock-step)
/// needs no group at all: it lists the K vectors in rank order and calls the same
/// reduction; allGather of a virtual rank would wait forever there.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace uabs::dist {

class Group {
 public:
  virtual ~Group() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// Ranks of this group on this machine (MPI: MPI_COMM_TYPE_SHARED); for sharing its cores.
  virtual int nodeRanks() const = 0;
  /// Every rank's vector, by rank (the result's [rank()] is `mine`). Every rank must call
  /// it, in the same order as the others, with vectors of one length; a length that
  /// differs throws Error on every rank (naming the ranks and the lengths).
  virtual std::vector<Eigen::VectorXd> allGather(const Eigen::VectorXd& mine) = 0;
  /// As allGather, but the ranks' vectors may have lengths that differ (MPI_Allgatherv):
  /// for messages whose length says what they are (the live mode's rounds, docs/cluster.md).
  virtual std::vector<Eigen::VectorXd> allGatherAny(const Eigen::VectorXd& mine) = 0;
  /// A collective of every rank: the ranks with `stay` form a new group, in the order of
  /// their ranks here (MPI_Comm_split with key = rank); a rank that does not stay gets
  /// null and no longer takes part in anything (it leaves). This group stays usable only
  /// for ranks that ... no one: after a split, use the new group.
  virtual std::unique_ptr<Group> split(bool stay) = 0;
  /// Returns when every rank has called it.
  virtual void barrier() = 0;
  /// Bytes this rank has given to the others so far: for each allGather, its vector's
  /// doubles and an 8-byte length, once to each of the size() - 1 others (what they
  /// receive from it, whatever algorithm the MPI library uses); 0 in a group of one.
  virtual std::uint64_t bytesSent() const = 0;
  /// "serial", "serial (virtual rank 1 of 3)", "mpi (rank 0 of 2)": for logs.
  virtual std::string describe() const = 0;
};

class SerialGroup final : public Group {
 public:
  struct Hub;  // the state K virtual ranks share (group.cpp)
  /// One rank: allGather returns {mine}.
  SerialGroup();
  /// K >= 1 virtual ranks of one group, [r] is rank r; use each from its own thread.
  static std::vector<std::unique_ptr<SerialGroup>> virtualRanks(int k);
  ~SerialGroup() override;

  int rank() const override { return rank_; }
  int size() const override;
  int nodeRanks() const override { return size(); }
  std::vector<Eigen::VectorXd> allGather(const Eigen::VectorXd& mine) override;
  std::vector<Eigen::VectorXd> allGatherAny(const Eigen::VectorXd& mine) override;
  std::unique_ptr<Group> split(bool stay) override;
  void barrier() override;
  std::uint64_t bytesSent() const override { return bytes_sent_; }
  std::string describe() const override;

 private:
  SerialGroup(std::shared_ptr<Hub> hub, int rank);
  std::shared_ptr<Hub> hub_;
  int rank_ = 0;
  std::uint64_t bytes_sent_ = 0;
};

/// How this process was started: by mpirun (OpenMPI's OMPI_COMM_WORLD_SIZE) or srun /
/// another PMI launcher (PMI_SIZE, PMIX_RANK), and with how many ranks when it says so
/// (PMIx: Slurm's SLURM_STEP_NUM_TASKS).
struct Launch {
  bool by_launcher = false;
  std::string variable;  ///< the environment variable that says so, e.g. "OMPI_COMM_WORLD_SIZE=2"
  int size = 0;          ///< the ranks the launcher started; 0 when it does not say
  int rank = -1;         ///< this process's rank as the launcher says (OMPI_COMM_WORLD_RANK, PMI_RANK, PMIX_RANK); -1 when it does not
};
Launch launchFromEnvironment();

/// True when this build has MPI (CMake option UABS_MPI).
bool mpiBuilt() noexcept;

/// The group this process belongs to: an MpiGroup over MPI_COMM_WORLD when a launcher
/// started it with more than one rank (or did not say how many) and the build has MPI (MPI
/// is initialised here and finalised when the last MpiGroup is gone), else a SerialGroup of
/// one (a one-rank launch, e.g. `srun` of one task with MpiDefault=pmix, needs no MPI).
/// Throws Error when a launcher started more than one rank of a build without MPI (each
/// rank would run the whole work alone).
std::unique_ptr<Group> worldFromEnvironment();

}  // namespace uabs::dist
