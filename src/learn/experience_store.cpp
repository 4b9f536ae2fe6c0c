#include "uabs/learn/experience_store.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"

namespace uabs::learn {

namespace fs = std::filesystem;

namespace {
constexpr std::string_view kMagic = "UABSEXP1";
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 4 + 4;

void readAt(std::ifstream& in, std::uint64_t offset, void* out, std::size_t n, const fs::path& file) {
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
  if (!in) throw IoError(file.string() + ": truncated experience file");
}
}  // namespace

ExperienceStore::ExperienceStore(fs::path folder) : folder_(std::move(folder)) {
  makeDirectories(folder_);
  std::vector<std::int64_t> keys;
  for (const auto& entry : fs::directory_iterator(folder_)) {
    const std::string name = entry.path().filename().string();
    long long key = 0;
    char tail = 0;
    if (std::sscanf(name.c_str(), "task_%lld.exp%c", &key, &tail) == 1 && name.size() > 4 &&
        name.substr(name.size() - 4) == ".exp")
      keys.push_back(key);
  }
  std::sort(keys.begin(), keys.end());
  for (auto k : keys) index_.push_back(readHeader(fileOf(k), k));
}

fs::path ExperienceStore::fileOf(std::int64_t key) const {
  char name[48];
  std::snprintf(name, sizeof name, "task_%06lld.exp", static_cast<long long>(key));
  return folder_ / name;
}

ExperienceStore::Entry ExperienceStore::readHeader(const fs::path& file, std::int64_t key) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file.string() + ": cannot open experience file");
  std::string head(kHeaderBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (!in) throw IoError(file.string() + ": truncated experience file");
  ByteReader r(head, file.string());
  r.expectHeader(kMagic, kVersion);
  r.get<std::uint32_t>();  // dim
  const auto n = r.get<std::uint32_t>();
  const auto skilled = r.get<std::uint32_t>();
  if (n == 0 || skilled >= n) throw IoError(file.string() + ": bad episode count or skilled index");
  return {key, static_cast<int>(n), static_cast<int>(skilled)};
}

void ExperienceStore::add(std::int64_t key, const std::vector<env::Experience>& set, int skilled) {
  if (set.empty()) throw Error("experience store: empty experience set for task " + std::to_string(key));
  if (skilled < 0 || skilled >= static_cast<int>(set.size())) throw Error("experience store: skilled index out of range");
  const auto dim = static_cast<std::uint32_t>(set.front().states.cols());
  ByteWriter w;
  w.putBytes(kMagic.data(), 8);
  w.put(kVersion);
  w.put(dim);
  w.put(static_cast<std::uint32_t>(set.size()));
  w.put(static_cast<std::uint32_t>(skilled));
  const std::size_t table = w.size();
  for (std::size_t n = 0; n <= set.size(); ++n) w.put(std::uint64_t{0});  // patched below
  std::vector<std::uint64_t> offsets;
  for (const auto& e : set) {
    offsets.push_back(w.size());
    const auto T = static_cast<std::uint32_t>(e.actions.size());
    if (e.states.cols() != dim || e.states.rows() != T) throw Error("experience store: inconsistent episode shapes");
    w.put(T);
    for (std::uint32_t t = 0; t < T; ++t)
      for (std::uint32_t j = 0; j < dim; ++j) w.put(static_cast<float>(e.states(t, j)));
    for (std::uint32_t t = 0; t < T; ++t) w.put(static_cast<std::int32_t>(e.actions[t]));
    for (std::uint32_t t = 0; t < T; ++t) w.put(static_cast<float>(e.rewards[t]));
    for (std::uint32_t t = 0; t < T; ++t) w.put(e.behaviour[t]);
  }
  offsets.push_back(w.size());
  std::string bytes = w.bytes();
  std::memcpy(bytes.data() + table, offsets.data(), offsets.size() * sizeof(std::uint64_t));
  writeFileAtomic(fileOf(key), bytes);
  const Entry e{key, static_cast<int>(set.size()), skilled};
  const auto it = std::find_if(index_.begin(), index_.end(), [&](const Entry& x) { return x.key == key; });
  if (it != index_.end())
    *it = e;
  else
    index_.push_back(e);
}

void ExperienceStore::remove(std::int64_t key) {
  const auto it = std::find_if(index_.begin(), index_.end(), [&](const Entry& x) { return x.key == key; });
  if (it == index_.end()) return;
  std::error_code ec;
  fs::remove(fileOf(key), ec);
  index_.erase(it);
}

std::vector<std::int64_t> ExperienceStore::keys() const {
  std::vector<std::int64_t> out;
  out.reserve(index_.size());
  for (const auto& e : index_) out.push_back(e.key);
  return out;
}

bool ExperienceStore::contains(std::int64_t key) const {
  return std::any_of(index_.begin(), index_.end(), [&](const Entry& x) { return x.key == key; });
}

const ExperienceStore::Entry& ExperienceStore::entry(std::int64_t key) const {
  const auto it = std::find_if(index_.begin(), index_.end(), [&](const Entry& x) { return x.key == key; });
  if (it == index_.end()) throw Error("experience store: no task " + std::to_string(key));
  return *it;
}

int ExperienceStore::episodeCount(std::int64_t key) const { return entry(key).episodes; }
int ExperienceStore::skilledIndex(std::int64_t key) const { return entry(key).skilled; }

env::Experience ExperienceStore::loadEpisode(std::int64_t key, int n) const {
  const Entry& en = entry(key);
  if (n < 0 || n >= en.episodes) throw Error("experience store: episode index out of range");
  const fs::path file = fileOf(key);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file.string() + ": cannot open experience file");
  std::uint32_t dim = 0;
  readAt(in, 12, &dim, sizeof dim, file);
  std::uint64_t offset = 0;
  readAt(in, kHeaderBytes + static_cast<std::uint64_t>(n) * 8, &offset, sizeof offset, file);
  std::uint32_t T = 0;
  readAt(in, offset, &T, sizeof T, file);
  const std::size_t cells = static_cast<std::size_t>(T) * dim;
  std::vector<float> states(cells);
  std::vector<std::int32_t> actions(T);
  std::vector<float> rewards(T);
  env::Experience e;
  e.behaviour.resize(T);
  in.read(reinterpret_cast<char*>(states.data()), static_cast<std::streamsize>(cells * sizeof(float)));
  in.read(reinterpret_cast<char*>(actions.data()), static_cast<std::streamsize>(T * sizeof(std::int32_t)));
  in.read(reinterpret_cast<char*>(rewards.data()), static_cast<std::streamsize>(T * sizeof(float)));
  in.read(reinterpret_cast<char*>(e.behaviour.data()), static_cast<std::streamsize>(T * sizeof(double)));
  if (!in) throw IoError(file.string() + ": truncated experience file");
  e.states = Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
                 states.data(), static_cast<Eigen::Index>(T), static_cast<Eigen::Index>(dim))
                 .cast<double>();
  e.actions.assign(actions.begin(), actions.end());
  e.rewards = Eigen::Map<Eigen::VectorXf>(rewards.data(), static_cast<Eigen::Index>(T)).cast<double>();
  return e;
}

std::uint64_t ExperienceStore::bytesOnDisk() const {
  std::uint64_t total = 0;
  for (const auto& e : index_) {
    std::error_code ec;
    const auto s = fs::file_size(fileOf(e.key), ec);
    if (!ec) total += s;
  }
  return total;
}

}  // namespace uabs::learn
