#pragma once
// Internal to `uabs live --ranks K` (serial mode, live_ranks.hpp): K simulations over TraCI
// in one process. SUMO's TraCI client library (libtraci) keeps its connections in globals
// and selects the current one by label (switchConnection), so two threads calling it at
// once can send a command on the other's connection: measured here, the serial mode's two
// ranks flew other traffic than their runs alone in one window of three. This decorator
// makes every call of a rank's simulation (and its start and end) one at a time across the
// process; the ranks' learners still run in parallel.

#include <memory>
#include <mutex>

#include "uabs/traffic/live_traffic.hpp"

namespace uabs::live {

/// The one lock of every serial-mode simulation of the process.
inline std::mutex& simulationMutex() {
  static std::mutex m;
  return m;
}

class LockedTraffic final : public traffic::LiveTraffic {
 private:
  template <class F>
  static auto locked(F&& f) {
    std::lock_guard lock(simulationMutex());
    return f();
  }

 public:
  explicit LockedTraffic(std::unique_ptr<traffic::LiveTraffic> inner) : inner_(std::move(inner)) {}
  ~LockedTraffic() override {
    std::lock_guard lock(simulationMutex());
    inner_.reset();
  }
  void reset(std::uint64_t seed) override { locked([&] { inner_->reset(seed); }); }
  void step() override { locked([&] { inner_->step(); }); }
  int time() const override { return locked([&] { return inner_->time(); }); }
  const traffic::VehicleFrame& vehicles() const override { return inner_->vehicles(); }  // the source's own copy
  const std::string& name(traffic::VehicleId id) const override { return inner_->name(id); }
  double stepLength() const override { return inner_->stepLength(); }
  bool deterministic() const override { return inner_->deterministic(); }
  std::string describe() const override { return locked([&] { return inner_->describe(); }); }
  traffic::LiveView* liveView() const override { return inner_->liveView(); }
  double simulationTime() const override { return locked([&] { return inner_->simulationTime(); }); }
  std::optional<double> endTime() override { return locked([&] { return inner_->endTime(); }); }
  int expectedVehicles() const override { return locked([&] { return inner_->expectedVehicles(); }); }
  int reloads() const override { return locked([&] { return inner_->reloads(); }); }
  Area area() const override { return locked([&] { return inner_->area(); }); }
  void close() override { locked([&] { inner_->close(); }); }
  traffic::LiveFacts facts() const override { return locked([&] { return inner_->facts(); }); }

 private:
  std::unique_ptr<traffic::LiveTraffic> inner_;
};

}  // namespace uabs::live
