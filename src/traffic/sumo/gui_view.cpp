// The sumo-gui live view of a SUMO source: drawing, pacing, screenshots, uabs's GUI settings.
#include "gui_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <thread>

#include "internal.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"

namespace uabs::traffic::sumo_detail {

namespace fs = std::filesystem;

namespace {

std::vector<Vec2> circle(const Vec2& c, double r, int n) {
  std::vector<Vec2> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
    out.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  }
  return out;
}

}  // namespace

GuiView::GuiView(GuiHost& host, std::string owner, const SumoConfig& sumo)
    : host_(host), owner_(std::move(owner)), gui_(sumo.gui), step_timeout_s_(sumo.step_timeout_s),
      step_length_s_(sumo.step_length_s) {
  if (!gui_.screenshot_dir.empty()) makeDirectories(gui_.screenshot_dir);
}

void GuiView::newEpisode() {
  colour_.clear();
  drawn_ = false;
}

void GuiView::startClock() { wall_start_ = std::chrono::steady_clock::now(); }

void GuiView::show(const Vec2& uabs, double radius, std::span<const VehicleId> covered) {
  Api* api = host_.episodeApi();
  if (api == nullptr) throw SimulationError(owner_ + ": live view: show() before reset()");
  const auto& g = gui_;
  const int t = host_.episodeStep();
  try {
    Armed armed(*api, step_timeout_s_, "the live view update at step " + std::to_string(t));
    const double r = std::max(radius, 0.5);
    if (!drawn_) {
      api->setView("View #0", g.view.value_or(host_.operatingArea()));
      api->addPolygon("uabs_coverage", circle(uabs, r, g.disc_vertices), g.disc_rgba, -1);  // under the roads
      api->addPolygon("uabs_marker", circle(uabs, 0.5 * g.uabs_size_m, 4), g.uabs_rgba, 130);
      api->addPoi("uabs", uabs, g.uabs_rgba, g.uabs_size_m);
      drawn_ = true;
    } else {
      api->setPolygon("uabs_coverage", circle(uabs, r, g.disc_vertices));
      api->setPolygon("uabs_marker", circle(uabs, 0.5 * g.uabs_size_m, 4));
      api->movePoi("uabs", uabs);
    }
    covered_sorted_.assign(covered.begin(), covered.end());
    std::sort(covered_sorted_.begin(), covered_sorted_.end());
    for (const auto& v : host_.groundUsers()) {
      const int want = std::binary_search(covered_sorted_.begin(), covered_sorted_.end(), v.id) ? 2 : 1;
      auto& have = colour_[v.id];
      if (have == want) continue;
      api->setVehicleColor(host_.vehicleName(v.id), want == 2 ? g.covered_rgba : g.ground_user_rgba);
      have = want;
    }
    if (!g.screenshot_dir.empty() && t % g.screenshot_every == 0) {
      char file[64];
      std::snprintf(file, sizeof file, "uabs_e%03d_t%05d.png", host_.episodeIndex(), t);
      const std::string path = (fs::absolute(g.screenshot_dir) / file).string();
      api->screenshot("View #0", path, g.window_size[0], g.window_size[1]);
      shots_.push_back(path);
      shot_pending_ = true;
    }
  } catch (...) {
    host_.viewFailed();
    throw;
  }
  if (g.realtime > 0.0) {
    const auto due = wall_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                       std::chrono::duration<double>(t * step_length_s_ / g.realtime));
    std::this_thread::sleep_until(due);
  }
}

std::string writeGuiSettings(const SumoGuiConfig& g, const std::string& file) {
  char text[1024];
  std::snprintf(text, sizeof text,
                "<viewsettings>\n"
                "  <scheme name=\"uabs\">\n"
                "    <background backgroundColor=\"white\" showGrid=\"0\"/>\n"
                "    <vehicles vehicleMode=\"0\" vehicleQuality=\"2\" vehicle_minSize=\"1\" vehicle_exaggeration=\"%.2f\""
                " vehicle_constantSize=\"0\" showBlinker=\"0\"/>\n"
                "    <pois poi_minSize=\"0\" poi_exaggeration=\"%.2f\" poi_constantSize=\"0\" poiDetail=\"16\""
                " poiName_show=\"1\" poiName_size=\"60\" poiName_color=\"%d,%d,%d\" poiName_constantSize=\"1\"/>\n"
                "  </scheme>\n"
                "  <delay value=\"0\"/>\n"
                "</viewsettings>\n",
                g.vehicle_exaggeration, g.uabs_size_m / 2.6, g.uabs_rgba[0], g.uabs_rgba[1], g.uabs_rgba[2]);
  writeFileAtomic(file, text);
  return file;
}

}  // namespace uabs::traffic::sumo_detail
