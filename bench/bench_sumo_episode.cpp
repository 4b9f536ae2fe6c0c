// Whole-episode timing of the SUMO traffic sources (driven by bench/sumo_bench.sh, which
// also times the plain `sumo` binary and Python traci on the same arguments).
//
//   bench_sumo_episode --sumocfg F --only NAME [--steps 300] [--out DIR] [--seed 42]
//                      [--penetration 1] [--ground-users G]
//   bench_sumo_episode --sumocfg F --print-args   the SUMO arguments, NUL-separated
//
// NAME: embedded_cold | embedded_warm | traci_cold | traci_warm | record | replay.
// Prints "<NAME> <wall seconds> <cpu seconds> <vehicle-steps>" for one episode. An episode
// = reset (start or Simulation::load) + `steps` steps reading every ground user's position.
// "cold" includes starting SUMO (and closing it); "warm" is a reset by load of a running
// simulation (after one untimed episode), as an env's later episodes are. CPU = this
// process (user + system) plus, for TraCI, the sumo server's (from /proc/<pid>/stat).

#include <algorithm>
#include <chrono>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>
#include <string>
#include <vector>

#include "uabs/core/error.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

using namespace uabs::traffic;

namespace {

struct Options {
  std::string sumocfg;
  std::string out;
  int steps = 300;
  std::string only;
  std::uint32_t seed = 42;
  double penetration = 1.0;
  int ground_users = 0;  // > 0: a synthetic task of this many ground users (background: the scenario)
  bool print_args = false;
};

double selfCpu() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// user + system seconds of another process, 0 if unknown.
double processCpu(int pid) {
  if (pid <= 0) return 0.0;
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int k = 3; k <= 15 && rest >> field; ++k) {
    if (k == 14) utime = std::stod(field);
    if (k == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

struct Clock {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  double cpu = selfCpu();
  double server = 0.0;
};

std::size_t episode(TrafficSource& s, int steps) {
  std::size_t n = 0;
  s.reset(0);
  n += s.vehicles().size();
  for (int k = 0; k < steps; ++k) {
    s.step();
    for (const auto& v : s.vehicles()) n += v.position.x() > -1e300 ? 1 : 0;  // touch every position
  }
  return n;
}

void report(const std::string& name, const Clock& start, double server_cpu, std::size_t vehicle_steps) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start.wall).count();
  const double cpu = selfCpu() - start.cpu + server_cpu;
  std::printf("%s %.5f %.5f %zu\n", name.c_str(), wall, cpu, vehicle_steps);
  std::fflush(stdout);
}

SumoTrafficConfig configFor(const Options& o, SumoBackend backend) {
  SumoTrafficConfig c;
  c.sumo.sumocfg = o.sumocfg;
  c.sumo.backend = backend;
  c.sumo.output_dir = o.out;
  c.sumo_seed = o.seed;
  c.penetration_rate = o.penetration;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"bench_sumo_episode: one episode over SUMO, or SUMO alone"};
  app.add_option("--sumocfg", o.sumocfg, "the scenario")->required();
  app.add_option("--out", o.out, "SUMO's output folder");
  app.add_option("--steps", o.steps, "steps of the episode");
  app.add_option("--only", o.only, "which loop to time");
  app.add_option("--seed", o.seed, "SUMO's seed");
  app.add_option("--penetration", o.penetration, "ground users among the vehicles");
  app.add_option("--ground-users", o.ground_users, "> 0: a synthetic task of this many ground users");
  app.add_flag("--print-args", o.print_args, "print SUMO's arguments (NUL-separated) and exit");
  CLI11_PARSE(app, argc, argv);
  try {
    if (o.print_args) {
      SumoTraffic s(configFor(o, SumoBackend::Embedded));
      s.reset(0);
      for (const auto& arg : s.arguments()) std::fwrite(arg.c_str(), 1, arg.size() + 1, stdout);
      return 0;
    }
    std::vector<SyntheticTask> tasks;
    if (o.ground_users > 0) {
      SumoConfig sumo;
      sumo.sumocfg = o.sumocfg;
      sumo.output_dir = o.out;
      SyntheticDemandConfig d;
      d.g_min = d.g_max = o.ground_users;
      d.depart_max_step = 30;
      d.routes_inside_area = false;
      tasks = generateSyntheticTasks(sumo, d, 1, 1);
    }
    auto make = [&](SumoBackend backend) {
      auto c = configFor(o, backend);
      if (!tasks.empty()) c = synthesizedTaskConfig(c, tasks.front());
      return c;
    };
    const SumoBackend backend = o.only.rfind("traci", 0) == 0 ? SumoBackend::Traci : SumoBackend::Embedded;
    if (o.only == "embedded_cold" || o.only == "traci_cold") {
      const Clock start;
      SumoTraffic s(make(backend));
      const std::size_t n = episode(s, o.steps);
      const double server = processCpu(s.serverPid());
      s.close();
      report(o.only, start, server, n);
    } else if (o.only == "embedded_warm" || o.only == "traci_warm") {
      SumoTraffic s(make(backend));
      episode(s, o.steps);
      const double server0 = processCpu(s.serverPid());
      const Clock start;
      const std::size_t n = episode(s, o.steps);
      report(o.only, start, processCpu(s.serverPid()) - server0, n);
    } else if (o.only == "record" || o.only == "replay") {
      auto c = make(SumoBackend::Embedded);
      c.mode = TrafficMode::Replay;
      auto source = makeSumoTraffic(c, o.steps);
      if (o.only == "replay") episode(*source, o.steps);  // records
      const Clock start;
      const std::size_t n = episode(*source, o.steps);
      report(o.only, start, 0.0, n);
    } else {
      std::cerr << "bench_sumo_episode: --only needs embedded_cold, embedded_warm, traci_cold, traci_warm, record or replay\n";
      return 2;
    }
  } catch (const uabs::Error& e) {
    std::cerr << "bench_sumo_episode: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
