#include "uabs/service/journal.hpp"

#include <chrono>
#include <ctime>
#include <fstream>

#include "uabs/core/error.hpp"

namespace uabs::service {

namespace fs = std::filesystem;
using config::Json;

const char* statusName(TaskStatus s) noexcept {
  switch (s) {
    case TaskStatus::Queued: return "queued";
    case TaskStatus::Running: return "running";
    case TaskStatus::Done: return "done";
    case TaskStatus::Failed: return "failed";
  }
  return "?";
}

std::string utcNow() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

namespace {

/// Applies one journal line to a task table (shared by Journal and replayJournal).
void applyLine(std::map<int, TaskRecord>& tasks, const Json& j, int& next_seq, int& generator_count) {
  if (!j.is_object() || !j.contains("event") || !j.contains("seq")) return;
  const std::string event = j.value("event", "");
  const int seq = j.value("seq", -1);
  if (seq < 0) return;
  if (event == "queued") {
    TaskRecord r;
    r.seq = seq;
    r.source = j.value("source", "");
    r.name = j.value("name", "");
    r.file = j.value("file", "");
    r.kind = j.value("kind", "");
    r.generator_index = j.value("generator_index", -1);
    if (r.generator_index >= 0) generator_count = std::max(generator_count, r.generator_index + 1);
    tasks[seq] = r;
    next_seq = std::max(next_seq, seq + 1);
    return;
  }
  const auto it = tasks.find(seq);
  if (it == tasks.end()) return;
  TaskRecord& r = it->second;
  if (event == "started") {
    r.status = TaskStatus::Running;
    r.attempts += 1;
    r.attempt = j.value("attempt", "");
    r.index = j.value("index", -1);
  } else if (event == "aborted") {
    if (r.status == TaskStatus::Running) r.status = TaskStatus::Queued;
    if (j.value("cause", "") == "simulation") r.simulation_failures += 1;
    if (j.value("cause", "") == "crash") r.crashes += 1;
  } else if (event == "done") {
    r.status = TaskStatus::Done;
    r.completed_attempt = j.value("attempt", "");
    r.index = j.value("index", -1);
    r.result = j.value("result", Json::object());
  } else if (event == "failed") {
    r.status = TaskStatus::Failed;
    r.failure = j.value("reason", Json::object());
  }
}

std::map<int, TaskRecord> readAll(const fs::path& file, int& next_seq, int& generator_count) {
  std::map<int, TaskRecord> tasks;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const Json j = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) continue;
    applyLine(tasks, j, next_seq, generator_count);
  }
  return tasks;
}

}  // namespace

std::map<int, TaskRecord> replayJournal(const fs::path& file) {
  int next = 0;
  int gen = 0;
  return readAll(file, next, gen);
}

Journal::Journal(const fs::path& file) : file_(file), out_(file) {
  // Open first: JsonlWriter cuts a torn last line, so the replay sees whole lines only.
  tasks_ = readAll(file_, next_seq_, generator_count_);
}

const TaskRecord* Journal::find(int seq) const {
  const auto it = tasks_.find(seq);
  return it == tasks_.end() ? nullptr : &it->second;
}

int Journal::doneCount() const noexcept {
  int n = 0;
  for (const auto& [seq, r] : tasks_) n += r.status == TaskStatus::Done ? 1 : 0;
  return n;
}

int Journal::failedCount() const noexcept {
  int n = 0;
  for (const auto& [seq, r] : tasks_) n += r.status == TaskStatus::Failed ? 1 : 0;
  return n;
}

void Journal::append(Json line) {
  Json out;
  out["time"] = utcNow();
  for (auto it = line.begin(); it != line.end(); ++it) out[it.key()] = it.value();
  out_.write(out);
  out_.sync();
  apply(out);
}

void Journal::apply(const Json& line) { applyLine(tasks_, line, next_seq_, generator_count_); }

void Journal::queued(TaskRecord r) {
  if (tasks_.count(r.seq) != 0) throw Error("journal: task " + std::to_string(r.seq) + " is queued already");
  Json j{{"event", "queued"}, {"seq", r.seq}, {"source", r.source}, {"name", r.name}, {"kind", r.kind}};
  if (!r.file.empty()) j["file"] = r.file;
  if (r.generator_index >= 0) j["generator_index"] = r.generator_index;
  if (r.note.is_object())
    for (auto it = r.note.begin(); it != r.note.end(); ++it) j[it.key()] = it.value();
  append(std::move(j));
}

std::string Journal::started(int seq, int index) {
  const TaskRecord* r = find(seq);
  if (r == nullptr) throw Error("journal: no task " + std::to_string(seq));
  const std::string attempt = std::to_string(seq) + "." + std::to_string(r->attempts + 1);
  append({{"event", "started"}, {"seq", seq}, {"attempt", attempt}, {"index", index}});
  return attempt;
}

void Journal::aborted(int seq, const std::string& reason, const std::string& cause) {
  const TaskRecord* r = find(seq);
  if (r == nullptr) return;
  append({{"event", "aborted"}, {"seq", seq}, {"attempt", r->attempt}, {"cause", cause}, {"reason", reason}});
}

void Journal::done(int seq, const std::string& attempt, int index, const Json& result) {
  append({{"event", "done"}, {"seq", seq}, {"attempt", attempt}, {"index", index}, {"result", result}});
}

void Journal::failed(int seq, const Json& reason) {
  const TaskRecord* r = find(seq);
  Json j{{"event", "failed"}, {"seq", seq}};
  if (r != nullptr && !r->attempt.empty()) j["attempt"] = r->attempt;
  j["reason"] = reason;
  append(std::move(j));
}

void Journal::note(Json line) { append(std::move(line)); }

}  // namespace uabs::service
