#pragma once
/// \file utf8.hpp
/// UTF-8 checks for text that reaches JSON (file names, file contents, error messages):
/// nlohmann's dump() throws on invalid UTF-8, so everything that may hold bytes from
/// outside (a user's file) is checked or sanitised before it is logged.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace uabs {

/// The byte offset of the first invalid UTF-8 sequence in `text`, or nullopt if it is
/// valid UTF-8 (overlong forms, surrogates and code points above U+10FFFF are invalid).
std::optional<std::size_t> invalidUtf8Offset(std::string_view text);

inline bool isValidUtf8(std::string_view text) { return !invalidUtf8Offset(text); }

/// `text` with every invalid byte replaced by U+FFFD (the replacement character).
std::string sanitizeUtf8(std::string_view text);

/// A JSON value with every string and key made valid UTF-8 (sanitizeUtf8).
nlohmann::ordered_json sanitizeJson(const nlohmann::ordered_json& value);

/// dump() that never throws on invalid UTF-8 (replaces it with U+FFFD).
std::string safeDump(const nlohmann::ordered_json& value, int indent = -1);

}  // namespace uabs
