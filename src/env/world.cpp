#include "uabs/env/world.hpp"

#include "uabs/core/error.hpp"
#include "uabs/env/action.hpp"

namespace uabs::env {

void resetWorld(WorldState& w, const std::vector<Vec2>& starts, std::uint64_t env_seed) {
  w.channel_rng.reseed(deriveSeed(env_seed, 1));
  w.packet_rng.reseed(deriveSeed(env_seed, 2));
  w.t = 0;
  w.agents.resize(starts.size());
  for (std::size_t u = 0; u < starts.size(); ++u) {
    AgentState& a = w.agents[u];
    a.position = starts[u];
    a.links.clear();
    a.served.clear();
    a.packets.made.clear();
    a.packets.received.clear();
    a.packets.deliverable = 0;
    a.packets.received_count = 0;
  }
  w.server.clear();
  w.made.clear();
}

// eq. (2): p_u[t+1] = f(p_u[t], a[t])
void moveAgent(AgentState& a, int action, const TaskParams& p) {
  a.position = moveUabs(a.position, action, p.uabs.speed_mps, p.step_s, p.uabs.diagonal, p.area);
}

void linkAgent(AgentState& a, const traffic::VehicleFrame& frame, double altitude_m,
               const radio::ChannelModel& channel, Rng& rng) {
  a.links.resize(frame.size());
  for (std::size_t g = 0; g < frame.size(); ++g) a.links[g] = channel.link(a.position, altitude_m, frame[g].position, rng);
}

void associateBestSnr(std::vector<AgentState>& agents, std::vector<int>& server) {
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
      // Covered (eq. (1)) and strictly better: a tie keeps the lower index.
      if (l.covered && (best < 0 || l.snr_db > agents[static_cast<std::size_t>(best)].links[g].snr_db))
        best = static_cast<int>(u);
    }
    server[g] = best;
    if (best >= 0) agents[static_cast<std::size_t>(best)].served[g] = 1;
  }
}

// eq. (3): r_u = min(C_max, sum over the GUEs u serves of r_g)
void rewardAgent(AgentState& a, const std::vector<std::uint8_t>& made, radio::PacketScheduler& scheduler, Rng& rng) {
  a.packets.made = made;
  scheduler.receive(a.served, rng, a.packets);
}

void stepWorld(WorldState& w, std::span<const int> actions, const WorldModel& m, traffic::TrafficSource& traffic) {
  if (actions.size() != w.agents.size()) throw Error("UABS environment: one action per UABS expected");
  for (const int a : actions)
    if (a < 0 || a >= kNumActions) throw Error("UABS environment: action out of range");
  // eq. (2): p_u[t+1] = f(p_u[t], a[t]) for every UABS; p[t+1] from the traffic, once.
  for (std::size_t u = 0; u < actions.size(); ++u) moveAgent(w.agents[u], actions[u], m.params);
  traffic.step();
  ++w.t;
  const auto& frame = traffic.vehicles();
  for (auto& a : w.agents) linkAgent(a, frame, m.params.uabs.altitude_m, m.channel, w.channel_rng);
  associateBestSnr(w.agents, w.server);
  m.scheduler.draw(frame.size(), w.packet_rng, w.made);
  for (auto& a : w.agents) rewardAgent(a, w.made, m.scheduler, w.packet_rng);
}

int fleetPackets(const WorldState& w) noexcept {
  int sum = 0;
  for (const auto& a : w.agents) sum += a.packets.received_count;
  return sum;
}

}  // namespace uabs::env
