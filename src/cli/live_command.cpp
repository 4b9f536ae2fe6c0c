// `uabs live`: the online co-simulation (live.hpp, docs/live.md).

#include <iostream>

#include "commands.hpp"
#include "uabs/core/error.hpp"
#include "uabs/dist/group.hpp"
#include "uabs/live/live.hpp"
#include "uabs/live/live_ranks.hpp"
#include "uabs/live/supervisor.hpp"

namespace uabs::cli {

void addLiveCommands(CLI::App& app, Action& action) {
  auto o = std::make_shared<live::LiveOptions>();
  auto state = std::make_shared<std::string>();
  auto seed = std::make_shared<long long>(0);
  auto ranks = std::make_shared<int>(1);
  auto* cmd = app.add_subcommand(
      "live", "online co-simulation: fly the UABS over one continuous SUMO simulation and learn from its windows");
  cmd->add_option("config", o->config_source,
                  "a preset name or JSON configuration (default: the state folder's, else urban-bologna if present, else urban)");
  cmd->add_option("--state,-s", *state, "state folder (checkpoints, windows, logs; created if missing)")->required();
  auto* sumocfg = cmd->add_option("--sumocfg", o->sumocfg,
                                  "launch this simulation (default: the configuration's scenario); over K ranks "
                                  "a.sumocfg,b.sumocfg gives one per rank, one gives the same to all (seed --seed + rank)");
  auto* connect = cmd->add_option("--connect", o->connect, "join a running sumo server as one of its TraCI clients (HOST:PORT)");
  sumocfg->excludes(connect);
  cmd->add_option("--client-order", o->client_order, "connect: this client's order in every step (TraCI setOrder)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--connect-timeout", o->connect_timeout_s,
                  "TraCI: keep trying a server that refuses the connection (not listening yet) for S s (default: connect: "
                  "2 s; launch: 30 s for the server to start)")
      ->type_name("S")
      ->check(CLI::Range(0.0, 3600.0));
  cmd->add_option("--step-timeout", o->step_timeout_s,
                  "TraCI: the longest wait for an answer of the server, to a step or to the handshake (default 30 s)")
      ->type_name("S")
      ->check(CLI::Range(0.1, 86400.0));
  cmd->add_option("--backend", o->backend, "launch: embedded (libsumo, default) or traci (a sumo server)");
  cmd->add_option("--num-clients", o->num_clients, "launch: TraCI clients of the server (uabs is client 1; others join)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--port", o->port, "launch over TraCI: the server's port (default: a free one, logged)")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--seed", *seed, "run seed: learners, actions, packets (and, launch, SUMO's --seed)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--windows,-W", o->windows,
                  "stop after this many windows of this run (a restart counts again from 0; overrides live.windows)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", o->overrides, "override a configuration key, e.g. --set live.window_steps=60")
      ->type_name("KEY=VALUE");
  cmd->add_option("--realtime", o->realtime, "pace the live loop at F x wall clock (1 = real time; 0 = unpaced)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--gui", o->gui, "watch it in sumo-gui: the UABS, its coverage disc and the covered vehicles");
  cmd->add_flag("--log-steps", o->log_steps, "also write live/steps.jsonl (per step, per vehicle)");
  cmd->add_option("--ranks", *ranks,
                  "run K simulations in this process as K ranks that share theta^0 at every window (serial mode of "
                  "mpirun -np K; state <state>/rank_<r>, --backend traci; docs/cluster.md)")
      ->check(CLI::Range(1, 256));
  cmd->callback([&action, o, state, seed, ranks]() {
    action = [o, state, seed, ranks]() {
      live::LiveOptions opts = *o;
      opts.state = *state;
      opts.seed = static_cast<std::uint64_t>(*seed);
      opts.progress = &std::cerr;
      installStopHandlers();
      opts.stop = &stopFlag();
      const dist::Launch launch = dist::launchFromEnvironment();
      const bool launched = launch.by_launcher && launch.size != 1;
      if (launched && *ranks > 1)
        throw ConfigError("--ranks", "", "a launcher started this process as one of several ranks (" +
                                             launch.variable + "): use mpirun -np K or --ranks K, not both");
      if (*ranks > 1) return live::runLiveSerialRanks(opts, *ranks);  // SUMO out of process: nothing to watch
      if (!launched) (void)live::rankOptions(opts, 0, 1, "");        // one .sumocfg for one rank
      const auto folder = launched && launch.rank >= 0 ? opts.state / ("rank_" + std::to_string(launch.rank)) : opts.state;
      // The work runs in a watched child: an abort inside embedded SUMO still ends the run
      // with run.jsonl's end line and status 2 (supervisor.hpp). Under a launcher MPI starts
      // in the child, which is the rank.
      return live::superviseLive(folder, [&opts, &launch, launched] {
        if (launched) return live::runLiveRank(opts, launch.rank, launch.size);
        const auto r = live::runLive(opts);
        std::cout << "live: " << r.windows_flown << " windows flown, " << r.windows_learned << " learned, "
                  << r.windows_skipped << " skipped this run; " << r.learned_total << " in the checkpoint; ended: " << r.end
                  << "\n";
        return live::liveExitStatus(r);
      });
    };
  });
}

}  // namespace uabs::cli
