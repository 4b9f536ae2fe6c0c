// MpiSession and MpiGroup: compiled only with UABS_MPI (src/dist/CMakeLists.txt).
#include "uabs/dist/mpi_group.hpp"

#include <mpi.h>

#include <climits>
#include <mutex>

#include "lengths.hpp"
#include "uabs/core/error.hpp"

namespace uabs::dist {

namespace {

/// Throws Error naming the MPI call and the library's message when `code` is no success.
void check(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING] = {};
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw Error(std::string("dist: ") + call + " failed: " + std::string(text, static_cast<std::size_t>(length)));
}

bool finalized() {
  int done = 0;
  MPI_Finalized(&done);
  return done != 0;
}

}  // namespace

MpiSession::MpiSession() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized == 0) {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  }
  check(MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
}

MpiSession::~MpiSession() {
  if (!finalized()) MPI_Finalize();
}

std::shared_ptr<MpiSession> MpiSession::shared() {
  static std::mutex mutex;
  static std::weak_ptr<MpiSession> current;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto session = current.lock()) return session;
  if (finalized())
    throw Error("dist: MPI was finalised already in this process (an MPI session cannot start twice)");
  auto session = std::make_shared<MpiSession>();
  current = session;
  return session;
}

MpiGroup::MpiGroup(std::shared_ptr<MpiSession> session) : session_(std::move(session)) {
  check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
  MPI_Comm node = MPI_COMM_NULL;
  check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node), "MPI_Comm_split_type");
  check(MPI_Comm_size(node, &node_ranks_), "MPI_Comm_size (node)");
  MPI_Comm_free(&node);
}

std::vector<Eigen::VectorXd> MpiGroup::allGather(const Eigen::VectorXd& mine) {
  std::int64_t length = mine.size();
  std::vector<std::int64_t> lengths(static_cast<std::size_t>(size_));
  check(MPI_Allgather(&length, 1, MPI_INT64_T, lengths.data(), 1, MPI_INT64_T, MPI_COMM_WORLD),
        "MPI_Allgather (lengths)");
  detail::requireEqualLengths(lengths, "dist::MpiGroup::allGather");
  if (length > INT_MAX / static_cast<std::int64_t>(sizeof(double)))
    throw Error("dist::MpiGroup::allGather: a vector of " + std::to_string(length) +
                " doubles is over one MPI message's int count of bytes");
  const int bytes = static_cast<int>(length * static_cast<std::int64_t>(sizeof(double)));
  std::vector<double> all(static_cast<std::size_t>(length) * static_cast<std::size_t>(size_));
  double none = 0.0;  // a valid address for zero-length vectors
  check(MPI_Allgather(length > 0 ? mine.data() : &none, bytes, MPI_BYTE, length > 0 ? all.data() : &none, bytes,
                      MPI_BYTE, MPI_COMM_WORLD),
        "MPI_Allgather (vectors)");
  bytes_sent_ += static_cast<std::uint64_t>(size_ - 1) * (8 + static_cast<std::uint64_t>(bytes));
  std::vector<Eigen::VectorXd> by_rank;
  by_rank.reserve(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r)
    by_rank.emplace_back(Eigen::Map<const Eigen::VectorXd>(all.data() + static_cast<std::ptrdiff_t>(r) * length, length));
  return by_rank;
}

void MpiGroup::barrier() { check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier"); }

std::string MpiGroup::describe() const {
  return "mpi (rank " + std::to_string(rank_) + " of " + std::to_string(size_) + ")";
}

}  // namespace uabs::dist
