#pragma once
/// \file window_recorder.hpp
/// One continuous simulation cut into windows (the live mode, docs/live.md). The recorder
/// is the traffic source the env sees during a window: reset() starts a window at the live
/// source's current step without touching the live source (nothing reloads, rewinds or
/// pauses), step() steps it and records what it yields. At the end of a window takeTrace()
/// gives its trace, which TraceReplay replays exactly (UABS actions do not change traffic).
///
/// Vehicle ids are the window's own, numbered in order of first appearance within the
/// window, exactly as a TraceReplay of the window's trace numbers them: the env sees the
/// same ids, in the same order, live and in replay, so a policy flown over the replay with
/// the same seeds collects the same packets as it did live.

#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "uabs/traffic/live_view.hpp"
#include "uabs/traffic/trace.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::traffic {

class WindowRecorder final : public TrafficSource {
 public:
  /// `live` must have been reset already and outlive the recorder. With `clip`, only the
  /// vehicles inside it are ground users of the window (the operating area).
  explicit WindowRecorder(TrafficSource& live, std::optional<Area> clip = std::nullopt);
  ~WindowRecorder() override;

  /// Starts a window: the live source's current frame is its frame 0. The seed is ignored.
  void reset(std::uint64_t seed) override;
  /// Steps the live source by one step and records the frame.
  void step() override;
  int time() const override { return static_cast<int>(frames_.size()) - 1; }
  const VehicleFrame& vehicles() const override { return frames_.back(); }
  const std::string& name(VehicleId id) const override { return names_.at(id); }
  double stepLength() const override { return live_.stepLength(); }
  bool deterministic() const override { return true; }
  std::string describe() const override { return "window of " + live_.describe(); }
  /// The live source's view, with this window's ids translated to the live source's.
  LiveView* liveView() const override;

  /// The window so far (frames 0..time()) as a trace, moved out (not copied); the
  /// recorder then starts a new window at the live source's current step, as reset() does.
  Trace takeTrace(std::string key, std::uint64_t sumo_seed);
  /// The live source's id of a window id.
  VehicleId liveId(VehicleId id) const { return live_ids_.at(id); }

 private:
  class View;
  void record();

  TrafficSource& live_;
  std::optional<Area> clip_;
  std::vector<std::string> names_;
  std::vector<VehicleId> live_ids_;                    ///< window id -> live id
  std::unordered_map<VehicleId, VehicleId> window_ids_;  ///< live id -> window id
  std::vector<VehicleFrame> frames_;
  std::unique_ptr<View> view_;
};

}  // namespace uabs::traffic
