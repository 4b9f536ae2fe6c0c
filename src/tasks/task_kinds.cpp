#include "uabs/tasks/task_kinds.hpp"
#include "uabs/core/registry.hpp"

#include <algorithm>
#include <cctype>

#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"

namespace uabs::tasks {

namespace fs = std::filesystem;
using config::Json;

bool endsWith(const std::string& name, const std::string& suffix) {
  if (name.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), name.rbegin(), [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
  });
}

env::TaskParams taskParamsFrom(const env::TaskParams& base, const Json& overrides, const std::string& file) {
  env::TaskParams p = base;
  if (overrides.is_null()) return p;
  config::readConfig(overrides, p, file, "task");
  return p;
}

#define UABS_TASK_KIND(f) TaskKind f();
#include "kinds.def"
#undef UABS_TASK_KIND

namespace {

TaskKinds makeStandard() {
  TaskKinds k;
#define UABS_TASK_KIND(f) k.add(f());
#include "kinds.def"
#undef UABS_TASK_KIND
  return k;
}

}  // namespace

const TaskKinds& TaskKinds::standard() {
  static const TaskKinds kinds = makeStandard();
  return kinds;
}

void TaskKinds::add(TaskKind kind) {
  const auto it = std::find_if(kinds_.begin(), kinds_.end(), [&](const TaskKind& k) { return k.name == kind.name; });
  if (it != kinds_.end())
    *it = std::move(kind);
  else
    kinds_.push_back(std::move(kind));
}

const TaskKind* TaskKinds::find(const std::string& name) const { return findByName(kinds_, name); }

std::optional<std::string> TaskKinds::kindOfFile(const std::string& name) const {
  // Longest matching suffix wins (".osm.xml.gz" before ".xml.gz").
  const TaskKind* best = nullptr;
  std::size_t best_len = 0;
  for (const auto& k : kinds_)
    for (const auto& s : k.suffixes)
      if (endsWith(name, s) && s.size() > best_len) {
        best = &k;
        best_len = s.size();
      }
  if (best != nullptr) return best->name;
  if (endsWith(name, ".json")) return std::string("json");
  return std::nullopt;
}

bool TaskKinds::isScenarioData(const std::string& name) {
  if (endsWith(name, ".osm.xml") || endsWith(name, ".osm.xml.gz")) return false;
  return endsWith(name, ".xml") || endsWith(name, ".xml.gz");
}

std::string TaskKinds::names(bool streams) const {
  std::string s;
  for (const auto& k : kinds_)
    if (streams ? static_cast<bool>(k.stream) : static_cast<bool>(k.load)) s += (s.empty() ? "" : ", ") + k.name;
  return s;
}

TaskInstance TaskKinds::load(const TaskFileContext& c) const {
  const auto kind = kindOfFile(c.name);
  if (!kind) throw ConfigError(c.name, "", "not a task file (no task kind takes this file name)");
  if (*kind != "json") {
    const TaskKind* k = find(*kind);
    TaskInstance t = k->load(c, nullptr);
    t.kind = k->name;
    placeFleet(t);
    return t;
  }
  std::string text;
  try {
    text = readFile(c.file);
  } catch (const IoError& e) {
    throw ConfigError(c.name, "", std::string("cannot read: ") + e.what());
  }
  const Json body = config::parseJson(text, c.name);
  if (!body.is_object()) throw ConfigError(c.name, "", "expected a JSON object at the top level");
  if (!body.contains("kind") || !body["kind"].is_string())
    throw ConfigError(c.name, "kind", "missing: name the task kind (one of: " + names(false) + ")");
  const std::string name = body["kind"].get<std::string>();
  const TaskKind* k = find(name);
  if (k == nullptr || !k->load)
    throw ConfigError(c.name, "kind", "unknown task kind \"" + name + "\" (this build has: " + names(false) + ")");
  TaskInstance t = k->load(c, &body);
  t.kind = k->name;
  placeFleet(t);
  return t;
}

std::unique_ptr<TaskStream> TaskKinds::stream(const StreamContext& c) const {
  const TaskKind* k = find(c.scenario->kind);
  if (k == nullptr || !k->stream)
    throw ConfigError("", "scenario.kind", "\"" + c.scenario->kind + "\" makes no task stream (one of: " + names(true) + ")");
  auto stream = k->stream(c);
  // A fleet's UABS 1..U-1 start where placeFleet draws them; one UABS: the kind's stream as it is.
  return c.task->fleet.size > 1 ? withFleet(std::move(stream)) : std::move(stream);
}

std::string scenarioKindProblem(const std::string& kind) {
  const TaskKinds& all = TaskKinds::standard();
  const TaskKind* k = all.find(kind);
  if (k != nullptr && k->stream) return {};
  return "unknown scenario kind \"" + kind + "\" (one of: " + all.names(true) + ")";
}

}  // namespace uabs::tasks
