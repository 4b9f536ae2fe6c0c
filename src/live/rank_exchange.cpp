// The live mode's rounds over ranks (rank_exchange.hpp).
#include "rank_exchange.hpp"

#include <algorithm>
#include <climits>
#include <spdlog/spdlog.h>

#include "uabs/core/error.hpp"
#include "uabs/dist/reduce.hpp"

namespace uabs::live {

using config::Json;

namespace {

constexpr double kHere = 1.0;
constexpr double kLeaving = 2.0;
constexpr Eigen::Index kHeader = 3;  ///< status, window, first-group rank

std::string rankList(const std::vector<int>& ranks) {
  std::string out;
  for (int r : ranks) out += (out.empty() ? "" : ", ") + std::to_string(r);
  return out;
}

}  // namespace

RankExchange::RankExchange(std::unique_ptr<dist::Group> group)
    : group_(std::move(group)), rank_(group_->rank()), ranks_(group_->size()), describe_(group_->describe()) {}

RankExchange::~RankExchange() { leave(); }

RankExchange::Round RankExchange::gather(const Eigen::VectorXd& mine, bool leaving) {
  Round round;
  const std::uint64_t before = group_->bytesSent();
  round.messages = group_->allGatherAny(mine);
  bytes_total_ += group_->bytesSent() - before;
  for (const auto& m : round.messages) {
    if (m.size() < kHeader) throw Error("live over ranks: a round's message of " + std::to_string(m.size()) + " doubles");
    if (m[0] == kLeaving) round.left.push_back(static_cast<int>(m[2]));
  }
  if (round.left.empty()) return round;
  group_ = group_->split(!leaving);  // a collective of every rank of this round
  if (group_)
    spdlog::info("live: rank {}: rank(s) {} left; {} rank(s) go on", rank_, rankList(round.left), group_->size());
  return round;
}

/// The learning methods that carry a next initialisation, and those vectors, in set order.
Json RankExchange::exchange(int window, LearnerSet& set) {
  std::vector<Carried> carried;
  for (std::size_t k = 0; k < set.size(); ++k) {
    if (!set.learns(k)) continue;
    auto theta = set.at(k).nextInitialisation();
    if (!theta) continue;  // conventional RL: a fresh initialisation every window, nothing to share
    learn::Method& m = set.at(k);
    carried.push_back({m.name(), std::move(*theta), [&m](const Eigen::VectorXd& t) { m.replaceNextInitialisation(t); }});
  }
  return exchangeCarried(window, carried);
}

Json RankExchange::exchange(int window, FleetSet& set) {
  std::vector<Carried> carried;
  for (std::size_t k = 0; k < set.size(); ++k) {
    learn::FleetLearner& m = set.at(k);
    if (!m.learns()) continue;
    for (int j = 0; j < m.initialisations(); ++j) {
      Eigen::VectorXd theta = m.nextInitialisation(j);  // learner j's: independent UABS j's, else the shared one
      if (theta.size() == 0) continue;  // conventional RL: nothing kept
      const std::string name = m.initialisations() > 1 ? m.method() + "/uabs_" + std::to_string(j) : m.method();
      carried.push_back({name, std::move(theta), [&m, j](const Eigen::VectorXd& t) { m.replaceInitialisation(j, t); }});
    }
  }
  return exchangeCarried(window, carried);
}

Json RankExchange::exchangeCarried(int window, const std::vector<Carried>& carried) {
  Eigen::Index length = kHeader;
  for (const auto& c : carried) length += c.theta.size();
  Eigen::VectorXd mine(length);
  mine.head(kHeader) << kHere, static_cast<double>(window), static_cast<double>(rank_);
  for (Eigen::Index at = kHeader; const auto& c : carried) {
    mine.segment(at, c.theta.size()) = c.theta;
    at += c.theta.size();
  }
  const std::uint64_t bytes_before = bytes_total_;
  std::vector<int> left, averaged;
  std::vector<Eigen::VectorXd> by_rank;
  int rounds = 0;
  while (by_rank.empty()) {
    if (!group_) {  // this rank left already: its own vector
      by_rank.push_back(mine.tail(length - kHeader));
      averaged.push_back(rank_);
      break;
    }
    Round round = gather(mine, false);
    ++rounds;
    left.insert(left.end(), round.left.begin(), round.left.end());
    double lowest = INT_MAX;
    for (const auto& m : round.messages)
      if (m[0] == kHere) lowest = std::min(lowest, m[1]);
    if (lowest != static_cast<double>(window)) continue;  // ahead of a rank: the next round again
    for (const auto& m : round.messages) {
      if (m[0] != kHere || m[1] != lowest) continue;
      if (m.size() != length)
        throw Error("live over ranks, window " + std::to_string(window) + ": rank " + std::to_string(int(m[2])) +
                    " shares " + std::to_string(m.size() - kHeader) + " parameters, rank " + std::to_string(rank_) +
                    " " + std::to_string(length - kHeader) + " (every rank must run the same methods and network)");
      by_rank.push_back(m.tail(length - kHeader));
      averaged.push_back(static_cast<int>(m[2]));
    }
  }
  const Eigen::VectorXd average = dist::averageInRankOrder(by_rank);
  Json hashes = Json::object();
  Eigen::Index at = 0;
  for (const auto& c : carried) {
    const Eigen::VectorXd theta = average.segment(at, c.theta.size());
    at += c.theta.size();
    c.replace(theta);
    hashes[c.name] = dist::hashText(dist::parameterHash(theta));
  }
  return Json{{"window", window},       {"ranks", averaged},         {"theta0", hashes},
              {"bytes_sent", bytes_total_ - bytes_before}, {"bytes_total", bytes_total_}, {"rounds", rounds},
              {"left", left}};
}

void RankExchange::leave() noexcept {
  if (!group_) return;
  try {
    Eigen::VectorXd mine(kHeader);
    mine << kLeaving, -1.0, static_cast<double>(rank_);
    gather(mine, true);
    spdlog::info("live: rank {} of {} left the group", rank_, ranks_);
  } catch (const std::exception& e) {
    spdlog::error("live: rank {} could not leave the group cleanly: {}", rank_, e.what());
  }
  group_.reset();
}

}  // namespace uabs::live
