#include "uabs/service/crash_guard.hpp"
#include "uabs/tasks/task_notes.hpp"

#include <spdlog/sinks/rotating_file_sink.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "uabs/core/files.hpp"
#include "uabs/core/utf8.hpp"
#include "uabs/service/spool.hpp"
#include "uabs/service/spool_guard.hpp"
#include "uabs/traffic/net_version.hpp"

namespace uabs::service {

namespace fs = std::filesystem;
using config::Json;

namespace {

fs::path workOf(const fs::path& state, int seq) { return state / "work" / seqName(seq, "").substr(0, 6); }

std::vector<std::string> lastLines(const fs::path& file, int n) {
  std::ifstream in(file, std::ios::binary);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 64 * 1024);
  in.seekg(from);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(sanitizeUtf8(line));
  if (from > 0 && !lines.empty()) lines.erase(lines.begin());  // a cut first line
  if (static_cast<int>(lines.size()) > n) lines.erase(lines.begin(), lines.end() - n);
  return lines;
}

}  // namespace

Json logTails(const fs::path& folder, int lines) {
  Json out = Json::array();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return out;
  std::vector<std::pair<fs::file_time_type, fs::path>> logs;
  for (auto it = fs::recursive_directory_iterator(folder, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec) || it->path().extension() != ".log" || it->file_size(ec) == 0) continue;
    logs.emplace_back(it->last_write_time(ec), it->path());
  }
  std::sort(logs.begin(), logs.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t k = 0; k < logs.size() && k < 3; ++k)
    out.push_back({{"file", sanitizeUtf8(logs[k].second.string())}, {"lines", lastLines(logs[k].second, lines)}});
  return out;
}

ServiceLog::ServiceLog(const fs::path& state) : file_(state / "logs" / "service.log") {
  try {
    makeDirectories(file_.parent_path());
    std::error_code ec;
    start_ = fs::exists(file_, ec) ? fs::file_size(file_, ec) : 0;
    auto sink = std::make_shared<spdlog::sinks::rotating_file_sink_mt>(file_.string(), 4u << 20, 2);
    sink->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%P] %l %v");
    spdlog::default_logger()->sinks().push_back(sink);
    spdlog::default_logger()->flush_on(spdlog::level::info);
    sink_ = sink;
  } catch (const std::exception& e) {
    spdlog::warn("serve: no service log in {}: {}", file_.string(), e.what());
  }
}

ServiceLog::~ServiceLog() {
  if (!sink_) return;
  auto& sinks = spdlog::default_logger()->sinks();
  sinks.erase(std::remove_if(sinks.begin(), sinks.end(), [&](const spdlog::sink_ptr& s) { return s.get() == sink_.get(); }),
              sinks.end());
}

std::vector<std::string> ServiceLog::previousRunTail(int lines) const {
  std::ifstream in(file_, std::ios::binary);
  if (!in || start_ == 0) return {};
  const auto end = static_cast<std::streamoff>(start_);
  const std::streamoff from = std::max<std::streamoff>(0, end - 64 * 1024);
  in.seekg(from);
  std::string text(static_cast<std::size_t>(end - from), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  std::vector<std::string> out;
  std::size_t at = 0;
  for (std::size_t nl; (nl = text.find('\n', at)) != std::string::npos; at = nl + 1) out.push_back(sanitizeUtf8(text.substr(at, nl - at)));
  if (from > 0 && !out.empty()) out.erase(out.begin());  // a cut first line
  if (static_cast<int>(out.size()) > lines) out.erase(out.begin(), out.end() - lines);
  return out;
}

int failCrashLoops(Journal& journal, const fs::path& state, const fs::path& spool, int retries, const ServiceLog* log) {
  std::vector<int> looping;
  for (const auto& [seq, r] : journal.tasks())
    if (r.status == TaskStatus::Queued && r.crashes >= retries + 1) looping.push_back(seq);
  for (int seq : looping) {
    const TaskRecord r = *journal.find(seq);
    const std::string base = seqName(seq, r.name);
    Json reason{{"seq", seq}, {"source", r.source}, {"name", r.name}};
    reason["file"] = r.source == "spool" ? (spool / r.name).string() : std::string();
    if (r.generator_index >= 0) reason["generator_index"] = r.generator_index;
    reason["kind"] = r.kind;
    reason["error"] = "crash";
    reason["cause"] = "crash";
    reason["field"] = "";
    reason["message"] = "the service process died during each of the " + std::to_string(r.crashes) +
                        " attempts of this task (abort, crash, out of memory or kill -9; --retries " +
                        std::to_string(retries) + " allows " + std::to_string(retries + 1) +
                        "); it is not run again";
    reason["attempts"] = r.attempts;
    reason["crashes"] = r.crashes;
    reason["logs"] = logTails(workOf(state, seq));
    if (log != nullptr) {
      const auto tail = log->previousRunTail(20);
      if (!tail.empty()) reason["logs"].push_back({{"file", (state / "logs" / "service.log").string()}, {"lines", tail}});
    }
    tasks::addTaskNotes(reason, workOf(state, seq));
    reason["time"] = utcNow();
    if (!r.file.empty()) reason["kept_as"] = (state / "failed" / base).string();
    writeFileAtomic(state / "failed" / (base + ".reason.json"), safeDump(reason, 2) + "\n");
    if (!r.file.empty() && entryExists(r.file)) moveFile(r.file, state / "failed" / base);
    journal.failed(seq, reason);
    spdlog::error("serve: task {} ({}) failed: it crashed the service in {} attempts; the queue moves on", seq, r.name,
                  r.crashes);
  }
  return static_cast<int>(looping.size());
}

void abortIfTestCrashTask(const std::string& task_name) {
  const char* name = std::getenv("UABS_TEST_ABORT_TASK");
  if (name != nullptr && *name != '\0' && task_name == name) {
    spdlog::critical("UABS_TEST_ABORT_TASK={}: aborting the process (test)", name);
    const rlimit no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    std::abort();
  }
}


}  // namespace uabs::service
