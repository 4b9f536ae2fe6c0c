// MpiSession and MpiGroup: compiled only with UABS_MPI (src/dist/CMakeLists.txt).
#include "uabs/dist/mpi_group.hpp"

#include <mpi.h>

#include <algorithm>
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
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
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

/// The group's communicator: MPI_COMM_WORLD, or one of a split (freed with the group).
struct MpiGroup::Comm {
  MPI_Comm comm = MPI_COMM_WORLD;
  ~Comm() {
    if (comm != MPI_COMM_WORLD && comm != MPI_COMM_NULL && !finalized()) MPI_Comm_free(&comm);
  }
};

MpiGroup::MpiGroup(std::shared_ptr<MpiSession> session) : MpiGroup(std::move(session), std::make_unique<Comm>()) {}

MpiGroup::~MpiGroup() = default;

MpiGroup::MpiGroup(std::shared_ptr<MpiSession> session, std::unique_ptr<Comm> comm)
    : session_(std::move(session)), comm_(std::move(comm)) {
  MPI_Comm_set_errhandler(comm_->comm, MPI_ERRORS_RETURN);
  check(MPI_Comm_rank(comm_->comm, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(comm_->comm, &size_), "MPI_Comm_size");
  MPI_Comm node = MPI_COMM_NULL;
  check(MPI_Comm_split_type(comm_->comm, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node), "MPI_Comm_split_type");
  check(MPI_Comm_size(node, &node_ranks_), "MPI_Comm_size (node)");
  MPI_Comm_free(&node);
}

std::vector<Eigen::VectorXd> MpiGroup::allGather(const Eigen::VectorXd& mine) {
  const MPI_Comm comm = comm_->comm;
  std::int64_t length = mine.size();
  std::vector<std::int64_t> lengths(static_cast<std::size_t>(size_));
  check(MPI_Allgather(&length, 1, MPI_INT64_T, lengths.data(), 1, MPI_INT64_T, comm), "MPI_Allgather (lengths)");
  detail::requireEqualLengths(lengths, "dist::MpiGroup::allGather");
  if (length > INT_MAX / static_cast<std::int64_t>(sizeof(double)))
    throw Error("dist::MpiGroup::allGather: a vector of " + std::to_string(length) +
                " doubles is over one MPI message's int count of bytes");
  const int bytes = static_cast<int>(length * static_cast<std::int64_t>(sizeof(double)));
  std::vector<double> all(static_cast<std::size_t>(length) * static_cast<std::size_t>(size_));
  double none = 0.0;  // a valid address for zero-length vectors
  check(MPI_Allgather(length > 0 ? mine.data() : &none, bytes, MPI_BYTE, length > 0 ? all.data() : &none, bytes,
                      MPI_BYTE, comm),
        "MPI_Allgather (vectors)");
  bytes_sent_ += static_cast<std::uint64_t>(size_ - 1) * (8 + static_cast<std::uint64_t>(bytes));
  std::vector<Eigen::VectorXd> by_rank;
  by_rank.reserve(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r)
    by_rank.emplace_back(Eigen::Map<const Eigen::VectorXd>(all.data() + static_cast<std::ptrdiff_t>(r) * length, length));
  return by_rank;
}

std::vector<Eigen::VectorXd> MpiGroup::allGatherAny(const Eigen::VectorXd& mine) {
  const MPI_Comm comm = comm_->comm;
  std::int64_t length = mine.size();
  std::vector<std::int64_t> lengths(static_cast<std::size_t>(size_));
  check(MPI_Allgather(&length, 1, MPI_INT64_T, lengths.data(), 1, MPI_INT64_T, comm), "MPI_Allgather (lengths)");
  std::vector<int> counts, offsets;
  std::int64_t total = 0;
  for (const std::int64_t n : lengths) {
    if (total + n > INT_MAX / static_cast<std::int64_t>(sizeof(double)))
      throw Error("dist::MpiGroup::allGatherAny: the ranks' vectors are over one MPI message's int count of bytes");
    counts.push_back(static_cast<int>(n * static_cast<std::int64_t>(sizeof(double))));
    offsets.push_back(static_cast<int>(total * static_cast<std::int64_t>(sizeof(double))));
    total += n;
  }
  std::vector<double> all(static_cast<std::size_t>(std::max<std::int64_t>(total, 1)));
  double none = 0.0;
  check(MPI_Allgatherv(length > 0 ? mine.data() : &none, counts[static_cast<std::size_t>(rank_)], MPI_BYTE, all.data(),
                       counts.data(), offsets.data(), MPI_BYTE, comm),
        "MPI_Allgatherv (vectors)");
  bytes_sent_ += static_cast<std::uint64_t>(size_ - 1) * (8 + 8 * static_cast<std::uint64_t>(length));
  std::vector<Eigen::VectorXd> by_rank;
  for (int r = 0; r < size_; ++r)
    by_rank.emplace_back(Eigen::Map<const Eigen::VectorXd>(
        all.data() + offsets[static_cast<std::size_t>(r)] / static_cast<int>(sizeof(double)),
        lengths[static_cast<std::size_t>(r)]));
  return by_rank;
}

std::unique_ptr<Group> MpiGroup::split(bool stay) {
  auto comm = std::make_unique<Comm>();
  comm->comm = MPI_COMM_NULL;
  check(MPI_Comm_split(comm_->comm, stay ? 0 : MPI_UNDEFINED, rank_, &comm->comm), "MPI_Comm_split");
  if (!stay || comm->comm == MPI_COMM_NULL) return nullptr;
  return std::unique_ptr<Group>(new MpiGroup(session_, std::move(comm)));
}

void MpiGroup::barrier() { check(MPI_Barrier(comm_->comm), "MPI_Barrier"); }

std::string MpiGroup::describe() const {
  return "mpi (rank " + std::to_string(rank_) + " of " + std::to_string(size_) + ")";
}

}  // namespace uabs::dist
