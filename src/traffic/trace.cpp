// Traffic traces: the binary format, recording, replay and the record-once store.
#include "uabs/traffic/trace.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <list>
#include <mutex>
#include <exception>
#include <system_error>

#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"

namespace uabs::traffic {

namespace {

constexpr char kMagic[8] = {'U', 'A', 'B', 'S', 'T', 'R', 'C', '\0'};

// The format is little-endian; core's ByteWriter/ByteReader use the host's byte order.
static_assert(std::endian::native == std::endian::little, "uabs traces need a little-endian host");

/// Reads the trace's fields with core's ByteReader; a short read is an Error that names
/// the trace, the byte offset and the field being read.
class In {
 public:
  In(std::string_view b, const std::string& what) : r_(b, what), what_(what) {}
  void need(std::size_t n, const char* reading) const {
    if (r_.remaining() < n)
      throw Error(what_ + ": trace truncated at byte " + std::to_string(r_.position()) + " (reading " + reading + ")");
  }
  std::uint32_t u32(const char* reading) {
    need(4, reading);
    return r_.get<std::uint32_t>();
  }
  std::uint64_t u64(const char* reading) {
    need(8, reading);
    return r_.get<std::uint64_t>();
  }
  double f64(const char* reading) { return std::bit_cast<double>(u64(reading)); }
  std::string str(const char* reading) {
    const std::uint32_t n = u32(reading);
    need(n, reading);
    std::string s(n, '\0');
    r_.getBytes(s.data(), n);
    return s;
  }
  void raw(char* out, std::size_t n, const char* reading) {
    need(n, reading);
    r_.getBytes(out, n);
  }
  std::size_t pos() const noexcept { return r_.position(); }
  std::size_t left() const noexcept { return r_.remaining(); }

 private:
  ByteReader r_;
  const std::string& what_;
};

}  // namespace

std::string encodeTrace(const Trace& trace) {
  ByteWriter o;
  o.putBytes(kMagic, sizeof kMagic);
  o.put<std::uint32_t>(Trace::kVersion);
  o.put<std::uint32_t>(0);
  o.put<double>(trace.step_length_s);
  o.put<std::uint64_t>(trace.sumo_seed);
  o.putString(trace.key);
  o.putString(trace.source);
  o.put(static_cast<std::uint32_t>(trace.names.size()));
  for (const auto& n : trace.names) o.putString(n);
  o.put(static_cast<std::uint32_t>(trace.frames.size()));
  std::size_t total = 0;
  for (const auto& f : trace.frames) total += f.size();
  o.reserve(o.size() + 4 * trace.frames.size() + 20 * total + 8);
  for (const auto& f : trace.frames) {
    o.put(static_cast<std::uint32_t>(f.size()));
    for (const auto& v : f) {
      if (v.id >= trace.names.size())
        throw Error("trace: vehicle index " + std::to_string(v.id) + " outside the name table (" +
                    std::to_string(trace.names.size()) + " names)");
      o.put<std::uint32_t>(v.id);
      o.put<double>(v.position.x());
      o.put<double>(v.position.y());
    }
  }
  o.put<std::uint64_t>(fnv1a64(o.bytes()));
  return o.release();
}

Trace decodeTrace(std::string_view bytes, const std::string& what) {
  In in(bytes, what);
  char magic[sizeof kMagic];
  in.raw(magic, sizeof kMagic, "magic");
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0) throw Error(what + ": not a uabs trace (bad magic)");
  const std::uint32_t version = in.u32("version");
  if (version != Trace::kVersion)
    throw Error(what + ": trace format version " + std::to_string(version) + " is not supported (this build reads version " +
                std::to_string(Trace::kVersion) + "); record it again");
  if (bytes.size() < 8 + sizeof kMagic) throw Error(what + ": trace truncated (no checksum)");
  const std::string_view body = bytes.substr(0, bytes.size() - 8);
  {
    In tail(bytes.substr(bytes.size() - 8), what);
    if (tail.u64("checksum") != fnv1a64(body))
      throw Error(what + ": trace checksum mismatch (the file is damaged or truncated)");
  }
  In b(body, what);
  char magic_again[sizeof kMagic];
  b.raw(magic_again, sizeof kMagic, "magic");
  b.u32("version");
  b.u32("flags");
  Trace t;
  t.step_length_s = b.f64("step length");
  t.sumo_seed = b.u64("sumo seed");
  t.key = b.str("key");
  t.source = b.str("source");
  const std::uint32_t n_names = b.u32("name count");
  if (n_names > b.left() / 4) throw Error(what + ": trace name count " + std::to_string(n_names) + " exceeds the file");
  t.names.reserve(n_names);
  for (std::uint32_t k = 0; k < n_names; ++k) t.names.push_back(b.str("names"));
  const std::uint32_t n_frames = b.u32("frame count");
  if (n_frames > b.left() / 4) throw Error(what + ": trace frame count " + std::to_string(n_frames) + " exceeds the file");
  t.frames.resize(n_frames);
  for (std::uint32_t f = 0; f < n_frames; ++f) {
    const std::uint32_t n = b.u32("frame");
    if (n > b.left() / 20) throw Error(what + ": trace frame " + std::to_string(f) + " is truncated");
    auto& frame = t.frames[f];
    frame.resize(n);
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t id = b.u32("frame");
      if (id >= n_names)
        throw Error(what + ": trace frame " + std::to_string(f) + " names vehicle index " + std::to_string(id) + " of " +
                    std::to_string(n_names));
      const double x = b.f64("frame");
      const double y = b.f64("frame");
      frame[k] = {id, Vec2(x, y)};
    }
  }
  if (b.left() != 0) throw Error(what + ": " + std::to_string(b.left()) + " unexpected bytes after the last frame");
  return t;
}

void writeTrace(const std::filesystem::path& path, const Trace& trace) { writeFileAtomic(path, encodeTrace(trace)); }

Trace readTrace(const std::filesystem::path& path) { return decodeTrace(readFile(path), path.string()); }

Trace recordTrace(TrafficSource& source, std::uint64_t seed, int steps, std::uint64_t sumo_seed, std::string key) {
  if (steps < 0) throw Error("recordTrace: steps must be >= 0");
  Trace t;
  t.step_length_s = source.stepLength();
  t.sumo_seed = sumo_seed;
  t.key = std::move(key);
  t.frames.reserve(static_cast<std::size_t>(steps) + 1);
  std::unordered_map<VehicleId, VehicleId> local;
  auto capture = [&] {
    VehicleFrame f;
    f.reserve(source.vehicles().size());
    for (const auto& v : source.vehicles()) {
      auto [it, fresh] = local.try_emplace(v.id, static_cast<VehicleId>(t.names.size()));
      if (fresh) t.names.push_back(source.name(v.id));
      f.push_back({it->second, v.position});
    }
    t.frames.push_back(std::move(f));
  };
  source.reset(seed);
  capture();
  for (int k = 0; k < steps; ++k) {
    source.step();
    capture();
  }
  t.source = source.describe();
  return t;
}

std::string traceFileName(std::string_view key, std::uint64_t sumo_seed, int steps) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(key)));
  return std::string(hex) + "-seed" + std::to_string(sumo_seed) + "-T" + std::to_string(steps) + ".uabstrace";
}

// --- TraceReplay ---------------------------------------------------------------------

TraceReplay::TraceReplay(std::shared_ptr<const Trace> trace)
    : fixed_(std::move(trace)), deterministic_(true) {
  if (!fixed_) throw Error("TraceReplay: no trace");
  description_ = "replay: " + (fixed_->source.empty() ? std::string("trace") : fixed_->source) + ", seed " +
                 std::to_string(fixed_->sumo_seed) + ", " + std::to_string(fixed_->steps()) + " steps";
  step_length_s_ = fixed_->step_length_s;
}

TraceReplay::TraceReplay(Lookup lookup, std::string description, bool deterministic)
    : lookup_(std::move(lookup)), deterministic_(deterministic), description_(std::move(description)) {
  if (!lookup_) throw Error("TraceReplay: no lookup");
}

const TraceReplay::Prepared& TraceReplay::prepare(const std::shared_ptr<const Trace>& trace) {
  // Forget traces nobody else holds any more (keeps the map small).
  for (auto it = prepared_.begin(); it != prepared_.end();) {
    if (it->second.trace.use_count() == 1 && it->second.trace != trace) {
      it = prepared_.erase(it);
    } else {
      ++it;
    }
  }
  auto found = prepared_.find(trace.get());
  if (found != prepared_.end()) return found->second;
  Prepared p;
  p.trace = trace;
  std::vector<VehicleId> global(trace->names.size(), 0);
  std::vector<bool> mapped(trace->names.size(), false);
  p.frames.reserve(trace->frames.size());
  for (const auto& f : trace->frames) {
    VehicleFrame g;
    g.reserve(f.size());
    for (const auto& v : f) {
      if (!mapped[v.id]) {
        const auto& n = trace->names[v.id];
        auto [it, fresh] = ids_.try_emplace(n, static_cast<VehicleId>(names_.size()));
        if (fresh) names_.push_back(n);
        global[v.id] = it->second;
        mapped[v.id] = true;
      }
      g.push_back({global[v.id], v.position});
    }
    std::stable_sort(g.begin(), g.end(), [](const GroundVehicle& a, const GroundVehicle& b) { return a.id < b.id; });
    p.frames.push_back(std::move(g));
  }
  return prepared_.emplace(trace.get(), std::move(p)).first->second;
}

void TraceReplay::reset(std::uint64_t seed) {
  auto trace = fixed_ ? fixed_ : lookup_(seed);
  if (!trace) throw SimulationError(description_ + ": no trace for seed " + std::to_string(seed));
  if (trace->frames.empty()) throw SimulationError(description_ + ": trace for seed " + std::to_string(seed) + " is empty");
  prep_ = &prepare(trace);
  trace_ = std::move(trace);
  step_length_s_ = trace_->step_length_s;
  t_ = 0;
}

void TraceReplay::step() {
  if (!prep_) throw SimulationError(description_ + ": step() before reset()");
  if (t_ >= trace_->steps())
    throw SimulationError(description_ + ": step " + std::to_string(t_ + 1) + " asked for, but the trace (SUMO seed " +
                          std::to_string(trace_->sumo_seed) + ") holds " + std::to_string(trace_->steps()) +
                          " steps; record it for the full horizon");
  ++t_;
}

const VehicleFrame& TraceReplay::vehicles() const { return prep_ ? prep_->frames[static_cast<std::size_t>(t_)] : empty_; }

std::string TraceReplay::describe() const {
  if (trace_ && !fixed_) return description_ + ", SUMO seed " + std::to_string(trace_->sumo_seed);
  return description_;
}

// --- record once, replay after -------------------------------------------------------

TraceStore::TraceStore(std::filesystem::path dir, std::size_t memory_traces)
    : dir_(std::move(dir)), capacity_(std::max<std::size_t>(memory_traces, 1)) {}

std::shared_ptr<TraceStore> TraceStore::forDir(const std::filesystem::path& dir) {
  static std::mutex registry_mutex;
  static std::map<std::string, std::weak_ptr<TraceStore>> registry;
  std::error_code ec;
  const std::string name = dir.empty() ? std::string() : std::filesystem::absolute(dir, ec).lexically_normal().string();
  std::lock_guard lock(registry_mutex);
  auto& slot = registry[name];
  if (auto s = slot.lock()) return s;
  auto s = std::make_shared<TraceStore>(name);
  slot = s;
  return s;
}

std::size_t TraceStore::recorded() const {
  std::lock_guard lock(mutex_);
  return recorded_;
}

std::shared_ptr<const Trace> TraceStore::get(const std::string& key, std::uint64_t sumo_seed, int steps,
                                             const std::function<Trace()>& record) {
  const std::string id = key + "\n" + std::to_string(sumo_seed) + "\n" + std::to_string(steps);
  std::unique_lock lock(mutex_);
  for (;;) {
    const auto it = std::find_if(lru_.begin(), lru_.end(), [&](const auto& e) { return e.first == id; });
    if (it != lru_.end()) {
      lru_.splice(lru_.begin(), lru_, it);
      return lru_.front().second;
    }
    if (in_flight_.count(id) == 0) break;
    done_.wait(lock);  // another thread is loading or recording this trace
  }
  in_flight_.insert(id);
  lock.unlock();

  std::shared_ptr<const Trace> trace;
  std::exception_ptr error;
  bool fresh = false;
  try {
    std::filesystem::path file;
    if (!dir_.empty()) {
      file = dir_ / traceFileName(key, sumo_seed, steps);
      std::error_code ec;
      if (std::filesystem::exists(file, ec)) {
        auto t = std::make_shared<Trace>(readTrace(file));
        if (t->key != key || t->sumo_seed != sumo_seed || t->steps() != steps)
          throw Error(file.string() + ": trace does not match this task (key, seed or length differ); delete it to record anew");
        trace = std::move(t);
      }
    }
    if (!trace) {
      static std::mutex recording;  // one recording at a time in the process (libsumo)
      std::lock_guard one(recording);
      auto t = std::make_shared<Trace>(record());
      if (!file.empty()) {
        makeDirectories(dir_);
        writeTrace(file, *t);
      }
      trace = std::move(t);
      fresh = true;
    }
  } catch (...) {
    error = std::current_exception();
  }

  lock.lock();
  in_flight_.erase(id);
  if (trace) {
    lru_.emplace_front(id, trace);
    while (lru_.size() > capacity_) lru_.pop_back();
    if (fresh) ++recorded_;
  }
  lock.unlock();
  done_.notify_all();
  if (error) std::rethrow_exception(error);
  return trace;
}

std::unique_ptr<TrafficSource> makeRecordReplay(std::shared_ptr<LiveFactory> live, TraceCacheOptions options) {
  if (!live) throw Error("makeRecordReplay: no live factory");
  if (options.steps < 0) throw Error("makeRecordReplay: steps must be >= 0");
  auto store = options.store ? options.store : TraceStore::forDir({});
  const bool fixed = live->fixedSeed();
  const std::string description = "replay(" + live->describe() + ")";
  auto lookup = [live, store, key = options.key, steps = options.steps](std::uint64_t seed) {
    const std::uint64_t sumo_seed = live->sumoSeed(seed);
    return store->get(key, sumo_seed, steps, [&] {
      auto source = live->make();
      return recordTrace(*source, seed, steps, sumo_seed, key);
    });
  };
  return std::make_unique<TraceReplay>(std::move(lookup), description, fixed);
}

}  // namespace uabs::traffic
