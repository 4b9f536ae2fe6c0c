#include "uabs/traffic/net_version.hpp"

#include <libsumo/libsumo.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <regex>

#include "scenario.hpp"

namespace uabs::traffic {

namespace fs = std::filesystem;

namespace {

/// The first bytes of a plain or gzipped file (gzread reads plain files as they are).
std::string head(const std::string& file, std::size_t bytes) {
  gzFile f = gzopen(file.c_str(), "rb");
  if (f == nullptr) return {};
  std::string out(bytes, '\0');
  const int n = gzread(f, out.data(), static_cast<unsigned>(bytes));
  gzclose(f);
  out.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  return out;
}

/// (major, minor) of "1.20.0", or nullopt.
std::optional<std::pair<int, int>> majorMinor(const std::string& v) {
  int major = 0, minor = 0;
  if (std::sscanf(v.c_str(), "%d.%d", &major, &minor) != 2) return std::nullopt;
  return std::make_pair(major, minor);
}

}  // namespace

std::string installedSumoVersion() {
  // "SUMO 1.15.0" (or "SUMO v1_15_0+..."): keep the number.
  const std::string s = libsumo::Simulation::getVersion().second;
  std::smatch m;
  static const std::regex number(R"((\d+)[._](\d+)(?:[._](\d+))?)");
  if (!std::regex_search(s, m, number)) return s;
  std::string out = m[1].str();
  out += '.';
  out += m[2].str();
  if (m[3].matched) {
    out += '.';
    out += m[3].str();
  }
  return out;
}

std::optional<std::string> netFileVersion(const std::string& net_file) {
  const std::string text = head(net_file, 16384);
  static const std::regex root(R"(<net\s[^>]*?\bversion\s*=\s*["']([^"']+)["'])");
  std::smatch m;
  if (!std::regex_search(text, m, root)) return std::nullopt;
  return m[1].str();
}

std::optional<std::string> configuredNet(const SumoConfig& config) {
  if (!config.net_file.empty()) return fs::absolute(config.net_file).lexically_normal().string();
  if (config.sumocfg.empty()) return std::nullopt;
  try {
    const auto cfg = sumo_detail::readSumoCfg(config.sumocfg);
    const auto nets = cfg.files("net-file");
    if (!nets.empty()) return nets.front();
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

std::optional<std::string> newerNetWarning(const SumoConfig& config) {
  const auto net = configuredNet(config);
  if (!net) return std::nullopt;
  const auto version = netFileVersion(*net);
  if (!version) return std::nullopt;
  const std::string installed = installedSumoVersion();
  const auto v = majorMinor(*version);
  const auto i = majorMinor(installed);
  if (!v || !i || *v <= *i) return std::nullopt;
  std::string converted = *net;
  for (const std::string ext : {".net.xml.gz", ".net.xml"}) {
    if (converted.size() > ext.size() && converted.compare(converted.size() - ext.size(), ext.size(), ext) == 0) {
      converted.resize(converted.size() - ext.size());
      converted.append("-sumo").append(installed).append(ext);
      break;
    }
  }
  return *net + " was written by a newer SUMO (net version " + *version + ") than the installed SUMO " + installed +
         ", which may fail or abort on it; convert it with the installed netconvert: netconvert -s " + *net + " -o " +
         converted;
}

}  // namespace uabs::traffic
