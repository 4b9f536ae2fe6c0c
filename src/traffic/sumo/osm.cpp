// OpenStreetMap to SUMO net: netconvert launching (convertOsm) and the per-content net cache.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "internal.hpp"
#include "process.hpp"
#include "uabs/core/binary_io.hpp"
#include "uabs/core/error.hpp"
#include "uabs/core/files.hpp"
#include "uabs/traffic/sumo_traffic.hpp"

namespace uabs::traffic {

namespace fs = std::filesystem;

void convertOsm(const std::string& osm_file, const std::string& net_file, double timeout_s) {
  const std::string netconvert = sumo_detail::findExecutable("netconvert");
  if (netconvert.empty())
    throw SimulationError(osm_file + ": SUMO is not installed: 'netconvert' is not in PATH (install the Debian package sumo)");
  const std::string osm = fs::absolute(osm_file).lexically_normal().string();
  const std::string out = fs::absolute(net_file).lexically_normal().string();
  if (!fs::is_regular_file(osm)) throw ConfigError(osm, "", "OpenStreetMap file does not exist");
  const std::string folder = fs::path(out).parent_path().string();
  makeDirectories(folder);
  const std::string tmp = out + ".part" + std::to_string(::getpid()) + (out.size() > 3 && out.substr(out.size() - 3) == ".gz" ? ".gz" : "");
  const std::string log = out + ".log";
  sumo_detail::ServerProcess p(netconvert,
                               {"--osm-files", osm, "-o", tmp, "--geometry.remove", "--ramps.guess", "--junctions.join",
                                "--tls.guess-signals", "--tls.discard-simple", "--tls.join", "--keep-edges.by-vclass", "passenger",
                                "--remove-edges.isolated", "--no-warnings", "--output.street-names", "true"},
                               folder, log);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (p.alive() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (p.alive()) {
    p.kill();
    p.stop(std::chrono::milliseconds(2000));
    std::error_code ec;
    fs::remove(tmp, ec);
    throw SimulationError(osm + ": netconvert did not finish within " + std::to_string(static_cast<int>(timeout_s)) + " s");
  }
  const std::string status = p.exitText();
  if (status != "exited with status 0" || !fs::exists(tmp)) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw SimulationError(osm + ": netconvert failed (" + status + "); last lines of " + log + ":\n" + p.logTail(8));
  }
  fs::rename(tmp, out);
}

namespace sumo_detail {

std::string cachedOsmNet(const std::string& osm_file, const std::string& folder) {
  // One conversion per OSM content (named by its hash) in the output folder.
  const std::string osm = fs::absolute(osm_file).lexically_normal().string();
  std::string bytes;
  try {
    bytes = readFile(osm);
  } catch (const IoError&) {
    throw ConfigError("", "sumo.osm_file", osm + " cannot be read");
  }
  char name[64];
  std::snprintf(name, sizeof name, "osm-%016llx.net.xml.gz", static_cast<unsigned long long>(fnv1a64(bytes)));
  const std::string net = folder + "/" + name;
  if (!fs::exists(net)) convertOsm(osm, net);
  return net;
}

}  // namespace sumo_detail

}  // namespace uabs::traffic
