// The one episode loop: N episodes of one task for any method (Method::runTask), and the
// seeds every method shares.

#include <chrono>
#include <numeric>

#include "uabs/core/rng.hpp"
#include "uabs/learn/method.hpp"

namespace uabs::learn {

namespace {
constexpr std::uint64_t kEpisodeStream = 0xE915;
}

double TaskOutcome::meanPackets() const {
  if (packets.empty()) return 0.0;
  return std::accumulate(packets.begin(), packets.end(), 0.0) / static_cast<double>(packets.size());
}

env::EpisodeSeeds episodeSeeds(std::uint64_t seed, int task, int episode, std::uint64_t traffic_seed) {
  const std::uint64_t base = deriveSeed(deriveSeed(seed, kEpisodeStream), static_cast<std::uint64_t>(task));
  const auto n = static_cast<std::uint64_t>(static_cast<std::int64_t>(episode) + 1);
  return {deriveSeed(base, 2 * n), traffic_seed, deriveSeed(base, 2 * n + 1)};
}

TaskOutcome Method::runTask(const TaskRun& run) {
  const auto start = std::chrono::steady_clock::now();
  TaskOutcome out;
  beginTask(run, out);
  double best = -1.0;
  for (int n = 0; n < run.episodes; ++n) {
    const auto seeds = episodeSeeds(run.seed, run.index, n, run.traffic_seed(n));
    env::Experience e = env::runEpisode(*run.env, *run.encoder, actor(), seeds, run.observer);
    const double ret = env::discountedReturn(e.rewards, setup_.discount);
    out.packets.push_back(e.packets());
    out.returns.push_back(ret);
    out.coverage.push_back(e.coverageRatio());
    if (e.packets() > best) {  // n* = argmax_n sum_t r_{i,n}[t] (first one on ties)
      best = e.packets();
      out.best_episode = n;
    }
    if (run.sink != nullptr) run.sink->onEpisode({run.index, n, &e, ret, seeds});
    afterEpisode(std::move(e));
    if (run.stop != nullptr && run.stop->load() && n + 1 < run.episodes) {
      out.aborted = true;
      break;
    }
  }
  if (!out.aborted) endTask(run, out);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace uabs::learn
