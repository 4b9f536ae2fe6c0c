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

  /// One collective: the caller (holding `lock`) has put its part in; the last of the
  /// `size` ranks to arrive runs `complete` and releases the others, who wait for it.
  template <class Complete>
  void rendezvous(std::unique_lock<std::mutex>& lock, Complete complete) {
    const std::uint64_t mine_generation = generation;
    if (++arrived == size) {
      complete();
      arrived = 0;
      ++generation;
      changed.notify_all();
    } else {
      changed.wait(lock, [&] { return generation != mine_generation; });
    }
  }

  std::vector<Eigen::VectorXd> gather(int rank, const Eigen::VectorXd& mine) {
    std::unique_lock<std::mutex> lock(mutex);
    slots[static_cast<std::size_t>(rank)] = mine;
    rendezvous(lock, [&] { gathered = slots; });
    return gathered;
  }

  /// The stayers' hub and this rank's place in it (null when it leaves). The K-th rank to
  /// arrive makes the hub; as in gather, no later operation completes before every rank
  /// has read this one's result.
  std::pair<std::shared_ptr<Hub>, int> split(int rank, bool stay) {
    std::unique_lock<std::mutex> lock(mutex);
    stays.resize(static_cast<std::size_t>(size));
    stays[static_cast<std::size_t>(rank)] = stay ? 1 : 0;
    rendezvous(lock, [&] {
      int stayers = 0;
      for (char s : stays) stayers += s;
      child = stayers > 0 ? std::make_shared<Hub>(stayers) : nullptr;
      split_stays = stays;
    });
    if (split_stays[static_cast<std::size_t>(rank)] == 0) return {nullptr, -1};
    int place = 0;
    for (int r = 0; r < rank; ++r) place += split_stays[static_cast<std::size_t>(r)];
    return {child, place};
  }
  std::vector<char> stays, split_stays;
  std::shared_ptr<Hub> child;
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
  std::vector<Eigen::VectorXd> all = allGatherAny(mine);
  std::vector<std::int64_t> lengths;
  for (const auto& v : all) lengths.push_back(static_cast<std::int64_t>(v.size()));
  detail::requireEqualLengths(lengths, "dist::SerialGroup::allGather");
  return all;
}

std::vector<Eigen::VectorXd> SerialGroup::allGatherAny(const Eigen::VectorXd& mine) {
  std::vector<Eigen::VectorXd> all = size() == 1 ? std::vector<Eigen::VectorXd>{mine} : hub_->gather(rank_, mine);
  bytes_sent_ += static_cast<std::uint64_t>(size() - 1) * (8 + 8 * static_cast<std::uint64_t>(mine.size()));
  return all;
}

std::unique_ptr<Group> SerialGroup::split(bool stay) {
  if (size() == 1) return stay ? std::make_unique<SerialGroup>() : nullptr;
  auto [hub, place] = hub_->split(rank_, stay);
  if (!hub) return nullptr;
  return std::unique_ptr<Group>(new SerialGroup(std::move(hub), place));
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

/// A rank (>= 0) from the environment, -1 when unset or not a number.
int rankFrom(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr) return -1;
  char* end = nullptr;
  const long n = std::strtol(value, &end, 10);
  return (end != value && *end == '\0' && n >= 0 && n < (1L << 30)) ? static_cast<int>(n) : -1;
}

}  // namespace

Launch launchFromEnvironment() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    const char* value = std::getenv(name);
    if (value == nullptr) continue;
    const bool pmix = std::string(name) == "PMIX_RANK";
    const std::string n(name);
    const char* rank_variable = n == "OMPI_COMM_WORLD_SIZE" ? "OMPI_COMM_WORLD_RANK" : n == "PMI_SIZE" ? "PMI_RANK" : "PMIX_RANK";
    return {true, n + "=" + value, countFrom(pmix ? "SLURM_STEP_NUM_TASKS" : name), rankFrom(rank_variable)};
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
