#pragma once
/// \file traffic_factory.hpp
/// The one factory concept of the traffic layer: a TrafficFactory makes new sources over
/// the same traffic, so that every (seed, method) pair running in parallel gets a source
/// of its own (the same scripted pattern, the same SUMO scenario and seeds, the same
/// recorded trace). A task (tasks::TaskInstance) holds one; the factories of this layer:
///   ScriptedTrafficFactory  scripted_traffic.hpp: the toy, scripted task files
///   SumoTrafficFactory      sumo_traffic.hpp: SUMO, live or recorded once and replayed
///   TraceReplayFactory      trace.hpp: one recorded trace (a live window)
///   LiveFactory             trace.hpp: live sources a replay records from (it also
///                           tells the SUMO seed of an episode seed)

#include <memory>

#include "uabs/traffic/traffic_source.hpp"

namespace uabs::traffic {

class TrafficFactory {
 public:
  virtual ~TrafficFactory() = default;
  /// A new source (thread-safe: make() may be called concurrently).
  virtual std::unique_ptr<TrafficSource> make() const = 0;
};

}  // namespace uabs::traffic
