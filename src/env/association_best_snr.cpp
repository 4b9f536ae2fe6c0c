// Association rule best_snr: a GUE is served by the covering UABS with the highest SNR,
// ties to the lower index. Under fleet.channel = co_channel the SINR orders the UABS as the
// SNR does (SINR_u = P_u / (P_noise + P_total - P_u) grows with P_u), so the SNR is compared:
// exact, and the same choice.

#include "association_support.hpp"

namespace uabs::env {

void associateBestSnr(std::vector<AgentState>& agents, std::vector<int>& server) {
  associateCovering(agents, server,
                    [](const radio::LinkSample& l, const radio::LinkSample& best) { return l.snr_db > best.snr_db; });
}

AssociationRule bestSnrAssociation() {
  return {"best_snr", "the covering UABS with the highest SNR, ties to the lower index", associateBestSnr};
}

}  // namespace uabs::env
