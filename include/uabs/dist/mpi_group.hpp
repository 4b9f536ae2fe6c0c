#pragma once
/// \file mpi_group.hpp
/// MPI_COMM_WORLD as a dist::Group (only in a build with UABS_MPI; group.hpp's
/// worldFromEnvironment is the usual way in). mpi.h stays in mpi_group.cpp.

#include <memory>

#include "uabs/dist/group.hpp"

#if UABS_HAVE_MPI

namespace uabs::dist {

/// MPI_Init_thread (MPI_THREAD_FUNNELED: only the thread that made the session calls MPI)
/// on construction, MPI_Finalize on destruction; one per process. MPI errors return codes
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
  explicit MpiGroup(std::shared_ptr<MpiSession> session);
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int nodeRanks() const override { return node_ranks_; }
  /// Two MPI_Allgather calls: the lengths (one int64 each), then the doubles as bytes.
  std::vector<Eigen::VectorXd> allGather(const Eigen::VectorXd& mine) override;
  void barrier() override;
  std::uint64_t bytesSent() const override { return bytes_sent_; }
  std::string describe() const override;

 private:
  std::shared_ptr<MpiSession> session_;
  int rank_ = 0;
  int size_ = 1;
  int node_ranks_ = 1;
  std::uint64_t bytes_sent_ = 0;
};

}  // namespace uabs::dist

#endif
