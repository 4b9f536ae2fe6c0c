#pragma once
/// \file task_files.hpp
/// Task files: what a user drops into the spool, and the task kinds that turn one into a
/// task (env::TaskInstance). A kind is one registration: a name, the file-name endings it
/// takes (besides a task JSON naming it in "kind") and a loader.
///
/// Built in (always):
///   toy       {"kind": "toy", "clockwise": true, "toy": {...ToyConfig}, "task": {...}}
///   scripted  {"kind": "scripted", "vehicles": [{"name", "path": [[x, y], ...],
///             "speed_mps", "start_step"}], "task": {...}}
/// Every task JSON may carry "id" (a name for the logs) and "task": a partial TaskParams
/// (uabs start, area, horizon, radio, ...) applied over the service's task parameters.
/// Unknown keys and out-of-range values are ConfigErrors naming the file and the key
/// (`a.json: vehicles[1].speed_mps: must be > 0 (got -3)`).
///
/// SUMO kinds (task JSON with a scenario and traffic parameters, .sumocfg, OSM extracts)
/// register themselves the same way through registerSumoTaskKinds() when the build has
/// the SUMO traffic sources (docs/service.md).

#include <atomic>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "uabs/core/config_fields.hpp"
#include "uabs/env/experience.hpp"
#include "uabs/env/task_stream.hpp"
#include "uabs/service/experiment_config.hpp"

namespace uabs::service {

/// What a loader gets.
struct TaskFileContext {
  const ExperimentConfig* config = nullptr;  ///< the service's configuration (base task parameters)
  std::filesystem::path file;                ///< the task file, where it sits now
  std::string name;                          ///< its name as dropped (for messages and ids)
  std::filesystem::path folder;              ///< relative paths in the file resolve against this
  std::filesystem::path work;                ///< a private folder for derived files (nets, routes)
  int seq = 0;                               ///< journal sequence number
  std::ostream* progress = nullptr;          ///< for long preparation (netconvert); may be null
  /// For loaders that start programs: the stop flag of the service.
  const std::atomic<bool>* stop = nullptr;
  bool gui = false;        ///< --gui: SUMO tasks run in sumo-gui
  double realtime = 0.0;   ///< --realtime: pacing factor (the GUI paces itself)
};

/// A task JSON's parsed body (null for files that are not JSON) and the context.
using TaskLoader = std::function<env::TaskInstance(const TaskFileContext&, const config::Json* body)>;

struct TaskKind {
  std::string name;                   ///< value of "kind" in a task JSON
  std::string doc;                    ///< one line for `uabs serve --list-kinds`
  std::vector<std::string> suffixes;  ///< file-name endings taken without JSON (".sumocfg", ".osm.xml.gz")
  TaskLoader load;
};

class TaskKinds {
 public:
  /// The kinds of this build (toy, scripted, and the SUMO kinds when available).
  static const TaskKinds& standard();

  void add(TaskKind kind);
  /// The kind that takes a spool file by its name: "json" for *.json (the kind is read
  /// from the file), a kind's name for its suffixes, nullopt when none takes it.
  std::optional<std::string> kindOfFile(const std::string& file_name) const;
  /// True for names no kind takes but that are scenario data (*.xml, *.xml.gz: nets,
  /// routes next to a .sumocfg): the spool leaves them alone.
  static bool isScenarioData(const std::string& file_name);
  /// Loads a task (ConfigError / Error / SimulationError naming the file on bad input).
  env::TaskInstance load(const TaskFileContext& context) const;
  const std::vector<TaskKind>& kinds() const noexcept { return kinds_; }
  const TaskKind* find(const std::string& name) const;

 private:
  std::vector<TaskKind> kinds_;
};

/// Applies a task JSON's "task" object (a partial TaskParams) over `base`; keys are
/// reported as "task.<key>".
env::TaskParams taskParamsFrom(const env::TaskParams& base, const config::Json& overrides, const std::string& file);

/// Registers the SUMO kinds into `kinds` (task_files_sumo.cpp); a no-op in a build
/// without SUMO traffic sources. Returns whether SUMO kinds exist.
bool registerSumoTaskKinds(TaskKinds& kinds);


/// The generator stream of `--scenario` (a .sumocfg or net) over the configuration's task
/// parameters: the urban task distribution, `tasks` tasks (-1: endless) from `seed`.
/// Throws ConfigError in a build without SUMO task kinds.
std::unique_ptr<env::TaskStream> makeScenarioGenerator(const ExperimentConfig& config, const std::string& scenario,
                                                       long long tasks, std::uint64_t seed,
                                                       const std::filesystem::path& work, bool gui = false,
                                                       double realtime = 0.0);

/// True if `name` ends with `suffix` (ASCII case-insensitive).
bool endsWith(const std::string& name, const std::string& suffix);

}  // namespace uabs::service
