#include "uabs/dist/group.hpp"

#include <condition_variable>
#include <cstdlib>
#include <mutex>

#include "lengths.hpp"
#include "uabs/core/error.hpp"
#include "uabs/dist/mpi_group.hpp"

namespace uabs::dist {

/// What K virtual ranks share: one slot per rank and a generation counter. A gather is
/// complete when the K-th rank arrives; it copies the slots into `gathered`, bumps the
/// generation and wakes the others. No rank can start the next gather's completion before
/// every rank has copied this one's, since completion needs all K.
struct SerialGroup::Hub {
  explicit Hub(int k) : size(k), slots(static_cast<std::size_t>(k)) {}
  int size;
  std::mutex mutex;
  std::condition_variable changed;
  std::uint64_t generation = 0;
  int arrived = 0;
  std::vector<Eigen::VectorXd> slots;
  std::vector<Eigen::VectorXd> gathered;

  std::vector<Eigen::VectorXd> gather(int rank, const Eigen::VectorXd& mine) {
    std::unique_lock<std::mutex> lock(mutex);
    const std::uint64_t mine_generation = generation;
    slots[static_cast<std::size_t>(rank)] = mine;
    if (++arrived == size) {
      gathered = slots;
      arrived = 0;
      ++generation;
      changed.notify_all();
    } else {
      changed.wait(lock, [&] { return generation != mine_generation; });
    }
    return gathered;
  }
};

SerialGroup::SerialGroup() : SerialGroup(std::make_shared<Hub>(1), 0) {}

SerialGroup::SerialGroup(std::shared_ptr<Hub> hub, int rank) : hub_(std::move(hub)), rank_(rank) {}

SerialGroup::~SerialGroup() = default;

std::vector<std::unique_ptr<SerialGroup>> SerialGroup::virtualRanks(int k) {
  if (k < 1) throw Error("dist::SerialGroup::virtualRanks: " + std::to_string(k) + " ranks (at least 1)");
  auto hub = std::make_shared<Hub>(k);
  std::vector<std::unique_ptr<SerialGroup>> ranks;
  for (int r = 0; r < k; ++r) ranks.push_back(std::unique_ptr<SerialGroup>(new SerialGroup(hub, r)));
  return ranks;
}

int SerialGroup::size() const { return hub_->size; }

std::vector<Eigen::VectorXd> SerialGroup::allGather(const Eigen::VectorXd& mine) {
  std::vector<Eigen::VectorXd> all = size() == 1 ? std::vector<Eigen::VectorXd>{mine} : hub_->gather(rank_, mine);
  std::vector<std::int64_t> lengths;
  for (const auto& v : all) lengths.push_back(static_cast<std::int64_t>(v.size()));
  detail::requireEqualLengths(lengths, "dist::SerialGroup::allGather");
  bytes_sent_ += static_cast<std::uint64_t>(size() - 1) * (8 + 8 * static_cast<std::uint64_t>(mine.size()));
  return all;
}

void SerialGroup::barrier() {
  if (size() > 1) hub_->gather(rank_, Eigen::VectorXd());
}

std::string SerialGroup::describe() const {
  if (size() == 1) return "serial";
  return "serial (virtual rank " + std::to_string(rank_) + " of " + std::to_string(size()) + ")";
}

namespace {

/// A positive count from the environment, 0 when unset or not a number.
int countFrom(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr) return 0;
  char* end = nullptr;
  const long n = std::strtol(value, &end, 10);
  return (end != value && *end == '\0' && n > 0 && n < (1L << 30)) ? static_cast<int>(n) : 0;
}

}  // namespace

Launch launchFromEnvironment() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    const char* value = std::getenv(name);
    if (value == nullptr) continue;
    const bool pmix = std::string(name) == "PMIX_RANK";
    return {true, std::string(name) + "=" + value, countFrom(pmix ? "SLURM_STEP_NUM_TASKS" : name)};
  }
  return {};
}

bool mpiBuilt() noexcept { return UABS_HAVE_MPI != 0; }

std::unique_ptr<Group> worldFromEnvironment() {
  const Launch launch = launchFromEnvironment();
  if (!launch.by_launcher || launch.size == 1) return std::make_unique<SerialGroup>();
#if UABS_HAVE_MPI
  return std::make_unique<MpiGroup>(MpiSession::shared());
#else
  throw Error("dist: an MPI launcher started this process (" + launch.variable +
              ") but this uabs was built without MPI (UABS_MPI=OFF), so every rank would run the whole work "
              "alone; install libopenmpi-dev (tools/install-deps.sh) and configure with -DUABS_MPI=ON, or run "
              "it without mpirun / srun");
#endif
}

}  // namespace uabs::dist
