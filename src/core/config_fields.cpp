#include "uabs/core/config_fields.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <vector>

#include "uabs/core/utf8.hpp"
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

namespace {
/// The key path ("a.b[2].c") of the value being parsed when `text` fails to parse: a
/// second parse that follows the keys (only run after a failure).
std::string jsonPathAtError(const std::string& text) {
  struct Frame {
    bool array = false;
    std::string path;  // of this object / array
    std::string key;   // current key (object)
    std::size_t count = 0;  // elements done (array)
    std::string child() const {
      if (array) return path + "[" + std::to_string(count) + "]";
      return path.empty() ? key : path + "." + key;
    }
  };
  std::vector<Frame> stack;
  std::string at;
  auto done = [&] {
    if (!stack.empty() && stack.back().array) ++stack.back().count;
  };
  const Json::parser_callback_t cb = [&](int, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start: {
        Frame f;
        f.array = event == Json::parse_event_t::array_start;
        f.path = stack.empty() ? std::string() : stack.back().child();
        stack.push_back(std::move(f));
        break;
      }
      case Json::parse_event_t::key:
        if (!stack.empty() && parsed.is_string()) stack.back().key = parsed.get<std::string>();
        break;
      case Json::parse_event_t::value: done(); break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        if (!stack.empty()) stack.pop_back();
        done();
        break;
    }
    return true;
  };
  try {
    const Json discarded = Json::parse(text, cb);
    (void)discarded;
  } catch (const Json::exception&) {
  }
  return stack.empty() ? std::string() : stack.back().child();
}
}  // namespace

Json parseJson(const std::string& text, const std::string& file) {
  if (const auto bad = invalidUtf8Offset(text)) {
    const std::size_t line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<long>(*bad), '\n'));
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(text[*bad])));
    throw ConfigError(file, "", "not UTF-8: invalid byte " + std::string(byte) + " at byte offset " +
                                    std::to_string(*bad) + " (line " + std::to_string(line) +
                                    "); JSON files must be UTF-8 (e.g. iconv -f latin1 -t utf-8)");
  }
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw ConfigError(file, "", sanitizeUtf8(std::string("not valid JSON: ") + e.what()));
  } catch (const Json::out_of_range&) {
    // A number that does not fit a double (1e400): name the field it is the value of.
    const std::string key = jsonPathAtError(text);
    throw ConfigError(file, key, "number out of range (does not fit a 64-bit floating-point number)");
  } catch (const Json::exception& e) {
    throw ConfigError(file, "", sanitizeUtf8(std::string("not valid JSON: ") + e.what()));
  }
}

Json loadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return parseJson(s.str(), path);
}

namespace {

void collectDifferences(const Json& a, const Json& b, const std::string& path, std::vector<std::string>& out) {
  if (!(a.is_object() && b.is_object())) {
    if (a != b) out.push_back(path.empty() ? std::string("(top)") : path);
    return;
  }
  for (auto it = a.begin(); it != a.end(); ++it) {
    const std::string p = path.empty() ? it.key() : path + "." + it.key();
    if (!b.contains(it.key()))
      out.push_back(p);
    else
      collectDifferences(it.value(), b[it.key()], p, out);
  }
  for (auto it = b.begin(); it != b.end(); ++it)
    if (!a.contains(it.key())) out.push_back(path.empty() ? it.key() : path + "." + it.key());
}

}  // namespace

std::vector<std::string> differences(const Json& a, const Json& b, const std::string& path) {
  std::vector<std::string> out;
  collectDifferences(a, b, path, out);
  return out;
}

std::string firstDifference(const Json& a, const Json& b, const std::string& path) {
  const auto d = differences(a, b, path);
  return d.empty() ? std::string() : d.front();
}

}  // namespace uabs::config
