#include "uabs/core/config_fields.hpp"

#include <fstream>
#include <sstream>

namespace uabs::config {

namespace {
std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
}  // namespace

std::string Check::describe() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "a finite number";
  if (has_lo && has_hi)
    return std::string("in ") + (lo_inclusive ? "[" : "(") + number(lo) + ", " + number(hi) + (hi_inclusive ? "]" : ")");
  if (has_lo) return std::string(lo_inclusive ? ">= " : "> ") + number(lo);
  return std::string(hi_inclusive ? "<= " : "< ") + number(hi);
}

Json parseJson(const std::string& text, const std::string& file) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw ConfigError(file, "", std::string("not valid JSON: ") + e.what());
  }
}

Json loadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return parseJson(s.str(), path);
}

}  // namespace uabs::config
