// uabs: learns UABS trajectories over road traffic with continual meta-RL (CoMPS).

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <iostream>

#include "commands.hpp"
#include "uabs/core/error.hpp"

namespace uabs::cli {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) { g_stop.store(true); }
}  // namespace

const std::atomic<bool>& stopFlag() { return g_stop; }

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  // Restart interrupted reads: a signal that arrives while a TraCI step waits for the
  // server must not break the connection mid-message (the step completes, then the loop
  // sees the flag and closes the connection cleanly, so other clients go on).
  sa.sa_flags = SA_RESTART;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace uabs::cli

int main(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("uabs");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");

  CLI::App app{"uabs: UABS trajectory design over SUMO traffic with continual meta-RL (CoMPS)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "uabs 0.1.0");
  uabs::cli::Action action;
  uabs::cli::addExperimentCommands(app, action);
  uabs::cli::addInfoCommands(app, action);
  uabs::cli::addServeCommands(app, action);
  uabs::cli::addLiveCommands(app, action);
  uabs::cli::addInspectCommands(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return action ? action() : 0;
  } catch (const uabs::Error& e) {
    spdlog::error("{}", e.what());
    return 1;
  } catch (const std::exception& e) {
    spdlog::error("unexpected error: {}", e.what());
    return 1;
  }
}
