// Association rule nearest: a GUE is served by the covering UABS nearest to it on the
// ground (horizontal distance), ties to the lower index: what a UABS can decide from
// positions alone, without measuring the link; it differs from best_snr where the LoS
// draws make a farther UABS's link the better one.

#include "association_support.hpp"

namespace uabs::env {

void associateNearest(std::vector<AgentState>& agents, std::vector<int>& server) {
  associateCovering(agents, server, [](const radio::LinkSample& l, const radio::LinkSample& best) {
    return l.horizontal_m < best.horizontal_m;
  });
}

AssociationRule nearestAssociation() {
  return {"nearest", "the covering UABS nearest on the ground, ties to the lower index", associateNearest};
}

}  // namespace uabs::env
