#include "uabs/service/spool.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/tasks/task_kinds.hpp"

namespace uabs::service {

namespace fs = std::filesystem;

namespace {
constexpr const char* kTakenPrefix = ".uabs-taken-";

std::int64_t nowNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
}  // namespace

bool isInProgressName(const std::string& name) {
  if (name.empty() || name[0] == '.') return true;
  return tasks::endsWith(name, ".tmp") || tasks::endsWith(name, ".part") || tasks::endsWith(name, ".partial") || name.back() == '~';
}

std::vector<SpoolFile> scanSpool(const fs::path& spool, double settle_s, bool* settling) {
  std::vector<SpoolFile> out;
  if (settling != nullptr) *settling = false;
  std::error_code ec;
  if (!fs::is_directory(spool, ec)) return out;
  const std::int64_t now = nowNs();
  const auto settle_ns = static_cast<std::int64_t>(settle_s * 1e9);
  for (const auto& e : fs::directory_iterator(spool, ec)) {
    const std::string name = e.path().filename().string();
    if (isInProgressName(name)) continue;
    // lstat: a symbolic link is taken as the link (and failed: it is never followed);
    // FIFOs, sockets and devices are taken to fail with a reason; folders stay.
    struct stat st {};
    if (::lstat(e.path().c_str(), &st) != 0 || S_ISDIR(st.st_mode)) continue;
    const std::int64_t mtime = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
    if (settle_ns > 0 && now - mtime < settle_ns) {
      if (settling != nullptr) *settling = true;
      continue;
    }
    const std::int64_t ctime = static_cast<std::int64_t>(st.st_ctim.tv_sec) * 1000000000LL + st.st_ctim.tv_nsec;
    out.push_back({e.path(), name, ctime});
  }
  std::sort(out.begin(), out.end(), [](const SpoolFile& a, const SpoolFile& b) {
    return a.arrival_ns != b.arrival_ns ? a.arrival_ns < b.arrival_ns : a.name < b.name;
  });
  return out;
}

std::string seqName(int seq, const std::string& name) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d-", seq);
  return buf + name;
}

std::string takenName(int seq, const std::string& name) { return kTakenPrefix + seqName(seq, name); }

std::optional<TakenName> parseTakenName(const std::string& f) {
  const std::string prefix = kTakenPrefix;
  if (f.rfind(prefix, 0) != 0) return std::nullopt;
  const std::string rest = f.substr(prefix.size());
  const auto dash = rest.find('-');
  if (dash == std::string::npos || dash == 0) return std::nullopt;
  for (std::size_t k = 0; k < dash; ++k)
    if (!std::isdigit(static_cast<unsigned char>(rest[k]))) return std::nullopt;
  return TakenName{std::stoi(rest.substr(0, dash)), rest.substr(dash + 1)};
}

}  // namespace uabs::service
