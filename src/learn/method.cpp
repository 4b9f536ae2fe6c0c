#include "uabs/learn/method.hpp"

#include <chrono>
#include <numeric>

#include "uabs/core/error.hpp"
#include "uabs/learn/actors.hpp"

namespace uabs::learn {

std::unique_ptr<Method> makeConventional(const MethodSetup& s);
std::unique_ptr<Method> makeTransfer(const MethodSetup& s);
std::unique_ptr<Method> makeComps(const MethodSetup& s);

namespace {

constexpr std::uint64_t kEpisodeStream = 0xE915;

/// A reference policy run for N episodes per task; it learns nothing.
class ReferenceMethod final : public Method {
 public:
  ReferenceMethod(MethodKind kind, const MethodSetup& setup) : kind_(kind), setup_(setup) {
    switch (kind) {
      case MethodKind::Hover: actor_ = std::make_unique<HoverActor>(); break;
      case MethodKind::Random: actor_ = std::make_unique<RandomActor>(); break;
      case MethodKind::Greedy: actor_ = std::make_unique<GreedyActor>(); break;
      default: throw Error("not a reference method");
    }
  }
  MethodKind kind() const override { return kind_; }

  TaskOutcome runTask(const TaskRun& run) override {
    const auto start = std::chrono::steady_clock::now();
    TaskOutcome out;
    double best = -1.0;
    for (int n = 0; n < run.episodes; ++n) {
      const auto seeds = episodeSeeds(run.seed, run.index, n, run.traffic_seed(n));
      const env::Experience e = env::runEpisode(*run.env, *run.encoder, *actor_, seeds, run.observer);
      const double ret = env::discountedReturn(e.rewards, setup_.reinforce.discount);
      out.packets.push_back(e.packets());
      out.returns.push_back(ret);
      out.coverage.push_back(e.coverageRatio());
      if (e.packets() > best) {
        best = e.packets();
        out.best_episode = n;
      }
      if (run.sink != nullptr) run.sink->onEpisode({run.index, n, &e, ret, seeds});
      if (run.stop != nullptr && run.stop->load() && n + 1 < run.episodes) {
        out.aborted = true;
        break;
      }
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }

 private:
  MethodKind kind_;
  MethodSetup setup_;
  std::unique_ptr<env::Actor> actor_;
};

}  // namespace

bool isLearner(MethodKind kind) noexcept {
  return kind == MethodKind::Conventional || kind == MethodKind::Transfer || kind == MethodKind::Comps;
}

std::string Method::name() const { return config::enumName(kind()); }

double TaskOutcome::meanPackets() const {
  if (packets.empty()) return 0.0;
  return std::accumulate(packets.begin(), packets.end(), 0.0) / static_cast<double>(packets.size());
}

env::EpisodeSeeds episodeSeeds(std::uint64_t seed, int task, int episode, std::uint64_t traffic_seed) {
  const std::uint64_t base = deriveSeed(deriveSeed(seed, kEpisodeStream), static_cast<std::uint64_t>(task));
  const auto n = static_cast<std::uint64_t>(static_cast<std::int64_t>(episode) + 1);
  return {deriveSeed(base, 2 * n), traffic_seed, deriveSeed(base, 2 * n + 1)};
}

std::unique_ptr<Method> makeMethod(const MethodSetup& setup) {
  switch (setup.kind) {
    case MethodKind::Conventional: return makeConventional(setup);
    case MethodKind::Transfer: return makeTransfer(setup);
    case MethodKind::Comps: return makeComps(setup);
    default: return std::make_unique<ReferenceMethod>(setup.kind, setup);
  }
}

}  // namespace uabs::learn
