// `uabs live`: the online co-simulation (live.hpp, docs/live.md).

#include <iostream>

#include "commands.hpp"
#include "uabs/live/live.hpp"
#include "uabs/live/supervisor.hpp"

namespace uabs::cli {

void addLiveCommands(CLI::App& app, Action& action) {
  auto o = std::make_shared<live::LiveOptions>();
  auto state = std::make_shared<std::string>();
  auto seed = std::make_shared<long long>(0);
  auto* cmd = app.add_subcommand(
      "live", "online co-simulation: fly the UABS over one continuous SUMO simulation and learn from its windows");
  cmd->add_option("config", o->config_source,
                  "a preset name or JSON configuration (default: the state folder's, else urban-bologna if present, else urban)");
  cmd->add_option("--state,-s", *state, "state folder (checkpoints, windows, logs; created if missing)")->required();
  auto* sumocfg = cmd->add_option("--sumocfg", o->sumocfg, "launch this simulation (default: the configuration's scenario)");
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
  cmd->callback([&action, o, state, seed]() {
    action = [o, state, seed]() {
      live::LiveOptions opts = *o;
      opts.state = *state;
      opts.seed = static_cast<std::uint64_t>(*seed);
      opts.progress = &std::cerr;
      installStopHandlers();
      opts.stop = &stopFlag();
      // The work runs in a watched child: an abort inside embedded SUMO still ends the run
      // with run.jsonl's end line and status 2 (supervisor.hpp).
      return live::superviseLive(opts.state, [&opts] {
        const auto r = live::runLive(opts);
        std::cout << "live: " << r.windows_flown << " windows flown, " << r.windows_learned << " learned, "
                  << r.windows_skipped << " skipped this run; " << r.learned_total << " in the checkpoint; ended: " << r.end
                  << "\n";
        const bool fault = r.end == "sumo_failed" || r.end == "learner_failed" || r.end == "peer_protocol_error" ||
                           r.end == "other_scenario";
        return fault ? 2 : 0;
      });
    };
  });
}

}  // namespace uabs::cli
