#pragma once
/// \file xml_scan.hpp (internal)
/// Scanning XML text into its elements: what uabs reads of .sumocfg, net and additional
/// files before SUMO sees them (SUMO-free).

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace uabs::traffic::sumo_detail {

/// One element of an XML file (start or empty-element tag).
struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  int depth = 0;  ///< 0 = the root element
  int line = 1;
  const std::string* attribute(std::string_view key) const;
};

/// Scans XML text into its elements (a small, strict reader: tags, attributes, comments,
/// processing instructions, CDATA, DOCTYPE, the five predefined entities and character
/// references). Throws ConfigError naming `file` and the line on malformed XML.
std::vector<XmlElement> scanXml(std::string_view text, const std::string& file);

/// XML white space (space, tab, line feed, carriage return).
inline bool xmlSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

}  // namespace uabs::traffic::sumo_detail
