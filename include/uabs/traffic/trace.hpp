#pragma once
/// \file trace.hpp
/// Trace record and replay. UABS actions do not change the traffic, so the ground users'
/// positions of a task for one SUMO seed can be recorded once and replayed in every
/// episode that uses that seed: replay gives the live positions bit for bit, at the cost
/// of a memory copy per step.
///
/// File format (version 1, little-endian, all integers unsigned unless said):
/// \verbatim
///   magic        8 bytes  "UABSTRC\0"
///   version      u32      1
///   flags        u32      0 (reserved)
///   step_length  f64      seconds per step
///   sumo_seed    u64      the SUMO --seed the traffic was recorded with
///   key          u32 length + bytes   what traffic this is (the source's identity)
///   source       u32 length + bytes   describe() of the recording source
///   names        u32 count, then per name: u32 length + bytes (SUMO vehicle id)
///   frames       u32 count (= recorded steps + 1: t = 0 .. steps)
///                per frame: u32 n, then n x (u32 name index, f64 x, f64 y)
///   checksum     u64      FNV-1a 64 of every byte before it
/// \endverbatim
/// Positions are stored as the doubles the source gave (no quantisation). A reader
/// rejects a bad magic, an unknown version, a truncated file or a checksum mismatch with
/// an error that names the file.

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "uabs/traffic/traffic_factory.hpp"
#include "uabs/traffic/traffic_source.hpp"

namespace uabs::traffic {

/// One recorded episode of traffic.
struct Trace {
  static constexpr std::uint32_t kVersion = 1;

  double step_length_s = 1.0;
  std::uint64_t sumo_seed = 0;
  std::string key;                 ///< identity of the traffic (config hash etc.)
  std::string source;              ///< describe() of the source it was recorded from
  std::vector<std::string> names;  ///< name table; GroundVehicle::id indexes it
  std::vector<VehicleFrame> frames;  ///< frames[t], t = 0 .. steps()

  int steps() const noexcept { return frames.empty() ? 0 : static_cast<int>(frames.size()) - 1; }
};

/// Serialises a trace (the format above).
std::string encodeTrace(const Trace& trace);
/// Parses a trace; `what` names the origin (a file) in error messages.
Trace decodeTrace(std::string_view bytes, const std::string& what);

/// Writes a trace atomically (writeFileAtomic); throws IoError naming the file.
void writeTrace(const std::filesystem::path& path, const Trace& trace);
/// Reads a trace; throws IoError (cannot read) or Error (malformed) naming the file.
Trace readTrace(const std::filesystem::path& path);

/// Runs `source` from reset(seed) for `steps` steps and records what it yields. Names are
/// numbered in order of first appearance. `sumo_seed` and `key` are stored as given.
Trace recordTrace(TrafficSource& source, std::uint64_t seed, int steps, std::uint64_t sumo_seed = 0,
                  std::string key = {});

/// Replays traces. reset(seed) picks the trace for `seed` (through `lookup`); step()
/// advances through it; stepping past its end throws SimulationError. Vehicle ids index
/// this source's own name table, which grows as traces bring new names, exactly as a live
/// source's does: replaying the traces a live source was recorded from, in the same
/// order, yields the same ids, names and positions.
class TraceReplay final : public TrafficSource {
 public:
  /// Gives the trace for an episode seed (may load, record or throw).
  using Lookup = std::function<std::shared_ptr<const Trace>(std::uint64_t seed)>;

  /// Replays the same trace for every seed.
  explicit TraceReplay(std::shared_ptr<const Trace> trace);
  /// Replays the trace `lookup(seed)` at each reset(seed). `deterministic`: the lookup
  /// gives the same traffic for every seed.
  TraceReplay(Lookup lookup, std::string description, bool deterministic = false);

  void reset(std::uint64_t seed) override;
  void step() override;
  int time() const override { return t_; }
  const VehicleFrame& vehicles() const override;
  const std::string& name(VehicleId id) const override { return names_.at(id); }
  double stepLength() const override { return step_length_s_; }
  bool deterministic() const override { return deterministic_; }
  std::string describe() const override;

  /// The trace of the current episode (nullptr before the first reset).
  const Trace* current() const noexcept { return trace_.get(); }

 private:
  struct Prepared {
    std::shared_ptr<const Trace> trace;
    std::vector<VehicleFrame> frames;  ///< frames with this source's ids, sorted by id
  };
  const Prepared& prepare(const std::shared_ptr<const Trace>& trace);

  std::shared_ptr<const Trace> fixed_;
  Lookup lookup_;
  bool deterministic_ = false;
  std::string description_;
  std::vector<std::string> names_;
  std::unordered_map<std::string, VehicleId> ids_;
  std::map<const Trace*, Prepared> prepared_;  ///< small: one entry per trace seen
  std::shared_ptr<const Trace> trace_;
  const Prepared* prep_ = nullptr;
  double step_length_s_ = 1.0;
  int t_ = 0;
  VehicleFrame empty_;
};

/// Traces shared by every replay source that uses the store (thread-safe). A trace is
/// identified by (key, SUMO seed, steps); get() returns it from memory, else from `dir`
/// (a file of an earlier run, checked against key, seed and length), else records it with
/// `record` and writes it to `dir`. While one thread records or loads a trace, other
/// threads asking for the same one wait for it; recordings are serialised process-wide
/// (libsumo runs one simulation per process). The most recently used `memory_traces`
/// traces stay in memory.
class TraceStore {
 public:
  explicit TraceStore(std::filesystem::path dir = {}, std::size_t memory_traces = 64);
  TraceStore(const TraceStore&) = delete;
  TraceStore& operator=(const TraceStore&) = delete;

  /// The process-wide store for a folder ("" = memory only), created on first use.
  static std::shared_ptr<TraceStore> forDir(const std::filesystem::path& dir);

  std::shared_ptr<const Trace> get(const std::string& key, std::uint64_t sumo_seed, int steps,
                                   const std::function<Trace()>& record);

  const std::filesystem::path& dir() const noexcept { return dir_; }
  /// Traces recorded by this store so far (not loaded from files or memory).
  std::size_t recorded() const;

 private:
  std::filesystem::path dir_;
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable done_;
  std::list<std::pair<std::string, std::shared_ptr<const Trace>>> lru_;  // most recent first
  std::set<std::string> in_flight_;
  std::size_t recorded_ = 0;
};

/// Replays one recorded trace (a live window): every make() is a new TraceReplay of it.
class TraceReplayFactory final : public TrafficFactory {
 public:
  explicit TraceReplayFactory(std::shared_ptr<const Trace> trace) : trace_(std::move(trace)) {}
  std::unique_ptr<TrafficSource> make() const override { return std::make_unique<TraceReplay>(trace_); }

 private:
  std::shared_ptr<const Trace> trace_;
};

/// Makes the live sources a replay source records from (make(): a new live source).
class LiveFactory : public TrafficFactory {
 public:
  /// The SUMO seed a live source uses for episode seed `seed` (so a cached trace can be
  /// found before anything runs).
  virtual std::uint64_t sumoSeed(std::uint64_t seed) const = 0;
  /// True if every episode seed maps to the same SUMO seed.
  virtual bool fixedSeed() const = 0;
  /// What the live source is ("libsumo: default.sumocfg, 23 synthetic ground users").
  virtual std::string describe() const = 0;
};

/// Record-once, replay-after: a source that, for each SUMO seed, gets the trace of `steps`
/// steps from `store` (which runs a live source from `live` once, if no file or memory
/// holds it) and replays it. describe() reads "replay(<live description>)". The live
/// source is destroyed right after recording (it does not hold libsumo).
struct TraceCacheOptions {
  std::string key;                    ///< identity of the traffic (part of the file name, hashed)
  int steps = 300;                    ///< steps to record per seed (the episode horizon T)
  std::shared_ptr<TraceStore> store;  ///< null = TraceStore::forDir("") (memory only, process-wide)
};

std::unique_ptr<TrafficSource> makeRecordReplay(std::shared_ptr<LiveFactory> live, TraceCacheOptions options);

/// The file name a cached trace gets: "<hash of key>-seed<sumo_seed>-T<steps>.uabstrace".
std::string traceFileName(std::string_view key, std::uint64_t sumo_seed, int steps);

}  // namespace uabs::traffic
