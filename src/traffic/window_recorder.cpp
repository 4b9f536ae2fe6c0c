// WindowRecorder: the live source seen one window at a time, recorded as it goes.
#include "uabs/traffic/window_recorder.hpp"

#include <algorithm>

#include "uabs/core/error.hpp"

namespace uabs::traffic {

/// Forwards the env's show() to the live view with the live source's ids.
class WindowRecorder::View final : public LiveView {
 public:
  View(const WindowRecorder& owner, LiveView& inner) : owner_(owner), inner_(inner) {}
  void showFleet(std::span<const ViewMark> fleet) override {
    ids_.resize(fleet.size());
    marks_.assign(fleet.begin(), fleet.end());
    for (std::size_t u = 0; u < fleet.size(); ++u) {
      ids_[u].clear();
      for (const VehicleId id : fleet[u].users) ids_[u].push_back(owner_.liveId(id));
      marks_[u].users = ids_[u];
    }
    inner_.showFleet(marks_);
  }
  const std::vector<std::string>& screenshots() const override { return inner_.screenshots(); }

 private:
  const WindowRecorder& owner_;
  LiveView& inner_;
  std::vector<std::vector<VehicleId>> ids_;
  std::vector<ViewMark> marks_;
};

WindowRecorder::WindowRecorder(TrafficSource& live, std::optional<Area> clip) : live_(live), clip_(clip) {
  if (LiveView* inner = live_.liveView()) view_ = std::make_unique<View>(*this, *inner);
  reset(0);
}

WindowRecorder::~WindowRecorder() = default;

LiveView* WindowRecorder::liveView() const { return view_.get(); }

void WindowRecorder::reset(std::uint64_t /*seed*/) {
  names_.clear();
  live_ids_.clear();
  window_ids_.clear();
  frames_.clear();
  record();
}

void WindowRecorder::step() {
  live_.step();
  record();
}

void WindowRecorder::record() {
  VehicleFrame frame;
  const VehicleFrame& live = live_.vehicles();
  frame.reserve(live.size());
  for (const auto& v : live) {
    if (clip_ && !clip_->contains(v.position)) continue;
    const auto [it, fresh] = window_ids_.try_emplace(v.id, static_cast<VehicleId>(names_.size()));
    if (fresh) {
      names_.push_back(live_.name(v.id));
      live_ids_.push_back(v.id);
    }
    frame.push_back({it->second, v.position});
  }
  // Sorted by window id, as TraceReplay sorts its frames. The live frame is sorted by
  // live id, which agrees except when a vehicle seen before this window (a smaller live
  // id) comes back into the area after vehicles new to the window.
  if (!std::is_sorted(frame.begin(), frame.end(), [](const GroundVehicle& a, const GroundVehicle& b) { return a.id < b.id; }))
    std::sort(frame.begin(), frame.end(), [](const GroundVehicle& a, const GroundVehicle& b) { return a.id < b.id; });
  frames_.push_back(std::move(frame));
}

Trace WindowRecorder::takeTrace(std::string key, std::uint64_t sumo_seed) {
  Trace t;
  t.step_length_s = live_.stepLength();
  t.sumo_seed = sumo_seed;
  t.key = std::move(key);
  t.source = live_.describe();
  t.names = std::move(names_);
  t.frames = std::move(frames_);
  reset(0);
  return t;
}

}  // namespace uabs::traffic
