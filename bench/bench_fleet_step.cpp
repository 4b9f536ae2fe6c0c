// Whole-episode timing of the fleet loop: SUMO stepping (libsumo) plus the fleet's world
// step with U UABS flying a reference policy (driven by bench/fleet_bench.sh, which also
// times the plain `sumo` binary on the same arguments).
//
//   bench_fleet_step --sumocfg F --uabs U [--policy random|greedy|...] [--steps 300]
//                    [--out DIR] [--seed 42] [--penetration 1] [--ground-users G]
//   bench_fleet_step --sumocfg F --print-args [--ground-users G]   SUMO's arguments, NUL-separated
//
// Prints "fleet <U> <wall s> <cpu s> <vehicle-steps> <fleet packets> <loop wall s>
// <loop cpu s> <sumo wall s> <sumo cpu s>" for one cold episode: the first two for start
// SUMO + `steps` steps + close (as the plain binary's run and bench_sumo_episode's
// embedded_cold), the loop's for the `steps` steps alone, SUMO's for the time inside its
// step() during them (the loop less SUMO's is the world step, the encoder and the policy). U = 0 is the same loop without the world step
// (SUMO stepping and reading every ground user's position). The task is the urban
// preset's (radio, altitude, speed, C_max, p_msg, encoder) over a 1500 m x 900 m area
// centred in the net; UABS 0 starts at its centre, UABS 1..U-1 drawn as
// tasks::placeFleet draws them (env::drawOtherStarts, fleet.min_separation apart). Each
// step encodes every UABS's state and asks the policy, as env::runFleetEpisode does.

#include <chrono>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <ctime>
#include <vector>

#include "uabs/core/error.hpp"
#include "uabs/env/fleet_episode.hpp"
#include "uabs/learn/fleet_references.hpp"
#include "uabs/runner/experiment_config.hpp"
#include "uabs/traffic/sumo_task_stream.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

using namespace uabs;

namespace {

struct Options {
  std::string sumocfg;
  std::string out;
  int steps = 300;
  int uabs = 1;
  std::string policy = "random";
  std::uint32_t seed = 42;
  double penetration = 1.0;
  int ground_users = 0;  // > 0: a synthetic task of this many ground users (background: the scenario)
  bool print_args = false;
};

/// Wall and CPU (this process: user + system) seconds since construction.
struct Stopwatch {
  static double cpuNow() {
    timespec ts{};
    ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  double cpu0 = cpuNow();
  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); }
  double cpu() const { return cpuNow() - cpu0; }
};

/// Forwards to a source that is already at t = 0 (the env's first reset() starts nothing
/// again: the cold episode's SUMO start is the reset before the env existed) and adds up
/// the time spent in its step(): SUMO's stepping, inside the same process and run.
class TimedTraffic final : public traffic::TrafficSource {
 public:
  explicit TimedTraffic(traffic::TrafficSource& inner) : inner_(inner) {}
  void reset(std::uint64_t seed) override {
    if (!first_) inner_.reset(seed);
    first_ = false;
  }
  void step() override {
    const Stopwatch w;
    inner_.step();
    step_wall += w.wall();
    step_cpu += w.cpu();
  }
  int time() const override { return inner_.time(); }
  const traffic::VehicleFrame& vehicles() const override { return inner_.vehicles(); }
  const std::string& name(traffic::VehicleId id) const override { return inner_.name(id); }
  double stepLength() const override { return inner_.stepLength(); }
  bool deterministic() const override { return inner_.deterministic(); }
  std::string describe() const override { return inner_.describe(); }

  double step_wall = 0.0, step_cpu = 0.0;

 private:
  traffic::TrafficSource& inner_;
  bool first_ = true;
};

traffic::SumoTrafficConfig trafficConfig(const Options& o) {
  traffic::SumoTrafficConfig c;
  c.sumo.sumocfg = o.sumocfg;
  c.sumo.backend = traffic::SumoBackend::Embedded;
  c.sumo.output_dir = o.out;
  c.sumo_seed = o.seed;
  c.penetration_rate = o.penetration;
  if (o.ground_users > 0) {
    traffic::SumoConfig sumo;
    sumo.sumocfg = o.sumocfg;
    sumo.output_dir = o.out;
    traffic::SyntheticDemandConfig d;
    d.g_min = d.g_max = o.ground_users;
    d.depart_max_step = 30;
    d.routes_inside_area = false;
    c = traffic::synthesizedTaskConfig(c, traffic::generateSyntheticTasks(sumo, d, 1, 1).front());
  }
  return c;
}

/// The urban preset's task over `area`, U UABS: UABS 0 at the centre, the others drawn.
env::TaskParams fleetTask(env::TaskParams p, const Area& area, int steps, int U) {
  p.area = area;
  p.horizon_steps = steps;
  const Vec2 centre(0.5 * (area.x_min + area.x_max), 0.5 * (area.y_min + area.y_max));
  p.uabs.start = {centre.x(), centre.y()};
  p.fleet.size = U;
  for (const auto& s : env::drawOtherStarts(area, centre, U, p.fleet.min_separation, 7))
    p.fleet.starts.push_back({s.x(), s.y()});
  return p;
}

int run(const Options& o) {
  const auto config = trafficConfig(o);
  if (o.print_args) {
    traffic::SumoTraffic s(config);
    s.reset(0);
    for (const auto& arg : s.arguments()) std::fwrite(arg.c_str(), 1, arg.size() + 1, stdout);
    return 0;
  }
  const runner::ExperimentConfig urban = runner::loadExperimentConfig("urban");  // before the clock: no SUMO in it
  const Stopwatch total;
  traffic::SumoTraffic sumo(config);
  sumo.reset(0);
  TimedTraffic traffic(sumo);
  long long vehicle_steps = static_cast<long long>(sumo.vehicles().size()), packets = 0;
  Stopwatch loop;
  if (o.uabs == 0) {  // the traffic alone: step and read every ground user's position
    for (int k = 0; k < o.steps; ++k) {
      traffic.step();
      for (const auto& v : traffic.vehicles()) vehicle_steps += v.position.x() > -1e300 ? 1 : 0;
    }
  } else {
    const Area area = traffic::centredArea(sumo.area(), {{1500.0, 900.0}});  // the preset's area_size
    const env::TaskParams p = fleetTask(urban.task, area, o.steps, o.uabs);
    env::FleetEnv env(p, traffic);
    const auto encoder = env::makeEncoder(urban.encoder, o.uabs);
    const auto actor = learn::makeFleetReference(o.policy);
    loop = Stopwatch{};
    const auto experiences = env::runFleetEpisode(env, *encoder, *actor, {1, 0, 2});
    vehicle_steps = experiences.front().vehicle_steps;
    for (const auto& e : experiences) packets += static_cast<long long>(e.packets());
  }
  const double loop_wall = loop.wall(), loop_cpu = loop.cpu();
  sumo.close();
  std::printf("fleet %d %.5f %.5f %lld %lld %.5f %.5f %.5f %.5f\n", o.uabs, total.wall(), total.cpu(), vehicle_steps,
              packets, loop_wall, loop_cpu, traffic.step_wall, traffic.step_cpu);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"bench_fleet_step: the fleet loop over SUMO against U"};
  app.add_option("--sumocfg", o.sumocfg, "the scenario")->required();
  app.add_option("--out", o.out, "SUMO's output folder");
  app.add_option("--steps", o.steps, "steps of the episode");
  app.add_option("--uabs", o.uabs, "U")->check(CLI::NonNegativeNumber);
  app.add_option("--policy", o.policy, "random or greedy");
  app.add_option("--seed", o.seed, "SUMO's seed");
  app.add_option("--penetration", o.penetration, "ground users among the vehicles");
  app.add_option("--ground-users", o.ground_users, "> 0: a synthetic task of this many ground users");
  app.add_flag("--print-args", o.print_args, "print SUMO's arguments (NUL-separated) and exit");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(o);
  } catch (const Error& e) {
    std::cerr << "bench_fleet_step: " << e.what() << "\n";
    return 1;
  }
}
