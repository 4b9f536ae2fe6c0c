// The fleet of a task: the starts of UABS 1..U-1, drawn per task from a seed of its own,
// for every kind (TaskKinds::load and ::stream, the --scenario generator apply it).

#include <string>

#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/tasks/task.hpp"

namespace uabs::tasks {

namespace {

constexpr std::uint64_t kFleetStartStream = 0xF1EE75A27ULL;

class FleetStream final : public TaskStream {
 public:
  explicit FleetStream(std::unique_ptr<TaskStream> inner) : inner_(std::move(inner)) {}
  int size() const override { return inner_->size(); }
  TaskInstance task(int i) const override {
    TaskInstance t = inner_->task(i);
    placeFleet(t);
    return t;
  }
  void prepare(int i, int episodes) const override { inner_->prepare(i, episodes); }

 private:
  std::unique_ptr<TaskStream> inner_;
};

}  // namespace

std::uint64_t fleetStartSeed(const TaskInstance& t) {
  std::uint64_t s = deriveSeed(fnv1a64(t.id), t.traffic_seed);
  if (t.details.contains("seed") && t.details["seed"].is_number_unsigned())
    s = deriveSeed(s, t.details["seed"].get<std::uint64_t>());
  return deriveSeed(s, kFleetStartStream);
}

void placeFleet(TaskInstance& t) {
  env::FleetConfig& f = t.params.fleet;
  if (f.size <= 1) return;
  const Vec2 start0 = t.params.uabs.startPosition();
  if (f.starts.empty()) {
    try {
      for (const Vec2& p : env::drawOtherStarts(t.params.area, start0, f.size, f.min_separation, fleetStartSeed(t)))
        f.starts.push_back({p.x(), p.y()});
    } catch (const Error& e) {
      throw ConfigError("task " + t.id, "fleet.min_separation", e.what());
    }
    return;
  }
  if (f.starts.size() + 1 != static_cast<std::size_t>(f.size))
    throw ConfigError("task " + t.id, "fleet.starts", "needs U - 1 = " + std::to_string(f.size - 1) + " entries");
  if (const auto problem = env::startsProblem(t.params.fleetStarts(), t.params.area, f.min_separation))
    throw ConfigError("task " + t.id, problem->key, problem->message);
}

std::unique_ptr<TaskStream> withFleet(std::unique_ptr<TaskStream> inner) {
  return std::make_unique<FleetStream>(std::move(inner));
}

}  // namespace uabs::tasks
