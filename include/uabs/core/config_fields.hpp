#pragma once
/// \file config_fields.hpp
/// One list of fields per configuration struct drives parsing, validation, writing and
/// documentation, so the four can never disagree.
///
/// A struct declares its fields once:
/// \code
///   struct Motion {
///     double speed_mps = 20.0;
///     template <class V> void fields(V& v) {
///       v("speed_mps", speed_mps, positive(), "UABS speed v_u [m/s] (Table I)");
///     }
///   };
/// \endcode
/// `readConfig` rejects unknown keys and out-of-range values with a ConfigError that
/// names the file and the full key path (e.g. `task.uabs.speed_mps`); keys that are
/// absent keep their defaults. `toJson` writes every field, defaults included, which is
/// how a run folder records its fully resolved configuration.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "uabs/core/error.hpp"

namespace uabs::config {

using Json = nlohmann::ordered_json;

/// Allowed numeric range of a field (applied element-wise to arrays).
struct Check {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_inclusive = true;
  bool hi_inclusive = true;

  bool accepts(double x) const noexcept {
    if (std::isnan(x)) return false;
    const bool above = lo_inclusive ? x >= lo : x > lo;
    const bool below = hi_inclusive ? x <= hi : x < hi;
    return above && below;
  }
  std::string describe() const;
};

inline Check any() { return {}; }
inline Check positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
inline Check nonNegative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
inline Check between(double lo, double hi) { return {lo, hi, true, true}; }
inline Check probability() { return between(0.0, 1.0); }
inline Check atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, true}; }

/// Specialise for an enum to read and write it by name:
/// `template <> struct EnumNames<LosMode> { static constexpr std::array<std::pair<LosMode,
/// const char*>, 2> values{{{LosMode::Draw, "draw"}, {LosMode::Mean, "mean"}}}; };`
template <class E>
struct EnumNames;

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires { EnumNames<E>::values; };

template <NamedEnum E>
std::string enumName(E e) {
  for (const auto& [value, name] : EnumNames<E>::values)
    if (value == e) return name;
  return "?";
}

template <NamedEnum E>
std::optional<E> enumFromName(std::string_view s) {
  for (const auto& [value, name] : EnumNames<E>::values)
    if (s == name) return value;
  return std::nullopt;
}

template <NamedEnum E>
std::string enumChoices() {
  std::string out;
  for (const auto& [value, name] : EnumNames<E>::values) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};
template <class T>
struct IsArray : std::false_type {};
template <class T, std::size_t N>
struct IsArray<std::array<T, N>> : std::true_type {};
template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

class Reader;
class Writer;

template <class T>
concept HasFields = requires(T& t, Reader& r) { t.fields(r); };

/// Parses one JSON object into a struct, field by field. A struct may also declare
/// `void validate(const Reader& r) const` for checks across fields; it reports with
/// `r.failField("key", "why")`.
class Reader {
 public:
  Reader(const Json& object, std::string file, std::string path)
      : j_(object), file_(std::move(file)), path_(std::move(path)) {
    if (!j_.is_object()) fail(path_, "expected a JSON object, got " + std::string(j_.type_name()));
  }

  template <class T>
  Reader& operator()(const char* key, T& value, Check check = {}, const char* /*doc*/ = "") {
    known_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end()) return *this;
    parse(*it, value, check, join(key));
    return *this;
  }

  /// Throws if the object holds a key that no field declared.
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (known_.count(it.key()) == 0) {
        std::string known;
        for (const auto& k : known_) known += (known.empty() ? "" : ", ") + k;
        fail(join(it.key().c_str()), "unknown key (known keys here: " + known + ")");
      }
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw ConfigError(file_, key, message);
  }

  /// Fails on a field of this object (for cross-field checks in a struct's validate()).
  [[noreturn]] void failField(const char* key, const std::string& message) const { fail(join(key), message); }
  [[noreturn]] void failField(const std::string& key, const std::string& message) const { failField(key.c_str(), message); }

  const std::string& file() const noexcept { return file_; }

 private:
  std::string join(const char* key) const { return path_.empty() ? std::string(key) : path_ + "." + key; }

  template <class T>
  void parse(const Json& j, T& value, const Check& check, const std::string& where) const {
    if constexpr (std::is_same_v<T, bool>) {
      if (!j.is_boolean()) fail(where, "expected true or false, got " + j.dump());
      value = j.get<bool>();
    } else if constexpr (NamedEnum<T>) {
      if (!j.is_string()) fail(where, "expected one of: " + enumChoices<T>());
      const auto e = enumFromName<T>(j.get<std::string>());
      if (!e) fail(where, "unknown value \"" + j.get<std::string>() + "\" (choose one of: " + enumChoices<T>() + ")");
      value = *e;
    } else if constexpr (std::is_integral_v<T>) {
      if (!j.is_number_integer() && !(j.is_number_float() && std::floor(j.get<double>()) == j.get<double>()))
        fail(where, "expected an integer, got " + j.dump());
      const double x = j.get<double>();
      if (std::is_unsigned_v<T> && x < 0) fail(where, "must not be negative (got " + j.dump() + ")");
      if (!check.accepts(x)) fail(where, "must be " + check.describe() + " (got " + j.dump() + ")");
      value = j.is_number_unsigned() ? static_cast<T>(j.get<std::uint64_t>()) : static_cast<T>(j.get<std::int64_t>());
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!j.is_number()) fail(where, "expected a number, got " + j.dump());
      const double x = j.get<double>();
      if (!check.accepts(x)) fail(where, "must be " + check.describe() + " (got " + j.dump() + ")");
      value = static_cast<T>(x);
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!j.is_string()) fail(where, "expected a string, got " + j.dump());
      value = j.get<std::string>();
    } else if constexpr (std::is_same_v<T, Json>) {
      value = j;
    } else if constexpr (IsOptional<T>::value) {
      if (j.is_null()) {
        value.reset();
      } else {
        typename T::value_type inner{};
        if (value) inner = *value;
        parse(j, inner, check, where);
        value = std::move(inner);
      }
    } else if constexpr (IsArray<T>::value) {
      if (!j.is_array() || j.size() != std::tuple_size_v<T>)
        fail(where, "expected an array of " + std::to_string(std::tuple_size_v<T>) + " values, got " + j.dump());
      for (std::size_t k = 0; k < value.size(); ++k) parse(j[k], value[k], check, where + "[" + std::to_string(k) + "]");
    } else if constexpr (IsVector<T>::value) {
      if (!j.is_array()) fail(where, "expected an array, got " + std::string(j.type_name()));
      T out(j.size());
      for (std::size_t k = 0; k < j.size(); ++k) parse(j[k], out[k], check, where + "[" + std::to_string(k) + "]");
      value = std::move(out);
    } else if constexpr (HasFields<T>) {
      Reader nested(j, file_, where);
      value.fields(nested);
      nested.finish();
      if constexpr (requires { value.validate(nested); }) value.validate(nested);
    } else {
      static_assert(sizeof(T) == 0, "unsupported configuration field type");
    }
  }

  const Json& j_;
  std::string file_;
  std::string path_;
  std::set<std::string> known_;
};

/// True in a struct's fields() when it is being read: a field declared only under
/// `if constexpr (kReading<V>)` is accepted on input but never written or described (a key
/// kept readable for configurations stored by earlier versions).
template <class V>
inline constexpr bool kReading = std::is_same_v<V, Reader>;

/// Writes a struct's fields (defaults included) as a JSON object, in declaration order.
class Writer {
 public:
  template <class T>
  Writer& operator()(const char* key, T& value, Check = {}, const char* = "") {
    out_[key] = write(value);
    return *this;
  }
  Json take() { return std::move(out_); }

  template <class T>
  static Json write(const T& value) {
    if constexpr (NamedEnum<T>) {
      return enumName(value);
    } else if constexpr (IsOptional<T>::value) {
      return value ? write(*value) : Json(nullptr);
    } else if constexpr (IsArray<T>::value || IsVector<T>::value) {
      Json a = Json::array();
      for (const auto& x : value) a.push_back(write(x));
      return a;
    } else if constexpr (HasFields<T>) {
      T copy = value;
      Writer w;
      copy.fields(w);
      return w.take();
    } else {
      return Json(value);
    }
  }

 private:
  Json out_ = Json::object();
};

/// One row of the configuration reference (`uabs config --describe`).
struct FieldDoc {
  std::string key;
  std::string default_value;
  std::string allowed;
  std::string doc;
};

/// Lists every field with its default, allowed values and description.
class Describer {
 public:
  explicit Describer(std::string path = {}) : path_(std::move(path)) {}

  template <class T>
  Describer& operator()(const char* key, T& value, Check check = {}, const char* doc = "") {
    const std::string where = path_.empty() ? std::string(key) : path_ + "." + key;
    if constexpr (HasFields<T>) {
      Describer nested(where);
      value.fields(nested);
      for (auto& row : nested.rows_) rows_.push_back(std::move(row));
    } else {
      std::string allowed;
      if constexpr (NamedEnum<T>) {
        allowed = enumChoices<T>();
      } else if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
        allowed = check.describe();
      } else if constexpr (IsArray<T>::value || IsVector<T>::value) {
        if constexpr (std::is_arithmetic_v<typename T::value_type>) allowed = "each " + check.describe();
      }
      rows_.push_back({where, Writer::write(value).dump(), allowed, doc});
    }
    return *this;
  }
  const std::vector<FieldDoc>& rows() const noexcept { return rows_; }

 private:
  std::string path_;
  std::vector<FieldDoc> rows_;
};

/// Reads `j` into `out` (fields absent from `j` keep the values already in `out`).
template <HasFields T>
void readConfig(const Json& j, T& out, const std::string& file, const std::string& path = {}) {
  Reader r(j, file, path);
  out.fields(r);
  r.finish();
  if constexpr (requires { out.validate(r); }) out.validate(r);
}

template <HasFields T>
Json toJson(const T& value) {
  return Writer::write(value);
}

template <HasFields T>
std::vector<FieldDoc> describe(const T& value) {
  T copy = value;
  Describer d;
  copy.fields(d);
  return d.rows();
}

template <HasFields T>
std::vector<FieldDoc> describe() {
  return describe(T{});
}

/// Parses JSON text; a syntax error becomes a ConfigError naming the file and position.
Json parseJson(const std::string& text, const std::string& file);

/// Reads and parses a JSON file; a missing file or a syntax error names the file.
Json loadJsonFile(const std::string& path);

/// The first key where two JSON values differ ("config.reinforce.learning_rate"), "" if equal.
std::string firstDifference(const Json& a, const Json& b, const std::string& path = "");
/// Every key where they differ, in firstDifference's order (a's keys, then b's extra ones).
std::vector<std::string> differences(const Json& a, const Json& b, const std::string& path = "");

}  // namespace uabs::config
