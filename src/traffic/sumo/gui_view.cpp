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
  drawn_.clear();
}

void GuiView::startClock() { wall_start_ = std::chrono::steady_clock::now(); }

namespace {

/// The SUMO object ids of UABS u: "uabs", "uabs_coverage", "uabs_marker" for UABS 0 (as
/// one UABS always had), "uabs_<u>", ... for the others.
std::string objectId(std::size_t u, const char* suffix) {
  std::string id = u == 0 ? "uabs" : "uabs_" + std::to_string(u);
  return *suffix != '\0' ? id + "_" + suffix : id;
}

/// UABS u's colour in a fleet (the palette repeats past its length).
std::array<int, 4> fleetColour(const SumoGuiConfig& g, std::size_t u) {
  return g.fleet_rgba[u % g.fleet_rgba.size()];
}

}  // namespace

void GuiView::drawUabs(Api& api, std::size_t u, const ViewMark& mark, bool fleet) {
  const auto& g = gui_;
  const double r = std::max(mark.coverage_radius_m, 0.5);
  const std::array<int, 4> colour = fleet ? fleetColour(g, u) : g.uabs_rgba;
  std::array<int, 4> disc = fleet ? colour : g.disc_rgba;
  disc[3] = g.disc_rgba[3];  // a fleet's discs: its UABS's colour, the disc's translucency
  if (drawn_.size() <= u) drawn_.resize(u + 1, false);
  if (!drawn_[u]) {
    api.addPolygon(objectId(u, "coverage"), circle(mark.position, r, g.disc_vertices), disc, -1);  // under the roads
    api.addPolygon(objectId(u, "marker"), circle(mark.position, 0.5 * g.uabs_size_m, 4), colour, 130);
    api.addPoi(objectId(u, ""), mark.position, colour, g.uabs_size_m);
    drawn_[u] = true;
  } else {
    api.setPolygon(objectId(u, "coverage"), circle(mark.position, r, g.disc_vertices));
    api.setPolygon(objectId(u, "marker"), circle(mark.position, 0.5 * g.uabs_size_m, 4));
    api.movePoi(objectId(u, ""), mark.position);
  }
}

void GuiView::colourUsers(Api& api, std::span<const ViewMark> fleet) {
  users_sorted_.clear();
  for (std::size_t u = 0; u < fleet.size(); ++u)
    for (const VehicleId id : fleet[u].users) users_sorted_.emplace_back(id, static_cast<int>(u));
  std::stable_sort(users_sorted_.begin(), users_sorted_.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  const bool many = fleet.size() > 1;
  for (const auto& v : host_.groundUsers()) {
    const auto it = std::lower_bound(users_sorted_.begin(), users_sorted_.end(), v.id,
                                     [](const auto& a, VehicleId id) { return a.first < id; });
    const int want = it != users_sorted_.end() && it->first == v.id ? 2 + it->second : 1;  // the first UABS listing it
    auto& have = colour_[v.id];
    if (have == want) continue;
    const auto rgba = want == 1 ? gui_.ground_user_rgba
                                : (many ? fleetColour(gui_, static_cast<std::size_t>(want - 2)) : gui_.covered_rgba);
    api.setVehicleColor(host_.vehicleName(v.id), rgba);
    have = want;
  }
}

void GuiView::showFleet(std::span<const ViewMark> fleet) {
  Api* api = host_.episodeApi();
  if (api == nullptr) throw SimulationError(owner_ + ": live view: show() before reset()");
  const auto& g = gui_;
  const int t = host_.episodeStep();
  try {
    Armed armed(*api, step_timeout_s_, "the live view update at step " + std::to_string(t));
    if (drawn_.empty()) api->setView("View #0", g.view.value_or(host_.operatingArea()));
    for (std::size_t u = 0; u < fleet.size(); ++u) drawUabs(*api, u, fleet[u], fleet.size() > 1);
    colourUsers(*api, fleet);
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
