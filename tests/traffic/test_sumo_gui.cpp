// The live view: an episode in sumo-gui (TraCI) with the UABS as a POI, its coverage disc
// and covered vehicles highlighted; paced; screenshots. Needs an X display: uses $DISPLAY,
// else starts its own Xvfb (what xvfb-run does); skips if neither is available.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "process.hpp"
#include "sumo_test_util.hpp"
#include "uabs/core/error.hpp"
#include "uabs/radio/channel.hpp"
#include "uabs/traffic/live_view.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::traffic {
namespace {

using namespace testing;
using ::testing::HasSubstr;

/// An X display for sumo-gui: $DISPLAY, or an Xvfb started for this test.
class Display {
 public:
  Display() {
    if (const char* d = std::getenv("DISPLAY"); d != nullptr && *d != '\0') {
      ok_ = true;
      return;
    }
    const std::string xvfb = sumo_detail::findExecutable("Xvfb");
    if (xvfb.empty()) return;
    log_ = (fs::temp_directory_path() / ("uabs-xvfb-" + std::to_string(::getpid()) + ".log")).string();
    server_.emplace(xvfb, std::vector<std::string>{"-displayfd", "1", "-screen", "0", "1400x1000x24", "-nolisten", "tcp"}, "/",
                    log_);
    for (int k = 0; k < 500 && server_->alive(); ++k) {
      std::ifstream in(log_);
      std::string line;
      while (std::getline(in, line)) {
        if (!line.empty() && std::all_of(line.begin(), line.end(), ::isdigit)) {
          ::setenv("DISPLAY", (":" + line).c_str(), 1);
          ok_ = true;
          return;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ~Display() {
    if (server_) {
      server_->kill();
      server_.reset();
      ::unsetenv("DISPLAY");
      std::error_code ec;
      fs::remove(log_, ec);
    }
  }
  bool ok() const { return ok_; }

 private:
  bool ok_ = false;
  std::string log_;
  std::optional<sumo_detail::ServerProcess> server_;
};

bool isPng(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::string(magic, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

/// Runs the Python `program` (numpy as np, `a`: the PNG's RGB values 0-255) on `png` and
/// returns the numbers it prints; empty without python3 + matplotlib (Debian's
/// python3-matplotlib; another python3 in PATH may not have it).
std::vector<long> pngNumbers(const std::string& png, const std::string& dir, const std::string& program) {
  std::string python = sumo_detail::findExecutable("/usr/bin/python3");
  if (python.empty()) python = sumo_detail::findExecutable("python3");
  if (python.empty()) return {};
  const std::string script = dir + "/png.py";
  std::ofstream(script) << "import sys\nimport matplotlib.image as m\nimport numpy as np\n"
                           "a = (m.imread(sys.argv[1])[:, :, :3] * 255).astype(int)\n"
                        << program;
  sumo_detail::ServerProcess p(python, {script, png}, dir, dir + "/png.log");
  p.stop(std::chrono::milliseconds(30000));
  std::ifstream in(dir + "/png.log");
  std::vector<long> v;
  long x = 0;
  while (in >> x) v.push_back(x);
  return v;
}

/// Counts pixels of the screenshot near three colours: the disc (translucent over white),
/// the UABS marker, and dark road pixels.
std::vector<long> colourCounts(const std::string& png, const std::string& dir) {
  return pngNumbers(png, dir,
                    "def near(c, tol):\n    return int((np.abs(a - np.array(c)).max(axis=2) <= tol).sum())\n"
                    "disc = [255 - (255 - 30) * 60 // 255, 255 - (255 - 144) * 60 // 255, 255]\n"
                    "print(near(disc, 14), near([220, 20, 60], 30), int((a.max(axis=2) < 60).sum()))\n");
}

TEST(SumoGui, EpisodeInSumoGuiWithUabsDiscAndScreenshots) {
  Display display;
  if (!display.ok()) GTEST_SKIP() << "no X display and no Xvfb (install xvfb)";
  if (sumo_detail::findExecutable("sumo-gui").empty()) GTEST_SKIP() << "sumo-gui not installed";
  TempDir out, shots;
  SumoConfig sumo;
  sumo.sumocfg = defaultScenario();
  SyntheticDemandConfig demand;
  demand.depart_max_step = 10;
  const auto task = generateSyntheticTasks(sumo, demand, 1, 8).front();
  auto c = synthesizedTaskConfig(onScenario(defaultScenario(), out.str()), task);
  c.sumo.warmup_s = 60;
  c.sumo.gui.enabled = true;
  c.sumo.gui.screenshot_dir = shots.str();
  c.sumo.gui.screenshot_every = 20;
  c.sumo.gui.realtime = 50.0;  // 50 x wall clock: 60 steps take at least 1.2 s
  auto source = makeSumoTraffic(c, 60);
  EXPECT_THAT(source->describe(), HasSubstr("sumo-gui"));
  LiveView* view = source->liveView();
  ASSERT_NE(view, nullptr);

  // Coverage radius from the channel (NLoS, 100 m altitude), as the env would give it.
  radio::Channel channel(radio::ChannelConfig{});
  const double altitude = 100.0;
  const double d = channel.maxCoveredDistance(channel.propagation().eta_nlos_db);
  const double radius = std::sqrt(std::max(0.0, d * d - altitude * altitude));

  Vec2 uabs = task.uabsStart();
  const auto t0 = std::chrono::steady_clock::now();
  source->reset(0);
  std::size_t covered_total = 0;
  for (int t = 0; t <= 60; ++t) {
    if (t > 0) source->step();
    if (!source->vehicles().empty()) {  // fly towards the first ground user at 20 m/s
      const Vec2 to = source->vehicles().front().position - uabs;
      if (to.norm() > 1.0) uabs += to.normalized() * std::min(20.0, to.norm());
    }
    std::vector<VehicleId> covered;
    for (const auto& v : source->vehicles())
      if ((v.position - uabs).norm() <= radius) covered.push_back(v.id);
    covered_total += covered.size();
    view->show(uabs, radius, covered);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(seconds, 60.0 / 50.0) << "--realtime paces the steps";
  EXPECT_GT(covered_total, 0u);
  const std::vector<std::string> files = view->screenshots();
  source.reset();  // closes sumo-gui; the last screenshot is flushed first
  ASSERT_EQ(files.size(), 4u);  // t = 0, 20, 40, 60
  for (const auto& f : files) {
    ASSERT_TRUE(fs::exists(f)) << f;
    EXPECT_TRUE(isPng(f)) << f;
    EXPECT_GT(fs::file_size(f), 5000u) << f;
  }
  // The picture shows the disc, the UABS and the roads.
  const auto counts = colourCounts(files.back(), out.str());
  if (counts.size() == 3) {
    EXPECT_GT(counts[0], 20000) << "coverage disc pixels";
    EXPECT_GT(counts[1], 100) << "UABS marker pixels";
    EXPECT_GT(counts[2], 5000) << "road pixels";
  } else {
    ADD_FAILURE() << "could not analyse " << files.back() << " with python3/matplotlib";
  }
}

/// Pixels of `png` within 30 of each of `colours`, in order.
std::vector<long> pixelsNear(const std::string& png, const std::string& dir, const std::vector<std::array<int, 4>>& colours) {
  std::ostringstream program;
  program << "print(*[int((np.abs(a - np.array(c)).max(axis=2) <= 30).sum()) for c in [";
  for (const auto& c : colours) program << '[' << c[0] << ',' << c[1] << ',' << c[2] << "],";
  program << "]])\n";
  return pngNumbers(png, dir, program.str());
}

// A fleet of three: one colour per UABS (marker and disc), its users in that colour.
TEST(SumoGui, AFleetIsDrawnInOneColourPerUabs) {
  Display display;
  if (!display.ok()) GTEST_SKIP() << "no X display and no Xvfb (install xvfb)";
  if (sumo_detail::findExecutable("sumo-gui").empty()) GTEST_SKIP() << "sumo-gui not installed";
  TempDir out, shots;
  auto c = onScenario(defaultScenario(), out.str());
  c.sumo.warmup_s = 120;
  c.sumo.gui.enabled = true;
  c.sumo.gui.screenshot_dir = shots.str();
  c.sumo.gui.screenshot_every = 10;
  SumoTraffic s(c);
  s.reset(0);
  const std::vector<Vec2> at{{300, 300}, {750, 450}, {1200, 600}};
  std::vector<std::vector<VehicleId>> users(3);
  for (int t = 0; t <= 10; ++t) {
    if (t > 0) s.step();
    for (auto& u : users) u.clear();
    for (std::size_t g = 0; g < s.vehicles().size(); ++g) users[g % 3].push_back(s.vehicles()[g].id);
    std::vector<ViewMark> fleet;
    for (std::size_t u = 0; u < 3; ++u) fleet.push_back({at[u], 150.0, users[u]});
    s.liveView()->showFleet(fleet);
  }
  const auto files = s.liveView()->screenshots();
  s.close();
  ASSERT_EQ(files.size(), 2u);  // t = 0, 10
  ASSERT_TRUE(fs::exists(files.back()));
  const auto& palette = c.sumo.gui.fleet_rgba;
  const auto counts = pixelsNear(files.back(), out.str(), {palette[0], palette[1], palette[2]});
  ASSERT_EQ(counts.size(), 3u) << "could not analyse " << files.back() << " with python3/matplotlib";
  for (std::size_t u = 0; u < 3; ++u) EXPECT_GT(counts[u], 100) << "UABS " << u << "'s colour";
}

TEST(SumoGui, ClosedGuiIsAnErrorNotAHang) {
  Display display;
  if (!display.ok()) GTEST_SKIP() << "no X display and no Xvfb (install xvfb)";
  if (sumo_detail::findExecutable("sumo-gui").empty()) GTEST_SKIP() << "sumo-gui not installed";
  TempDir out;
  auto c = onScenario(defaultScenario(), out.str());
  c.sumo.gui.enabled = true;
  c.sumo.step_timeout_s = 5.0;
  SumoTraffic s(c);
  s.reset(0);
  s.liveView()->show(Vec2(700, 450), 200, {});
  ::kill(s.serverPid(), SIGTERM);  // the user closes the window
  try {
    for (int k = 0; k < 5; ++k) s.step();
    FAIL() << "expected an error";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sumo-gui"));
  }
}

}  // namespace
}  // namespace uabs::traffic
