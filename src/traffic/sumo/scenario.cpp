// Preparing a scenario for SUMO: the .sumocfg and its files, outputs kept out of the scenario folder, SUMO arguments.
#include "scenario.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "uabs/core/error.hpp"

namespace uabs::traffic::sumo_detail {

namespace fs = std::filesystem;

namespace {

std::string readText(const std::string& file, const std::string& what) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw ConfigError(file, "", what + " does not exist");
  if (!fs::is_regular_file(file, ec)) throw ConfigError(file, "", what + " is not a regular file");
  std::ifstream in(file, std::ios::binary);
  if (!in || ::access(file.c_str(), R_OK) != 0) throw ConfigError(file, "", what + " cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void requireFile(const std::string& file, const std::string& origin, const std::string& key, const std::string& what) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw ConfigError(origin, key, what + " " + file + " does not exist");
  if (!fs::is_regular_file(file, ec)) throw ConfigError(origin, key, what + " " + file + " is not a regular file");
  if (::access(file.c_str(), R_OK) != 0) throw ConfigError(origin, key, what + " " + file + " cannot be read");
}

/// Long option names for the synonyms a .sumocfg or a command line may use.
std::string longName(const std::string& n) {
  static const std::map<std::string, std::string> synonyms{
      {"c", "configuration-file"}, {"configuration", "configuration-file"},
      {"n", "net-file"},           {"net", "net-file"},
      {"r", "route-files"},        {"routes", "route-files"},
      {"a", "additional-files"},   {"additional", "additional-files"},
      {"b", "begin"},              {"e", "end"},
      {"l", "log"},                {"log-file", "log"},
      {"tripinfo", "tripinfo-output"}, {"vehroutes", "vehroute-output"},
      {"summary", "summary-output"},   {"netstate", "netstate-dump"},
      {"ndump", "netstate-dump"},      {"netstate-output", "netstate-dump"},
      {"S", "start"},              {"Q", "quit-on-end"},
      {"W", "no-warnings"},        {"v", "verbose"},
      {"X", "xml-validation"},     {"g", "gui-settings-file"},
      {"d", "delay"},              {"D", "demo"},
      {"T", "game"},               {"B", "breakpoints"},
  };
  const auto it = synonyms.find(n);
  return it == synonyms.end() ? n : it->second;
}

bool endsWith(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Options of a .sumocfg that write a file, and what uabs passes instead.
bool isFileOutput(const std::string& name) {
  return endsWith(name, "-output") || name == "netstate-dump" || name == "log" || name == "message-log" ||
         name == "error-log" || name == "save-configuration" || name == "save-template" || name == "save-schema";
}

std::string number(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string joinFiles(const std::vector<std::string>& files) {
  std::string out;
  for (const auto& f : files) out += (out.empty() ? "" : ",") + f;
  return out;
}

}  // namespace

const SumoCfg::Option* SumoCfg::find(const std::string& name) const {
  const auto it = options.find(name);
  return it == options.end() ? nullptr : &it->second;
}

std::vector<std::string> SumoCfg::files(const std::string& name) const {
  std::vector<std::string> out;
  const Option* o = find(name);
  if (!o) return out;
  std::string cur;
  auto flush = [&] {
    if (cur.empty()) return;
    fs::path p(cur);
    if (p.is_relative()) p = fs::path(folder) / p;
    out.push_back(p.lexically_normal().string());
    cur.clear();
  };
  for (const char c : o->value) {
    if (c == ',' || xmlSpace(c)) {
      flush();
    } else {
      cur.push_back(c);
    }
  }
  flush();
  return out;
}

SumoCfg readSumoCfg(const std::string& file) {
  SumoCfg cfg;
  cfg.file = fs::absolute(file).lexically_normal().string();
  cfg.folder = fs::path(cfg.file).parent_path().string();
  const std::string text = readText(cfg.file, "SUMO configuration");
  const auto elements = scanXml(text, cfg.file);
  const auto& root = elements.front();
  if (root.name != "configuration" && root.name != "sumoConfiguration")
    throw ConfigError(cfg.file, "line " + std::to_string(root.line),
                      "not a SUMO configuration (root element <" + root.name + ">, expected <sumoConfiguration>)");
  std::string section;
  for (std::size_t k = 1; k < elements.size(); ++k) {
    const auto& e = elements[k];
    if (e.depth == 1) section = e.name;
    if (e.depth < 1 || e.depth > 2) continue;
    const std::string* value = e.attribute("value");
    if (!value) continue;
    const std::string name = longName(e.name);
    if (cfg.options.count(name) != 0)
      throw ConfigError(cfg.file, "line " + std::to_string(e.line), "option " + name + " is given twice");
    cfg.options[name] = {*value, e.depth == 2 ? section : std::string(), e.line};
  }
  return cfg;
}

std::string additionalOutput(const std::string& file, bool& inspected) {
  inspected = false;
  if (endsWith(file, ".gz")) return {};
  const std::string text = readText(file, "additional file");
  inspected = true;
  for (const auto& e : scanXml(text, file)) {
    if (e.name == "rerouter" || e.name == "variableSpeedSign" || e.name == "include") continue;  // `file` is an input there
    for (const char* key : {"file", "output", "dest"}) {
      const std::string* v = e.attribute(key);
      if (v && !v->empty()) return "<" + e.name + " " + key + "=\"" + *v + "\"> on line " + std::to_string(e.line);
    }
  }
  return {};
}

namespace {

/// The SUMO arguments being built; each option is set once.
struct ArgList {
  std::vector<std::string>& args;
  std::set<std::string> names;

  void set(const std::string& name, const std::string& value) {
    if (!names.insert(name).second) throw Error("internal: SUMO option --" + name + " set twice");
    args.push_back("--" + name);
    args.push_back(value);
  }
};

std::optional<SumoCfg> loadSumoCfg(const SumoConfig& config, Scenario& s, ArgList& a) {
  std::optional<SumoCfg> cfg;
  if (!config.sumocfg.empty()) {
    cfg = readSumoCfg(config.sumocfg);
    s.sumocfg = cfg->file;
    s.label = cfg->file;
    a.args.push_back("-c");
    a.args.push_back(cfg->file);
    a.names.insert("configuration-file");
  }
  return cfg;
}

void netArgs(const SumoConfig& config, const std::optional<SumoCfg>& cfg, Scenario& s, ArgList& a) {
  if (!config.net_file.empty()) {
    s.net_file = fs::absolute(config.net_file).lexically_normal().string();
    requireFile(s.net_file, "", "sumo.net_file", "net file");
    a.set("net-file", s.net_file);
    if (s.label.empty()) s.label = s.net_file;
  } else if (cfg) {
    const auto nets = cfg->files("net-file");
    if (nets.empty()) throw ConfigError(cfg->file, "net-file", "the configuration names no net-file (set sumo.net_file)");
    if (nets.size() > 1) throw ConfigError(cfg->file, "net-file", "names more than one net file");
    s.net_file = nets.front();
    requireFile(s.net_file, cfg->file, "net-file (line " + std::to_string(cfg->find("net-file")->line) + ")", "net file");
  } else if (!(config.backend == SumoBackend::Traci && config.server == SumoServer::Connect)) {
    throw ConfigError("", "sumo.sumocfg", "give a .sumocfg or a net_file");
  }
}

void routeArgs(const SumoConfig& config, const std::optional<SumoCfg>& cfg, const std::string& origin, Scenario& s,
               ArgList& a) {
  std::vector<std::string> routes = cfg ? cfg->files("route-files") : std::vector<std::string>();
  for (const auto& r : routes)
    requireFile(r, origin, "route-files (line " + std::to_string(cfg->find("route-files")->line) + ")", "route file");
  std::vector<std::string> extra_routes;
  for (std::size_t k = 0; k < config.route_files.size(); ++k) {
    const auto f = fs::absolute(config.route_files[k]).lexically_normal().string();
    requireFile(f, "", "sumo.route_files[" + std::to_string(k) + "]", "route file");
    extra_routes.push_back(f);
  }
  s.route_files = routes;
  s.route_files.insert(s.route_files.end(), extra_routes.begin(), extra_routes.end());
  if (!extra_routes.empty()) {
    routes.insert(routes.end(), extra_routes.begin(), extra_routes.end());
    a.set("route-files", joinFiles(routes));
  }
}

/// Additional files: the configuration's without those that write outputs, plus ours.
void additionalArgs(const SumoConfig& config, const std::optional<SumoCfg>& cfg, const std::string& origin,
                    const std::string& run_dir, Scenario& s, ArgList& a) {
  const std::vector<std::string> cfg_adds = cfg ? cfg->files("additional-files") : std::vector<std::string>();
  std::vector<std::string> adds;
  for (const auto& f : cfg_adds) {
    requireFile(f, origin, "additional-files (line " + std::to_string(cfg->find("additional-files")->line) + ")",
                "additional file");
    bool inspected = false;
    const std::string out = additionalOutput(f, inspected);
    if (!inspected) {
      s.warnings.push_back(f + ": gzipped additional file not inspected for outputs; loaded as is");
      adds.push_back(f);
    } else if (out.empty()) {
      adds.push_back(f);
    } else if (config.output_additionals == OutputAdditionals::Drop) {
      s.warnings.push_back(f + ": additional file left out: it writes output files next to itself (" + out +
                           "); set sumo.output_additionals = \"keep\" to load it");
    } else {
      s.warnings.push_back(f + ": additional file writes outputs (" + out + "), loaded as sumo.output_additionals = \"keep\" says");
      adds.push_back(f);
    }
  }
  for (std::size_t k = 0; k < config.additional_files.size(); ++k) {
    const auto f = fs::absolute(config.additional_files[k]).lexically_normal().string();
    requireFile(f, "", "sumo.additional_files[" + std::to_string(k) + "]", "additional file");
    adds.push_back(f);
  }
  s.additional_files = adds;
  if (adds != cfg_adds) {
    if (adds.empty()) {
      // SUMO rejects an empty file list; an additional file with nothing in it clears the list.
      const std::string empty = run_dir + "/empty.add.xml";
      std::ofstream(empty) << "<additional/>\n";
      a.set("additional-files", empty);
    } else {
      a.set("additional-files", joinFiles(adds));
    }
  }
}

/// Outputs the configuration names go nowhere near the scenario folder; then uabs's own options.
void outputArgs(const SumoConfig& config, const std::optional<SumoCfg>& cfg, const std::string& run_dir,
                const std::string& error_log, bool gui, ArgList& a) {
  if (cfg) {
    for (const auto& [name, opt] : cfg->options) {
      if (name == "error-log") continue;  // replaced below
      if (isFileOutput(name) && !opt.value.empty()) a.set(name, "/dev/null");
      if (name == "save-state.prefix") a.set(name, run_dir + "/state");
      if (name == "output-prefix" && !opt.value.empty())
        throw ConfigError(cfg->file, "output-prefix (line " + std::to_string(opt.line) + ")",
                          "output-prefix is not supported (outputs are redirected by uabs); remove it");
    }
  }
  a.set("error-log", error_log);
  a.set("step-length", number(config.step_length_s));
  a.set("no-step-log", "true");
  if (config.quiet) a.set("no-warnings", "true");
  if (gui) {
    a.set("start", "true");
    a.set("quit-on-end", config.gui.keep_open ? "false" : "true");
    a.set("window-size", std::to_string(config.gui.window_size[0]) + "," + std::to_string(config.gui.window_size[1]));
    if (!config.gui.settings_file.empty()) {
      const auto f = fs::absolute(config.gui.settings_file).lexically_normal().string();
      requireFile(f, "", "sumo.gui.settings_file", "gui settings file");
      a.set("gui-settings-file", f);
    }
  }
}

/// The user's own options: verbatim, but never one uabs sets itself.
void userArgs(const SumoConfig& config, ArgList& a) {
  static const std::set<std::string> reserved{"seed", "random", "remote-port", "num-clients", "configuration-file"};
  for (std::size_t k = 0; k < config.extra_args.size(); ++k) {
    const std::string& arg = config.extra_args[k];
    if (arg.size() < 2 || arg[0] != '-' || std::isdigit(static_cast<unsigned char>(arg[1])) || arg[1] == '.') continue;
    std::string name = arg.substr(arg[1] == '-' ? 2 : 1);
    if (const auto eq = name.find('='); eq != std::string::npos) name.resize(eq);
    name = longName(name);
    if (reserved.count(name) != 0 || a.names.count(name) != 0)
      throw ConfigError("", "sumo.extra_args[" + std::to_string(k) + "]",
                        "option --" + name + " is set by uabs (an option may not be given twice; use the matching sumo.* setting)");
    a.names.insert(name);
  }
  a.args.insert(a.args.end(), config.extra_args.begin(), config.extra_args.end());
}

}  // namespace

Scenario prepareScenario(const SumoConfig& config, const std::string& run_dir, const std::string& error_log, bool gui) {
  Scenario s;
  ArgList a{s.base_args, {}};
  const std::optional<SumoCfg> cfg = loadSumoCfg(config, s, a);
  const std::string origin = cfg ? cfg->file : std::string();
  netArgs(config, cfg, s, a);
  routeArgs(config, cfg, origin, s, a);
  additionalArgs(config, cfg, origin, run_dir, s, a);
  outputArgs(config, cfg, run_dir, error_log, gui, a);
  userArgs(config, a);
  s.option_names.assign(a.names.begin(), a.names.end());
  return s;
}

std::vector<std::string> scenarioInputs(const SumoConfig& config) {
  std::vector<std::string> out;
  auto abs = [](const std::string& f) { return fs::absolute(f).lexically_normal().string(); };
  if (!config.sumocfg.empty()) {
    const SumoCfg cfg = readSumoCfg(config.sumocfg);
    out.push_back(cfg.file);
    if (config.net_file.empty())
      for (const auto& f : cfg.files("net-file")) out.push_back(f);
    for (const auto& f : cfg.files("route-files")) out.push_back(f);
    for (const auto& f : cfg.files("additional-files")) out.push_back(f);
  }
  if (!config.net_file.empty()) out.push_back(abs(config.net_file));
  if (config.net_file.empty() && !config.osm_file.empty()) out.push_back(abs(config.osm_file));
  for (const auto& f : config.route_files) out.push_back(abs(f));
  for (const auto& f : config.additional_files) out.push_back(abs(f));
  return out;
}

std::vector<std::string> argumentsFor(const Scenario& scenario, std::uint32_t sumo_seed) {
  std::vector<std::string> args = scenario.base_args;
  args.push_back("--seed");
  args.push_back(std::to_string(sumo_seed));
  return args;
}

}  // namespace uabs::traffic::sumo_detail
