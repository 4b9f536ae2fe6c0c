#pragma once
/// \file task_kinds.hpp
/// The registry of task kinds: the one place that says how a task is made, whether from
/// a file a user drops into the spool of `uabs serve` or as a stream of K tasks for
/// `uabs experiment` (`scenario.kind`). A kind is one file (src/tasks/kind_<name>.cpp)
/// plus one registration line (src/tasks/kinds.def):
///
///   toy       {"kind": "toy", "clockwise": true, "toy": {...ToyConfig}, "task": {...}};
///             stream: Section IV-A's clockwise and counter-clockwise tasks alternating
///   scripted  {"kind": "scripted", "vehicles": [{"name", "path": [[x, y], ...],
///             "speed_mps", "start_step"}], "task": {...}}
///   sumo      {"kind": "sumo", "scenario": "x.sumocfg", "traffic": {...}, ...};
///             stream: Section IV-B's urban tasks on a SUMO scenario
///   sumocfg   a .sumocfg dropped as is: one task of the urban distribution on it
///   osm       an OpenStreetMap extract: netconvert makes the net, the generator the demand
///
/// Every task JSON may carry "id" (a name for the logs) and "task": a partial TaskParams
/// (uabs start, area, horizon, radio, ...) applied over the service's task parameters.
/// Unknown keys and out-of-range values are ConfigErrors naming the file and the key
/// (`a.json: vehicles[1].speed_mps: must be > 0 (got -3)`).

#include <atomic>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/task.hpp"
#include "uabs/tasks/scenario.hpp"
#include "uabs/tasks/task.hpp"

namespace uabs::tasks {

/// What a file loader gets.
struct TaskFileContext {
  const env::TaskParams* task = nullptr;       ///< the service's task parameters (the base of every task)
  const ScenarioConfig* scenario = nullptr;    ///< the service's scenario settings (toy GUEs, SUMO traffic)
  std::filesystem::path file;                  ///< the task file, where it sits now
  std::string name;                            ///< its name as dropped (for messages and ids)
  std::filesystem::path folder;                ///< relative paths in the file resolve against this
  std::filesystem::path work;                  ///< a private folder for derived files (nets, routes)
  int seq = 0;                                 ///< journal sequence number
  std::ostream* progress = nullptr;            ///< for long preparation (netconvert); may be null
  const std::atomic<bool>* stop = nullptr;     ///< for loaders that start programs: the stop flag
  bool gui = false;        ///< --gui: SUMO tasks run in sumo-gui
  double realtime = 0.0;   ///< --realtime: pacing factor (the GUI paces itself)
};

/// What a stream maker gets (`uabs experiment`, and `uabs serve`'s configured generator).
struct StreamContext {
  const ScenarioConfig* scenario = nullptr;  ///< with its paths resolved for the run folder
  const env::TaskParams* task = nullptr;     ///< parameters shared by every task
  int tasks = 0;                             ///< K
};

/// A task JSON's parsed body (null for files that are not JSON) and the context.
using TaskLoader = std::function<TaskInstance(const TaskFileContext&, const config::Json* body)>;
using StreamMaker = std::function<std::unique_ptr<TaskStream>(const StreamContext&)>;

struct TaskKind {
  std::string name;                   ///< value of "kind" in a task JSON and of scenario.kind
  std::string doc;                    ///< one line for `uabs serve --list-kinds`
  std::vector<std::string> suffixes;  ///< file-name endings taken without JSON (".sumocfg", ".osm.xml.gz")
  TaskLoader load;                    ///< from a file; empty: not a spool kind
  StreamMaker stream;                 ///< K tasks; empty: not a scenario kind
};

class TaskKinds {
 public:
  /// The kinds of this build (src/tasks/kinds.def).
  static const TaskKinds& standard();

  void add(TaskKind kind);
  /// The kind that takes a spool file by its name: "json" for *.json (the kind is read
  /// from the file), a kind's name for its suffixes, nullopt when none takes it.
  std::optional<std::string> kindOfFile(const std::string& file_name) const;
  /// True for names no kind takes but that are scenario data (*.xml, *.xml.gz: nets,
  /// routes next to a .sumocfg): the spool leaves them alone.
  static bool isScenarioData(const std::string& file_name);
  /// Loads a task (ConfigError / Error / SimulationError naming the file on bad input).
  TaskInstance load(const TaskFileContext& context) const;
  /// The stream of scenario kind `context.scenario->kind`.
  std::unique_ptr<TaskStream> stream(const StreamContext& context) const;
  const std::vector<TaskKind>& kinds() const noexcept { return kinds_; }
  const TaskKind* find(const std::string& name) const;
  /// "a, b, c": the names of the kinds that have a loader (files) or a stream maker.
  std::string names(bool streams) const;

 private:
  std::vector<TaskKind> kinds_;
};

/// Applies a task JSON's "task" object (a partial TaskParams) over `base`; keys are
/// reported as "task.<key>".
env::TaskParams taskParamsFrom(const env::TaskParams& base, const config::Json& overrides, const std::string& file);

/// The generator stream of `--scenario` (a .sumocfg or net) over the service's task
/// parameters and SUMO settings (`service`, may be null): the urban task distribution,
/// `tasks` tasks (-1: endless) from `seed`.
std::unique_ptr<TaskStream> makeScenarioGenerator(const env::TaskParams& task, const ScenarioConfig* service,
                                                  const std::string& scenario, long long tasks, std::uint64_t seed,
                                                  const std::filesystem::path& work, bool gui = false,
                                                  double realtime = 0.0);

/// True if `name` ends with `suffix` (ASCII case-insensitive).
bool endsWith(const std::string& name, const std::string& suffix);

}  // namespace uabs::tasks
