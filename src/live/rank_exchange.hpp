#pragma once
// Internal to `uabs live` over several ranks (docs/cluster.md, "uabs live over ranks"): the
// rounds in which the ranks' learners replace every learning method's next initialisation
// theta^0 by the average over the ranks (dist::averageInRankOrder of an allGather, never
// MPI_Allreduce), so that every rank holds bit-identical theta^0 after each window. Only the
// theta^0 vectors travel: no experience leaves its rank.
//
// A round's message: [status, window, rank (in the first group), theta^0 of each method...].
//   status 1  "here, with window w": the rank learned its window w and contributes
//   status 2  "leaving": its run ended (or failed); after this round it is out of the group
// Rounds are synchronous by window index: in every round, the contributors whose window is
// the smallest among the contributors average among themselves and go on; a contributor
// with a larger window (it is ahead: a window of its was too short to learn, or a restart
// left it one window further) takes part in the next round again with the same message.
// A round with a leaver ends with Group::split: the others go on in a smaller group.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fleet_set.hpp"
#include "learner_set.hpp"
#include "uabs/core/config_fields.hpp"
#include "uabs/dist/group.hpp"

namespace uabs::live {

class RankExchange {
 public:
  /// `group`: every rank of the run (size > 1), held until the last rank left.
  explicit RankExchange(std::unique_ptr<dist::Group> group);
  ~RankExchange();
  RankExchange(const RankExchange&) = delete;
  RankExchange& operator=(const RankExchange&) = delete;

  int rank() const noexcept { return rank_; }    ///< in the first group (the launcher's rank)
  int ranks() const noexcept { return ranks_; }  ///< the first group's size
  std::string describe() const { return describe_; }

  /// The learner thread, once window `window`'s learning is done: every learning method's
  /// next initialisation replaced by the average over the ranks of this window. Returns the
  /// round's record for the logs: {"window", "ranks" (averaged, in order), "theta0" {method:
  /// hash}, "bytes_sent" (this rank, these rounds), "bytes_total", "rounds", "left"}; the
  /// learner adds "seconds", the call's wall time.
  config::Json exchange(int window, LearnerSet& set);
  /// The same for a fleet: every kept initialisation of every learning method (independent:
  /// one per UABS, "<method>/uabs_<u>" in the record; pooled and federated: one, "<method>"),
  /// averaged over the ranks of this window.
  config::Json exchange(int window, FleetSet& set);
  /// Leaves the group (one round with status 2, then the split). Idempotent; after it,
  /// exchange() averages over this rank alone.
  void leave() noexcept;

 private:
  struct Round {
    std::vector<Eigen::VectorXd> messages;  ///< in group order
    std::vector<int> left;                  ///< first-group ranks that left in this round
  };
  /// One initialisation that travels: its name in the record, and where it goes back.
  struct Carried {
    std::string name;
    Eigen::VectorXd theta;
    std::function<void(const Eigen::VectorXd&)> replace;
  };
  Round gather(const Eigen::VectorXd& mine, bool leaving);
  config::Json exchangeCarried(int window, const std::vector<Carried>& carried);

  std::unique_ptr<dist::Group> group_;  ///< null once this rank left
  int rank_ = 0;
  int ranks_ = 1;
  std::string describe_;
  std::uint64_t bytes_total_ = 0;
};

}  // namespace uabs::live
