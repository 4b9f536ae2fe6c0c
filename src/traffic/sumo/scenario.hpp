#pragma once
/// \file scenario.hpp (internal)
/// Reading a scenario before SUMO sees it (SUMO-free): the .sumocfg's files and output
/// options, the additional files that write outputs, and the SUMO command line that
/// keeps every output out of the scenario folder.

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "uabs/traffic/sumo_config.hpp"
#include "xml_scan.hpp"

namespace uabs::traffic::sumo_detail {

/// The options of a .sumocfg, by long name, with the section they are in.
struct SumoCfg {
  std::string file;    ///< absolute path
  std::string folder;  ///< its folder (SUMO resolves relative names from here)
  struct Option {
    std::string value;
    std::string section;
    int line = 0;
  };
  std::map<std::string, Option> options;

  const Option* find(const std::string& name) const;
  /// A comma/space separated file list option, each name made absolute.
  std::vector<std::string> files(const std::string& name) const;
};

/// Reads a .sumocfg (ConfigError naming the file: missing, unreadable, malformed, not a
/// SUMO configuration).
SumoCfg readSumoCfg(const std::string& file);

/// What an additional file writes: the element and attribute of its first output, or
/// empty when it writes nothing. A gzipped file cannot be inspected: returns empty and
/// sets `inspected` false.
std::string additionalOutput(const std::string& file, bool& inspected);

/// The resolved scenario and the SUMO arguments for one start/load.
struct Scenario {
  std::string label;                         ///< the sumocfg or net file name (for messages)
  std::string sumocfg;                       ///< absolute, or empty
  std::string net_file;                      ///< absolute: the net SUMO loads
  std::vector<std::string> route_files;       ///< every route file SUMO loads
  std::vector<std::string> additional_files;  ///< the final list passed to SUMO
  std::vector<std::string> warnings;          ///< e.g. dropped additional files
  std::vector<std::string> base_args;         ///< every argument except --seed (and GUI/remote ones)
  std::vector<std::string> option_names;      ///< long names set by base_args (for conflicts)
};

/// Checks the files of `config` (each must exist and be readable, the .sumocfg must parse)
/// and builds the SUMO arguments: input files, outputs sent to /dev/null or `run_dir`,
/// step length, error log in `run_dir`, GUI options, extra_args (an option set twice is a
/// ConfigError naming it). `gui`: add sumo-gui options.
/// With neither sumocfg nor net_file (traci connect: adopt the server's simulation) the
/// scenario is empty and only the output options are set.
Scenario prepareScenario(const SumoConfig& config, const std::string& run_dir, const std::string& error_log, bool gui);

/// Every input file of a scenario (sumocfg, net, routes, additionals incl. dropped ones):
/// what a trace key hashes.
std::vector<std::string> scenarioInputs(const SumoConfig& config);

/// base_args + --seed.
std::vector<std::string> argumentsFor(const Scenario& scenario, std::uint32_t sumo_seed);

}  // namespace uabs::traffic::sumo_detail
