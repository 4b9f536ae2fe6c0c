#pragma once
/// \file gui_view.hpp (internal)
/// The live view of a SUMO source in sumo-gui (LiveView over TraCI): the UABS as a POI with
/// a coverage disc, ground users coloured by coverage, real-time pacing and screenshots.
/// SUMO-free: it draws through the source's Api.

#include <chrono>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "api.hpp"
#include "uabs/traffic/live_view.hpp"
#include "uabs/traffic/sumo_config.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::traffic::sumo_detail {

/// What a GuiView draws from: the source that owns it (and outlives it).
class GuiHost {
 public:
  virtual ~GuiHost() = default;
  /// The simulation of the current episode, or nullptr when no episode is ready (before
  /// reset(), or after a failed reset or step).
  virtual Api* episodeApi() = 0;
  /// The current episode (0 for the first reset) and its step t.
  virtual int episodeIndex() const = 0;
  virtual int episodeStep() const = 0;
  /// The ground users of step t, and a ground user's SUMO id.
  virtual const VehicleFrame& groundUsers() const = 0;
  virtual const std::string& vehicleName(VehicleId id) const = 0;
  /// The operating area (the view shown unless the GUI configuration names one).
  virtual const Area& operatingArea() const = 0;
  /// A view update failed: the episode is broken (the next reset starts SUMO afresh).
  virtual void viewFailed() = 0;
};

/// The sumo-gui view of one source (SumoTraffic in GUI mode), as its liveView().
class GuiView final : public LiveView {
 public:
  /// `owner` names the source in messages; `sumo` gives the GUI settings, the step
  /// timeout and the step length (for pacing). Creates the screenshot folder.
  GuiView(GuiHost& host, std::string owner, const SumoConfig& sumo);

  void showFleet(std::span<const ViewMark> fleet) override;
  const std::vector<std::string>& screenshots() const override { return shots_; }

  /// A new episode: nothing drawn yet, every ground user uncoloured.
  void newEpisode();
  /// The episode's t = 0: pacing counts from now.
  void startClock();
  /// True when the last screenshot was asked for but not yet written: sumo-gui writes it
  /// at the next simulation step, which the source then makes before a reload or close.
  bool shotPending() const noexcept { return shot_pending_; }
  void shotTaken() noexcept { shot_pending_ = false; }

 private:
  GuiHost& host_;
  std::string owner_;
  SumoGuiConfig gui_;
  double step_timeout_s_;
  double step_length_s_;

  /// Draws (the first time) or moves UABS u's disc, marker and POI.
  void drawUabs(Api& api, std::size_t u, const ViewMark& mark, bool fleet);
  /// Colours every ground user: its UABS's colour (fleet), covered_rgba (one UABS), else
  /// ground_user_rgba; only the changed ones are sent.
  void colourUsers(Api& api, std::span<const ViewMark> fleet);

  std::vector<bool> drawn_;                    // per UABS
  std::unordered_map<VehicleId, int> colour_;  // 1 = ground user, 2 + u = a user of UABS u
  std::vector<std::pair<VehicleId, int>> users_sorted_;
  std::vector<std::string> shots_;
  bool shot_pending_ = false;
  std::chrono::steady_clock::time_point wall_start_;
};

/// Writes uabs's sumo-gui settings (white background, vehicles and the UABS POI large
/// enough to see on a whole-district view) to `file`; returns `file`.
std::string writeGuiSettings(const SumoGuiConfig& gui, const std::string& file);

}  // namespace uabs::traffic::sumo_detail
