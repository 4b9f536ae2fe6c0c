#pragma once
/// \file experience_store.hpp
/// CoMPS's memory of past tasks (Section III-B): for each task i the full experience set
/// E_i = {[e_{i,n}, pi_{i,n}]}_{n=1..N} (eq. (11)-(12)) and the index n* of its skilled
/// episode (E*_i). Old tasks are never simulated again: this store is all that is left
/// of them.
///
/// One binary file per task in a folder, written atomically; in memory only a small
/// index (task key, N, n*), so memory stays flat however many tasks the service has
/// seen. An episode is read from disk when a meta-update samples it.
///
/// File format "UABSEXP1" version 1 (little-endian):
///   magic[8] u32 version | u32 dim | u32 N | u32 skilled | u64 offset[N + 1]
///   per episode: u32 T | f32 states[T][dim] | i32 actions[T] | f32 rewards[T] | f64 behaviour[T]
/// States are stored as float32; the episode runner rounds them to float before the
/// policy sees them, so a reloaded episode is bit-identical to the one that was played.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "uabs/env/experience.hpp"

namespace uabs::learn {

class ExperienceStore {
 public:
  /// Opens (and creates) `folder`; tasks already stored there are indexed (resume).
  explicit ExperienceStore(std::filesystem::path folder);

  /// Stores the full set of task `key` with skilled episode `skilled`; replaces an earlier
  /// entry with the same key.
  void add(std::int64_t key, const std::vector<env::Experience>& full_set, int skilled);
  /// Forgets a task (deletes its file).
  void remove(std::int64_t key);

  std::size_t size() const noexcept { return index_.size(); }
  bool empty() const noexcept { return index_.empty(); }
  /// The stored task keys, in the order they were added (resumed ones by key).
  std::vector<std::int64_t> keys() const;
  bool contains(std::int64_t key) const;
  int episodeCount(std::int64_t key) const;
  int skilledIndex(std::int64_t key) const;

  /// Episode n of task `key`: states, actions, rewards and behaviour probabilities.
  env::Experience loadEpisode(std::int64_t key, int n) const;
  env::Experience loadSkilled(std::int64_t key) const { return loadEpisode(key, skilledIndex(key)); }

  std::uint64_t bytesOnDisk() const;
  const std::filesystem::path& folder() const noexcept { return folder_; }
  std::filesystem::path fileOf(std::int64_t key) const;

 private:
  struct Entry {
    std::int64_t key;
    int episodes;
    int skilled;
  };
  const Entry& entry(std::int64_t key) const;
  static Entry readHeader(const std::filesystem::path& file, std::int64_t key);

  std::filesystem::path folder_;
  std::vector<Entry> index_;
};

}  // namespace uabs::learn
