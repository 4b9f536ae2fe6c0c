#pragma once
/// \file mpi_group.hpp
/// MPI_COMM_WORLD as a dist::Group (only in a build with UABS_MPI; group.hpp's
/// worldFromEnvironment is the usual way in). mpi.h stays in mpi_group.cpp.

#include <memory>

#include "uabs/dist/group.hpp"

#if UABS_HAVE_MPI

namespace uabs::dist {

/// MPI_Init_thread (MPI_THREAD_SERIALIZED: any thread may call MPI, one at a time; the live
/// mode's learner thread gathers while the loop's thread waits for it) on construction, MPI_Finalize on destruction; one per process. MPI errors return codes
/// (MPI_ERRORS_RETURN) that MpiGroup turns into Error naming the call.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  /// The process's session: made on the first call, kept while someone holds it; throws
  /// Error when MPI was finalised already (it cannot start twice in one process).
  static std::shared_ptr<MpiSession> shared();
};

class MpiGroup final : public Group {
 public:
  /// MPI_COMM_WORLD.
  explicit MpiGroup(std::shared_ptr<MpiSession> session);
  ~MpiGroup() override;
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int nodeRanks() const override { return node_ranks_; }
  /// Two MPI_Allgather calls: the lengths (one int64 each), then the doubles as bytes.
  std::vector<Eigen::VectorXd> allGather(const Eigen::VectorXd& mine) override;
  /// Two collectives: MPI_Allgather of the lengths, MPI_Allgatherv of the doubles.
  std::vector<Eigen::VectorXd> allGatherAny(const Eigen::VectorXd& mine) override;
  /// MPI_Comm_split (color 0 or MPI_UNDEFINED, key = rank): the stayers' communicator.
  std::unique_ptr<Group> split(bool stay) override;
  void barrier() override;
  std::uint64_t bytesSent() const override { return bytes_sent_; }
  std::string describe() const override;

 private:
  struct Comm;  // the communicator (mpi.h stays in mpi_group.cpp)
  MpiGroup(std::shared_ptr<MpiSession> session, std::unique_ptr<Comm> comm);
  std::shared_ptr<MpiSession> session_;  // first: MPI is finalised after the communicator is freed
  std::unique_ptr<Comm> comm_;
  int rank_ = 0;
  int size_ = 1;
  int node_ranks_ = 1;
  std::uint64_t bytes_sent_ = 0;
};

}  // namespace uabs::dist

#endif
