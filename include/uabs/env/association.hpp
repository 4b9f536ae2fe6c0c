#pragma once
/// \file association.hpp
/// The association rules of a fleet (`fleet.association`): which UABS serves which GUE at
/// a step, from every UABS's links. A rule is one source file (src/env/association_<name>.cpp)
/// defining `AssociationRule f()` plus one line `UABS_ASSOCIATION(f)` in
/// src/env/associations.def. Every rule serves a GUE by at most one UABS, and only by one
/// whose link covers it (eq. (1), or SINR >= SNR_th under fleet.channel = co_channel); for
/// U = 1 every rule serves every covered GUE by the one UABS: the paper.
///
///   best_snr  the covering UABS with the highest SNR, ties to the lower index
///   nearest   the covering UABS nearest on the ground (horizontal distance), ties to the
///             lower index

#include <string>
#include <string_view>
#include <vector>

namespace uabs::env {

struct AgentState;  // world.hpp

/// Fills `server` (per GUE: the UABS serving it, -1 for none) and every agent's `served`
/// from the agents' links (all of the same length, the traffic's frame).
using AssociateFn = void (*)(std::vector<AgentState>& agents, std::vector<int>& server);

struct AssociationRule {
  std::string name;  ///< the `fleet.association` value
  std::string doc;   ///< one line for `uabs config --describe` and docs/model.md
  AssociateFn associate = nullptr;
};

/// Every rule of this build, in associations.def's order.
const std::vector<AssociationRule>& associationRegistry();

/// The rule called `name`, or nullptr.
const AssociationRule* findAssociation(std::string_view name);

/// "best_snr, nearest" for messages.
std::string associationNames();

/// The rule best_snr (see above), callable directly.
void associateBestSnr(std::vector<AgentState>& agents, std::vector<int>& server);

/// The rule nearest (see above), callable directly.
void associateNearest(std::vector<AgentState>& agents, std::vector<int>& server);

}  // namespace uabs::env
