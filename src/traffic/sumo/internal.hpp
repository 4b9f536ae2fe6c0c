#pragma once
/// \file internal.hpp (internal)
/// Small private helpers shared by the files of the SUMO source (SUMO-free): the step
/// watchdog guard, SUMO's error messages in its logs, numbers for messages, the OSM net
/// cache.

#include <charconv>
#include <cstddef>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "api.hpp"

namespace uabs::traffic::sumo_detail {

/// Disarms the watchdog when a step ends, however it ends.
struct Armed {
  Armed(Api& api, double seconds, const std::string& what) : api_(api) { api_.arm(seconds, what); }
  ~Armed() { api_.disarm(); }
  Armed(const Armed&) = delete;
  Armed& operator=(const Armed&) = delete;
  Api& api_;
};

/// SUMO's "Error: ..." messages (with their indented continuation lines) in `text`,
/// the last `count` of them joined by " | ".
inline std::string errorMessages(const std::string& text, std::size_t count = 4) {
  std::vector<std::string> errors;
  std::istringstream in(text);
  std::string line;
  bool in_error = false;
  while (std::getline(in, line)) {
    if (line.rfind("Error:", 0) == 0) {
      errors.push_back(line);
      in_error = true;
    } else if (in_error && !line.empty() && line[0] == ' ') {
      errors.back() += line;
    } else {
      in_error = false;
    }
  }
  std::string out;
  const std::size_t from = errors.size() > count ? errors.size() - count : 0;
  for (std::size_t k = from; k < errors.size(); ++k) out += (out.empty() ? "" : " | ") + errors[k];
  return out;
}

/// A whole text file; empty if `file` is empty or cannot be read.
inline std::string fileText(const std::string& file) {
  if (file.empty()) return {};
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The shortest text that reads back as `x`.
inline std::string numberText(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

/// The net converted from an OpenStreetMap extract, one conversion per OSM content (named
/// by its hash) in `folder`: converts it (convertOsm) unless it is there already.
/// ConfigError (key sumo.osm_file) if the extract cannot be read.
std::string cachedOsmNet(const std::string& osm_file, const std::string& folder);

}  // namespace uabs::traffic::sumo_detail
