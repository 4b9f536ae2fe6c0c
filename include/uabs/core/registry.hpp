#pragma once
/// \file registry.hpp
/// What every registry of the project shares (methods, task-phase learners, channel models,
/// association rules, task kinds: each a list of entries with a `name`, made from a .def
/// file): lookup by name and the list of names for error messages.

#include <string>
#include <string_view>
#include <vector>

namespace uabs {

/// The entry of `registry` named `name`, or null.
template <class Entry>
const Entry* findByName(const std::vector<Entry>& registry, std::string_view name) {
  for (const auto& e : registry)
    if (e.name == name) return &e;
  return nullptr;
}

/// The entries' names in registration order, comma-separated ("a, b, c").
template <class Entry>
std::string namesOf(const std::vector<Entry>& registry) {
  std::string s;
  for (const auto& e : registry) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

}  // namespace uabs
