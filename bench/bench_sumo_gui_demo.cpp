// Live view demo: one synthetic UABS task in sumo-gui (TraCI), the UABS flying towards the
// ground users it does not cover yet, its coverage disc following it, covered vehicles
// highlighted. Without a display, run it under xvfb-run:
//
//   xvfb-run -a build/bench/bench_sumo_gui_demo --screenshot /tmp/shots [--sumocfg F]
//            [--steps 120] [--every 30] [--realtime 0] [--seed 1] [--area-size 1500x900]
//
// (The `uabs` CLI offers the same through --gui / --realtime / --screenshot; this program
// needs nothing but the traffic and radio libraries.)

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "uabs/core/error.hpp"
#include "uabs/radio/channel.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

using namespace uabs;
using namespace uabs::traffic;

int main(int argc, char** argv) {
  // The default scenario of the source tree this program was built from.
  std::string sumocfg =
      (std::filesystem::path(__FILE__).parent_path().parent_path() / "sumo_scenarios/default/default.sumocfg").string();
  std::string shots;
  int steps = 120, every = 30;
  double realtime = 0.0, w = 0.0, h = 0.0;
  std::uint64_t seed = 1;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() -> std::string {
      if (k + 1 >= argc) {
        std::cerr << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++k];
    };
    if (a == "--sumocfg") sumocfg = next();
    else if (a == "--screenshot") shots = next();
    else if (a == "--steps") steps = std::stoi(next());
    else if (a == "--every") every = std::stoi(next());
    else if (a == "--realtime") realtime = std::stod(next());
    else if (a == "--seed") seed = std::stoull(next());
    else if (a == "--area-size") {
      const std::string v = next();
      w = std::stod(v.substr(0, v.find('x')));
      h = std::stod(v.substr(v.find('x') + 1));
    } else {
      std::cerr << "unknown argument " << a << "\n";
      return 2;
    }
  }
  try {
    SumoTaskStreamConfig stream;
    stream.traffic.sumo.sumocfg = sumocfg;
    stream.traffic.sumo.warmup_s = 120;  // background traffic on the roads at t = 0
    stream.k = 1;
    stream.seed = seed;
    stream.demand.depart_max_step = 20;
    if (w > 0 && h > 0) stream.area_size = std::array<double, 2>{w, h};
    const SumoTask task = makeSumoTaskStream(stream).front();

    SumoTrafficConfig c = task.traffic;
    c.sumo.gui.enabled = true;
    c.sumo.gui.realtime = realtime;
    c.sumo.gui.screenshot_dir = shots;
    c.sumo.gui.screenshot_every = every;
    auto source = makeSumoTraffic(c, steps);

    radio::Channel channel(radio::ChannelConfig{});
    const double altitude = 100.0, speed = 20.0;
    const double d = channel.maxCoveredDistance(channel.propagation().eta_nlos_db);
    const double radius = std::sqrt(std::max(0.0, d * d - altitude * altitude));
    Vec2 uabs = task.task.uabsStart();
    std::printf("%s\nUABS at (%.0f, %.0f), %zu ground users, coverage radius %.0f m (NLoS at %.0f m altitude)\n",
                source->describe().c_str(), uabs.x(), uabs.y(), task.task.demand.vehicles.size(), radius, altitude);
    source->reset(0);
    std::size_t served = 0;
    for (int t = 0; t <= steps; ++t) {
      if (t > 0) source->step();
      std::vector<VehicleId> covered;
      Vec2 target = Vec2::Zero();
      int uncovered = 0;
      for (const auto& v : source->vehicles()) {
        if ((v.position - uabs).norm() <= radius) {
          covered.push_back(v.id);
        } else {
          target += v.position;
          ++uncovered;
        }
      }
      served += covered.size();
      if (uncovered > 0) {
        const Vec2 to = target / uncovered - uabs;
        if (to.norm() > 1.0) uabs = task.task.area.clamp(uabs + to.normalized() * std::min(speed, to.norm()));
      }
      source->liveView()->show(uabs, radius, covered);
    }
    const auto files = source->liveView()->screenshots();
    source.reset();  // closes sumo-gui (flushes the last screenshot)
    std::printf("%zu covered vehicle-steps over %d steps\n", served, steps);
    for (const auto& f : files) std::printf("screenshot %s\n", f.c_str());
  } catch (const Error& e) {
    std::cerr << "bench_sumo_gui_demo: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
