#pragma once
/// \file world.hpp
/// One world step for a fleet of U >= 1 UABS over one traffic source, as small functions
/// over plain state. U = 1 is the paper's MDP (Section II-A) and UabsEnv's step exactly.
///
/// stepWorld(a_0[t], ..., a_{U-1}[t]):
///   1. every UABS moves by eq. (2), in index order;      moveAgents()
///      a move closer than fleet.min_separation to
///      another UABS becomes hover
///   2. the traffic advances once, to t + 1               TrafficSource::step()
///   3. every UABS's link to every active GUE,            linkAgent()
///      eq. (5)-(7) and (1) in the channel model;
///      co_channel: SINR and coverage by SINR             applyCoChannel()
///   4. which UABS serves which GUE                       fleet.association (association.hpp)
///   5. every active GUE makes its packet (p_msg)         radio::PacketScheduler::draw()
///   6. every UABS receives at most its C_max packets     rewardAgent()
///      of the GUEs it serves: r_u[t], eq. (3)
///
/// Random draws. The LoS draws come from `channel_rng` in agent-major order (UABS 0's
/// links in frame order, then UABS 1's, ...), the packets from `packet_rng`: one draw per
/// GUE in frame order (a GUE makes one packet whatever the number of UABS), then the C_max
/// picks of UABS 0, 1, ... in turn. For U = 1 these are the single-UABS draws in their
/// order; for U > 1 the other UABS's draws interleave with UABS 0's, so UABS 0 does not see
/// the draws it would see alone (docs/model.md, "Fleet"). The separation rule, the
/// co-channel SINR and the association draw nothing.

#include <cstdint>
#include <span>
#include <vector>

#include "uabs/core/geometry.hpp"
#include "uabs/core/rng.hpp"
#include "uabs/env/association.hpp"
#include "uabs/env/task.hpp"
#include "uabs/radio/channel_model.hpp"
#include "uabs/radio/packets.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::env {

/// One UABS at step t. The vectors are indexed like the active GUEs (the traffic's frame).
struct AgentState {
  Vec2 position = Vec2::Zero();          ///< p_u[t]
  int c_max = -1;                        ///< its C_max (eq. (3)); -1: the scheduler's (the task's)
  bool held = false;                     ///< its last move became hover (fleet.min_separation)
  std::vector<radio::LinkSample> links;  ///< its link to each GUE (coverage in links[g].covered, SINR in sinr_db)
  std::vector<std::uint8_t> served;      ///< 1: this UABS serves GUE g (association)
  radio::PacketStep packets;             ///< made: every GUE's; received: from this UABS's; r = received_count
};

/// The world at step t: the fleet, the association and the random streams.
struct WorldState {
  int t = 0;
  std::vector<AgentState> agents;   ///< U entries, in index order
  std::vector<int> server;          ///< per GUE: the UABS serving it, -1 for none
  std::vector<std::uint8_t> made;   ///< per GUE: made a packet at t
  int separation_hovers = 0;        ///< moves of the last step that became hover (fleet.min_separation)
  Rng channel_rng;                  ///< LoS draws
  Rng packet_rng;                   ///< packet draws and the C_max picks
};

/// What a world step reads but does not change (the scheduler only reuses its scratch).
/// The fleet's settings are params.fleet; `associate` is its rule, looked up once.
struct WorldModel {
  const TaskParams& params;
  const radio::ChannelModel& channel;
  radio::PacketScheduler& scheduler;
  AssociateFn associate = associateBestSnr;
};

/// t = 0: UABS u at starts[u] with C_max c_max[u], no links or packets;
/// channel_rng = deriveSeed(env_seed, 1), packet_rng = deriveSeed(env_seed, 2).
void resetWorld(WorldState& w, const std::vector<Vec2>& starts, const std::vector<int>& c_max, std::uint64_t env_seed);

/// The separation rule for one move: UABS u's move to `to` keeps fleet.min_separation
/// when `to` is at least `min_separation` from every other UABS's position (positions[v],
/// v != u). moveAgents turns a move that does not keep it into hover; the fleet reference
/// policies (learn/fleet_references.hpp) use it to choose only moves that are kept.
bool keepsSeparation(std::span<const Vec2> positions, std::size_t u, const Vec2& to, double min_separation);

/// eq. (2) for every UABS in index order, with the separation rule: UABS u's move becomes
/// hover when it would end closer than `min_separation` to another UABS (UABS 0..u-1 where
/// they have moved to, u+1..U-1 where they are). If the UABS were at least that far apart
/// before, they are after. Returns the number of moves that became hover; sets `held`.
int moveAgents(std::vector<AgentState>& agents, std::span<const int> actions, const TaskParams& params,
               double min_separation);

/// The links of one UABS to every GUE of `frame`, in frame order: one model call each.
void linkAgent(AgentState& a, const traffic::VehicleFrame& frame, double altitude_m,
               const radio::ChannelModel& channel, Rng& rng);

/// fleet.channel = co_channel: every UABS transmits on one band, so at GUE g the other
/// UABS's received power is interference:
///   SINR_{u,g} = P_{u,g} / (P_noise + sum_{v != u} P_{v,g}),  P_{v,g} = P_tx + G_tx + G_rx - L_{v,g}
/// (eq. (6)-(7) with UABS v's own link, its LoS draw included), in dB
///   SINR_{u,g} = SNR_{u,g} - 10 log10(1 + sum_{v != u} 10^(SNR_{v,g} / 10)),
/// and coverage is SINR >= SNR_th (eq. (1) with SINR for SNR). Sets every link's sinr_db
/// and covered; snr_db keeps the SNR. Draws nothing.
void applyCoChannel(std::vector<AgentState>& agents, double snr_threshold_db);

/// eq. (3) for one UABS: of the packets `made`, those of the GUEs it serves can be
/// delivered; it receives at most its C_max of them (random picks from `rng` when more are).
void rewardAgent(AgentState& a, const std::vector<std::uint8_t>& made, radio::PacketScheduler& scheduler, Rng& rng);

/// One world step (the list above); actions[u] is a_u[t], one per UABS.
void stepWorld(WorldState& w, std::span<const int> actions, const WorldModel& model, traffic::TrafficSource& traffic);

/// sum_u r_u[t]: the packets the fleet received at the last step.
int fleetPackets(const WorldState& w) noexcept;

}  // namespace uabs::env
