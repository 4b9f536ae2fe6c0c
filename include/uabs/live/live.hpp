#pragma once
/// \file live.hpp
/// `uabs live`: the online co-simulation (docs/live.md). One continuous SUMO simulation,
/// started by uabs (embedded libsumo or a sumo / sumo-gui server over TraCI) or joined as
/// one TraCI client of a server that runs already, is never reloaded, rewound, paused or
/// changed by uabs. Every simulated second the UABS moves by the deployed policy and the
/// channel decides who is covered (eqs. (1)-(7)); consecutive windows of T steps are the
/// tasks: at the end of window i its recorded trace becomes task i, which a learner
/// thread, off the live loop's critical path, adapts on (N episodes of the replayed window
/// from the current initialisation), meta-updates and checkpoints; the live UABS then
/// flies the policy the learner hands over. Every other method runs on the same windows
/// (shadow evaluation), so their live packets are comparable on the very traffic that
/// happened.
///
/// State folder:
///   lock, live.json        flock of the running process; the run's settings and seeds
///   checkpoint.json, checkpoints/<v>/, store/   the learners (checkpoint.hpp), v = windows learned
///   windows/window-<w>.{uabstrace,json}   a window's trace and facts until it is learned
///   live/windows.jsonl     one line per window as flown (live packets, coverage, G, policy, lag)
///   live/tasks.jsonl       one line per window learned or skipped (every method's packets on it)
///   live/episodes.jsonl    the learners' episodes on the replayed windows
///   live/steps.jsonl       per step and vehicle, when asked for (--log-steps)
///   live/run.jsonl         one line per start and end of a run (where the stream resumed, why it ended)

#include <atomic>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uabs/traffic/live_traffic.hpp"

namespace uabs::live {

class RankExchange;  // live over ranks: the rounds of the shared initialisation (src/live/rank_exchange.hpp)

/// One rank of a live run over K ranks (live_ranks.hpp, docs/cluster.md): recorded in
/// live.json ("ranks"), checked on a restart.
struct RankInfo {
  int rank = 0;
  int ranks = 1;
  std::uint64_t base_seed = 0;  ///< --seed; this rank's seed is base_seed + rank
  std::string mode;             ///< "mpi" or "serial"
};

struct LiveOptions {
  std::filesystem::path state;
  std::string config_source;            ///< preset or JSON; empty = the state's, else urban-bologna / urban
  std::vector<std::string> overrides;   ///< --set key=value
  std::string sumocfg;                  ///< launch: the simulation; empty = the configuration's scenario
  std::string backend;                  ///< launch: "embedded" (default) or "traci"
  int num_clients = 1;                  ///< launch over TraCI: clients of the server (others join)
  int port = 0;                         ///< launch over TraCI: the server's port (0 = free)
  std::string connect;                  ///< "host:port": join a running server instead
  int client_order = 1;                 ///< connect: this client's order
  /// TraCI: how long a refused server is tried again (sumo.connect_timeout_s); none =
  /// connect: 2 s; launch: the configuration's (the server's start).
  std::optional<double> connect_timeout_s;
  /// TraCI: the longest wait for an answer (a step, the handshake; sumo.step_timeout_s).
  std::optional<double> step_timeout_s;
  std::uint64_t seed = 0;               ///< learner seed (and, launch, the SUMO seed's base)
  bool gui = false;                     ///< sumo-gui
  double realtime = 0.0;                ///< pace the live loop (1 = real time; 0 = unpaced)
  bool log_steps = false;
  int windows = -1;                     ///< overrides live.windows when >= 0
  std::ostream* progress = nullptr;
  const std::atomic<bool>* stop = nullptr;
  /// The simulation to fly over instead of SUMO (tests: scripted traffic), made with the
  /// seconds a launched simulation would warm up (live.warmup_s + the resumed stream's).
  /// Empty: SUMO as the options above ask.
  std::function<std::unique_ptr<traffic::LiveTraffic>(double warmup_s)> traffic;
  /// Over K > 1 ranks: this rank, and the rounds in which its learners share theta^0
  /// (requires live.synchronous); null / none when the run is alone.
  std::optional<RankInfo> rank;
  RankExchange* exchange = nullptr;
};

struct LiveResult {
  int windows_flown = 0;    ///< this run
  int windows_learned = 0;  ///< this run
  int windows_skipped = 0;  ///< this run (learner backlog)
  int learned_total = 0;    ///< in the checkpoint
  std::string end;          ///< why the run ended: windows, simulation_end, stopped, sumo_failed, peer_protocol_error, ...
};

/// Runs the live mode until the simulation ends, `windows` windows, a stop or a fault.
/// A fault of the simulation ends the run cleanly (result.end names it); a fault of the
/// state folder or the configuration throws.
LiveResult runLive(const LiveOptions& options);

}  // namespace uabs::live
