#include "uabs/env/world.hpp"

#include <cmath>

#include "uabs/core/error.hpp"
#include "uabs/env/action.hpp"

namespace uabs::env {

void resetWorld(WorldState& w, const std::vector<Vec2>& starts, const std::vector<int>& c_max, std::uint64_t env_seed) {
  if (c_max.size() != starts.size()) throw Error("world: one C_max per UABS expected");
  w.channel_rng.reseed(deriveSeed(env_seed, 1));
  w.packet_rng.reseed(deriveSeed(env_seed, 2));
  w.t = 0;
  w.separation_hovers = 0;
  w.agents.resize(starts.size());
  for (std::size_t u = 0; u < starts.size(); ++u) {
    AgentState& a = w.agents[u];
    a.position = starts[u];
    a.c_max = c_max[u];
    a.held = false;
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

bool keepsSeparation(std::span<const Vec2> positions, std::size_t u, const Vec2& to, double min_separation) {
  for (std::size_t v = 0; v < positions.size(); ++v)
    if (v != u && (to - positions[v]).norm() < min_separation) return false;
  return true;
}

// eq. (2): p_u[t+1] = f(p_u[t], a[t]) per UABS (moveUabs), with the separation rule
int moveAgents(std::vector<AgentState>& agents, std::span<const int> actions, const TaskParams& p,
               double min_separation) {
  thread_local std::vector<Vec2> positions;  // UABS 0..u-1 where they have moved to, the others where they are
  positions.resize(agents.size());
  for (std::size_t u = 0; u < agents.size(); ++u) positions[u] = agents[u].position;
  int hovers = 0;
  for (std::size_t u = 0; u < agents.size(); ++u) {
    AgentState& a = agents[u];
    a.held = false;
    const Vec2 to = moveUabs(a.position, actions[u], p.uabs.speed_mps, p.step_s, p.uabs.diagonal, p.area);
    if (to != a.position && !keepsSeparation(positions, u, to, min_separation)) {
      a.held = true;  // the move becomes hover (action 0): the UABS stays where it is
      ++hovers;
    } else {
      a.position = to;
      positions[u] = to;
    }
  }
  return hovers;
}

void linkAgent(AgentState& a, const traffic::VehicleFrame& frame, double altitude_m,
               const radio::ChannelModel& channel, Rng& rng) {
  a.links.resize(frame.size());
  for (std::size_t g = 0; g < frame.size(); ++g) {
    radio::LinkSample& l = a.links[g];
    l = channel.link(a.position, altitude_m, frame[g].position, rng);
    l.sinr_db = l.snr_db;  // no interference (orthogonal bands, or one UABS)
  }
}

void applyCoChannel(std::vector<AgentState>& agents, double snr_threshold_db) {
  if (agents.size() < 2) return;  // one UABS: SINR = SNR
  const std::size_t n = agents.front().links.size();
  std::vector<double> relative(agents.size());  // P_{v,g} / P_noise = 10^(SNR_{v,g} / 10)
  for (std::size_t g = 0; g < n; ++g) {
    for (std::size_t v = 0; v < agents.size(); ++v) relative[v] = std::pow(10.0, agents[v].links[g].snr_db / 10.0);
    for (std::size_t u = 0; u < agents.size(); ++u) {
      double interference = 0.0;  // sum over v != u of P_{v,g} / P_noise
      for (std::size_t v = 0; v < agents.size(); ++v)
        if (v != u) interference += relative[v];
      radio::LinkSample& l = agents[u].links[g];
      l.sinr_db = l.snr_db - 10.0 * std::log10(1.0 + interference);
      l.covered = radio::covered(l.sinr_db, snr_threshold_db);  // eq. (1) with SINR
    }
  }
}

// eq. (3): r_u = min(C_max,u, sum over the GUEs u serves of r_g)
void rewardAgent(AgentState& a, const std::vector<std::uint8_t>& made, radio::PacketScheduler& scheduler, Rng& rng) {
  a.packets.made = made;
  scheduler.receive(a.served, a.c_max < 0 ? scheduler.cMax() : a.c_max, rng, a.packets);
}

void stepWorld(WorldState& w, std::span<const int> actions, const WorldModel& m, traffic::TrafficSource& traffic) {
  if (actions.size() != w.agents.size()) throw Error("UABS environment: one action per UABS expected");
  for (const int a : actions)
    if (a < 0 || a >= kNumActions) throw Error("UABS environment: action out of range");
  const FleetConfig& fleet = m.params.fleet;
  // eq. (2): p_u[t+1] = f(p_u[t], a[t]) for every UABS; p[t+1] from the traffic, once.
  w.separation_hovers = moveAgents(w.agents, actions, m.params, fleet.min_separation);
  traffic.step();
  ++w.t;
  const auto& frame = traffic.vehicles();
  for (auto& a : w.agents) linkAgent(a, frame, m.params.uabs.altitude_m, m.channel, w.channel_rng);
  if (fleet.channel == FleetChannel::CoChannel) applyCoChannel(w.agents, m.channel.config().snr_threshold_db);
  m.associate(w.agents, w.server);
  m.scheduler.draw(frame.size(), w.packet_rng, w.made);
  for (auto& a : w.agents) rewardAgent(a, w.made, m.scheduler, w.packet_rng);
}

int fleetPackets(const WorldState& w) noexcept {
  int sum = 0;
  for (const auto& a : w.agents) sum += a.packets.received_count;
  return sum;
}

}  // namespace uabs::env
