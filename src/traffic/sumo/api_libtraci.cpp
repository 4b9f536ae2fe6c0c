// SUMO over TraCI: the one Api implementation compiled against libtraci, and its TraCI-only members.
#include <libsumo/libtraci.h>

#include <utility>

#include "api_impl.inc"

namespace uabs::traffic::sumo_detail {

namespace {

void ApiImpl::subscribeSimulation() {
  call("subscribe to departures", [&] {
    S::Simulation::subscribe(std::vector<int>{libsumo::VAR_DEPARTED_VEHICLES_IDS, libsumo::VAR_ARRIVED_VEHICLES_IDS,
                                              libsumo::VAR_TIME, libsumo::VAR_MIN_EXPECTED_VEHICLES});
  });
  if (c_.context_positions) {
    call("context subscription", [&] {
      const auto junctions = S::Junction::getIDList();
      if (junctions.empty()) throw SimulationError(c_.owner + ": the net has no junction for the context subscription");
      context_junction_ = junctions.front();
      const auto b = S::Simulation::getNetBoundary();
      const double reach = 2.0 * std::hypot(b.value[1].x - b.value[0].x, b.value[1].y - b.value[0].y) + 1000.0;
      S::Junction::subscribeContext(context_junction_, libsumo::CMD_GET_VEHICLE_VARIABLE, reach,
                                    std::vector<int>{libsumo::VAR_POSITION});
    });
  }
}

void ApiImpl::launch(const std::vector<std::string>& args) {
  const SumoConfig& cfg = c_.config;
  traci_.startServer(args);
  traci_.beginHandshake(traci_.port(), cfg.connect_timeout_s, "the TraCI handshake");
  try {
    S::Simulation::init(traci_.port(), 3, "localhost", traci_.label());
    // The rest of the start (the handshake's arm replaced the start's).
    traci_.arm(std::max(cfg.step_timeout_s, cfg.connect_timeout_s), "the start");
  } catch (...) {
    traci_.disarm();
    open_ = true;  // so that rethrow's message is complete; close() below cleans up
    traci_.markDead();
    try {
      rethrow("connect to port " + std::to_string(traci_.port()));
    } catch (...) {
      close();
      throw;
    }
  }
  traci_.findSocket();
  if (cfg.num_clients > 1) {
    open_ = true;
    call("SetOrder", [&] { S::Simulation::setOrder(cfg.client_order); });
  }
}

void ApiImpl::connect() {
  const SumoConfig& cfg = c_.config;
  // uabs connects to the server itself (a refused one is tried for connect_timeout_s) and
  // libtraci to the relay that checks every answer before libtraci reads it.
  const int relay_port = traci_.openRelay();
  traci_.beginHandshake(relay_port, cfg.step_timeout_s, "the TraCI handshake (getVersion)");
  try {
    S::Simulation::init(relay_port, 0, "127.0.0.1", traci_.label());
    traci_.disarm();
  } catch (...) {
    traci_.disarm();
    open_ = true;  // so that rethrow's message is complete; close() below cleans up
    traci_.markDead();
    try {
      rethrow("the TraCI handshake (getVersion)");
    } catch (...) {
      close();
      throw;
    }
  }
  // The rest of the start (the handshake's arm replaced the start's).
  traci_.arm(std::max(cfg.step_timeout_s, cfg.connect_timeout_s), "the start");
  open_ = true;
  call("SetOrder", [&] { S::Simulation::setOrder(cfg.client_order); });
}

void ApiImpl::closeTraci() noexcept {
  bool closed = false;
  if (!traci_.dead()) {
    try {
      traci_.arm(5.0, "close");
      S::Simulation::switchConnection(traci_.label());
      S::Simulation::close();
      closed = true;
    } catch (...) {
    }
    traci_.disarm();
  }
  // A launched server with other clients goes on with them after a clean close.
  const bool others = c_.config.server == SumoServer::Launch && c_.config.num_clients > 1 && !c_.config.gui.enabled;
  if (closed && others) {
    released_ = traci_.releaseServer();
  } else {
    traci_.stopServer();
  }
}

std::optional<ServerProcess> ApiImpl::takeServer() noexcept { return std::exchange(released_, std::nullopt); }

void ApiImpl::subscribedDepartures(std::vector<std::string>& departed, std::vector<std::string>& arrived) {
  call("departed/arrived lists", [&] {
    departed.clear();
    arrived.clear();
    const auto results = S::Simulation::getSubscriptionResults();
    sub_time_ = -1.0;
    sub_expected_ = -1;
    for (const auto& [var, value] : results) {
      if (var == libsumo::VAR_TIME) {
        if (const auto* d = dynamic_cast<const libsumo::TraCIDouble*>(value.get())) sub_time_ = d->value;
        continue;
      }
      if (var == libsumo::VAR_MIN_EXPECTED_VEHICLES) {
        if (const auto* n = dynamic_cast<const libsumo::TraCIInt*>(value.get())) sub_expected_ = n->value;
        continue;
      }
      const auto* list = dynamic_cast<const libsumo::TraCIStringList*>(value.get());
      if (!list) continue;
      if (var == libsumo::VAR_DEPARTED_VEHICLES_IDS) departed = list->value;
      if (var == libsumo::VAR_ARRIVED_VEHICLES_IDS) arrived = list->value;
    }
  });
}

void ApiImpl::subscribedPositions(const std::vector<const std::string*>& vehicles, std::vector<Vec2>& out) {
  if (c_.context_positions) {
    call("vehicle positions (context subscription)", [&] {
      const auto all = S::Junction::getContextSubscriptionResults(context_junction_);
      for (std::size_t k = 0; k < vehicles.size(); ++k) {
        // Not in range: not on the road this step (the range covers the whole net).
        out[k] = Vec2(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN());
        const auto it = all.find(*vehicles[k]);
        if (it == all.end()) continue;
        const auto var = it->second.find(libsumo::VAR_POSITION);
        if (var == it->second.end()) continue;
        if (const auto* p = dynamic_cast<const libsumo::TraCIPosition*>(var->second.get())) out[k] = positionOf(*p);
      }
    });
    return;
  }
  call("vehicle positions", [&] {
    const auto all = S::Vehicle::getAllSubscriptionResults();
    for (std::size_t k = 0; k < vehicles.size(); ++k) {
      out[k] = Vec2(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN());
      const auto it = all.find(*vehicles[k]);
      if (it == all.end()) {
        out[k] = Vec2(std::numeric_limits<double>::infinity(), 0.0);  // the subscription ended: the vehicle is gone
        continue;
      }
      const auto var = it->second.find(libsumo::VAR_POSITION);
      if (var == it->second.end()) continue;
      if (const auto* p = dynamic_cast<const libsumo::TraCIPosition*>(var->second.get())) out[k] = positionOf(*p);
    }
  });
}

}  // namespace

std::unique_ptr<Api> makeTraciApi(const Connection& connection) { return std::make_unique<ApiImpl>(connection); }

}  // namespace uabs::traffic::sumo_detail
