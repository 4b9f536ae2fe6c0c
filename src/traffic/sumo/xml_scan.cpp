// A small, strict XML scanner (elements and attributes) for SUMO configuration, net and additional files.
#include "xml_scan.hpp"

#include <cctype>
#include <charconv>

#include "uabs/core/error.hpp"

namespace uabs::traffic::sumo_detail {

const std::string* XmlElement::attribute(std::string_view key) const {
  for (const auto& [k, v] : attributes)
    if (k == key) return &v;
  return nullptr;
}

namespace {

bool nameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == ':'; }
bool nameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-' || c == '.';
}

void appendUtf8(std::string& out, unsigned long cp) {
  if (cp < 0x80) {
    out.push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

class Scanner {
 public:
  Scanner(std::string_view t, const std::string& file) : t_(t), file_(file) {}

  std::vector<XmlElement> run() {
    std::vector<XmlElement> out;
    std::vector<std::pair<std::string, int>> open;  // name, line
    bool root_seen = false;
    while (true) {
      const std::size_t lt = t_.find('<', pos_);
      if (lt == std::string_view::npos) {
        advanceTo(t_.size());
        break;
      }
      advanceTo(lt);
      if (starts("<!--")) {
        skipPast("-->", "comment");
      } else if (starts("<?")) {
        skipPast("?>", "processing instruction");
      } else if (starts("<![CDATA[")) {
        if (open.empty()) fail("CDATA outside the root element");
        skipPast("]]>", "CDATA section");
      } else if (starts("<!")) {
        skipDoctype();
      } else if (starts("</")) {
        advanceTo(pos_ + 2);
        const std::string name = readName();
        skipSpace();
        expect('>');
        if (open.empty()) fail("closing tag </" + name + "> without an opening tag");
        if (open.back().first != name)
          fail("closing tag </" + name + "> does not match <" + open.back().first + "> opened on line " +
               std::to_string(open.back().second));
        open.pop_back();
      } else {
        advanceTo(pos_ + 1);
        XmlElement e;
        e.line = line_;
        e.name = readName();
        e.depth = static_cast<int>(open.size());
        if (open.empty()) {
          if (root_seen) fail("a second root element <" + e.name + ">");
          root_seen = true;
        }
        bool empty = false;
        while (true) {
          const bool had_space = skipSpace();
          if (pos_ >= t_.size()) fail("unterminated tag <" + e.name + ">");
          if (starts("/>")) {
            advanceTo(pos_ + 2);
            empty = true;
            break;
          }
          if (t_[pos_] == '>') {
            advanceTo(pos_ + 1);
            break;
          }
          if (!had_space) fail("expected a space, '>' or '/>' in tag <" + e.name + ">");
          std::string key = readName();
          skipSpace();
          expect('=');
          skipSpace();
          if (pos_ >= t_.size() || (t_[pos_] != '"' && t_[pos_] != '\''))
            fail("attribute " + key + " of <" + e.name + "> needs a quoted value");
          const char quote = t_[pos_];
          advanceTo(pos_ + 1);
          const std::size_t end = t_.find(quote, pos_);
          if (end == std::string_view::npos) fail("unterminated value of attribute " + key);
          std::string value = decode(t_.substr(pos_, end - pos_));
          advanceTo(end + 1);
          for (const auto& [k, v] : e.attributes)
            if (k == key) fail("attribute " + key + " appears twice in <" + e.name + ">");
          e.attributes.emplace_back(std::move(key), std::move(value));
        }
        if (!empty) open.emplace_back(e.name, e.line);
        out.push_back(std::move(e));
      }
    }
    if (!open.empty()) fail("element <" + open.back().first + "> opened on line " + std::to_string(open.back().second) + " is never closed");
    if (!root_seen) fail("no XML element found");
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw ConfigError(file_, "line " + std::to_string(line_), "malformed XML: " + why);
  }
  bool starts(std::string_view s) const { return t_.substr(pos_, s.size()) == s; }
  void advanceTo(std::size_t p) {
    for (std::size_t k = pos_; k < p && k < t_.size(); ++k)
      if (t_[k] == '\n') ++line_;
    pos_ = p;
  }
  void skipPast(std::string_view end, const char* what) {
    const std::size_t e = t_.find(end, pos_ + 2);
    if (e == std::string_view::npos) fail(std::string("unterminated ") + what);
    advanceTo(e + end.size());
  }
  void skipDoctype() {
    int depth = 0;
    for (std::size_t k = pos_; k < t_.size(); ++k) {
      if (t_[k] == '<') ++depth;
      if (t_[k] == '>' && --depth == 0) {
        advanceTo(k + 1);
        return;
      }
    }
    fail("unterminated <! declaration");
  }
  bool skipSpace() {
    const std::size_t start = pos_;
    std::size_t p = pos_;
    while (p < t_.size() && xmlSpace(t_[p])) ++p;
    advanceTo(p);
    return p > start;
  }
  void expect(char c) {
    if (pos_ >= t_.size() || t_[pos_] != c) fail(std::string("expected '") + c + "'");
    advanceTo(pos_ + 1);
  }
  std::string readName() {
    if (pos_ >= t_.size() || !nameStart(t_[pos_])) fail("expected a name");
    std::size_t p = pos_;
    while (p < t_.size() && nameChar(t_[p])) ++p;
    std::string n(t_.substr(pos_, p - pos_));
    advanceTo(p);
    return n;
  }
  std::string decode(std::string_view v) const {
    std::string out;
    out.reserve(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) {
      const char c = v[k];
      if (c == '<') fail("'<' inside an attribute value");
      if (c != '&') {
        out.push_back(c);
        continue;
      }
      const std::size_t semi = v.find(';', k);
      if (semi == std::string_view::npos) fail("unterminated entity in an attribute value");
      const std::string_view ent = v.substr(k + 1, semi - k - 1);
      if (ent == "amp") out.push_back('&');
      else if (ent == "lt") out.push_back('<');
      else if (ent == "gt") out.push_back('>');
      else if (ent == "quot") out.push_back('"');
      else if (ent == "apos") out.push_back('\'');
      else if (ent.size() > 1 && ent[0] == '#') {
        unsigned long cp = 0;
        const bool hex = ent[1] == 'x' || ent[1] == 'X';
        const auto digits = ent.substr(hex ? 2 : 1);
        const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), cp, hex ? 16 : 10);
        if (digits.empty() || r.ec != std::errc() || r.ptr != digits.data() + digits.size() || cp > 0x10FFFF)
          fail("bad character reference &" + std::string(ent) + ";");
        appendUtf8(out, cp);
      } else {
        fail("unknown entity &" + std::string(ent) + ";");
      }
      k = semi;
    }
    return out;
  }

  std::string_view t_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

std::vector<XmlElement> scanXml(std::string_view text, const std::string& file) { return Scanner(text, file).run(); }

}  // namespace uabs::traffic::sumo_detail
