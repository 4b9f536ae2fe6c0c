#pragma once
// What every association rule does around its choice: check the links, clear `served`,
// and record the chosen server of each GUE.

#include <vector>

#include "uabs/core/error.hpp"
#include "uabs/env/world.hpp"

namespace uabs::env {

/// Serves every GUE g by better(agents, g, best, u)'s winner among the UABS that cover
/// it, visiting u in index order (a tie keeps the lower index when `better` is strict).
template <class Better>
void associateCovering(std::vector<AgentState>& agents, std::vector<int>& server, Better better) {
  const std::size_t n = agents.empty() ? 0 : agents.front().links.size();
  server.assign(n, -1);
  for (auto& a : agents) {
    if (a.links.size() != n) throw Error("association: the UABS see different numbers of ground users");
    a.served.assign(n, 0);
  }
  for (std::size_t g = 0; g < n; ++g) {
    int best = -1;
    for (std::size_t u = 0; u < agents.size(); ++u) {
      const radio::LinkSample& l = agents[u].links[g];
      if (l.covered && (best < 0 || better(l, agents[static_cast<std::size_t>(best)].links[g])))
        best = static_cast<int>(u);
    }
    server[g] = best;
    if (best >= 0) agents[static_cast<std::size_t>(best)].served[g] = 1;
  }
}

}  // namespace uabs::env
