// evomotion xml: loading a document with tinyxml2 and reading leaf values, shared by the
// configuration and controller readers.
#include <tinyxml2.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "xml/xml.hpp"

namespace evo::xml {

std::string Warning::text() const {
  std::string s;
  if (!file.empty()) s += file + ":";
  s += std::to_string(line) + ": " + message;
  return s;
}

namespace detail {

namespace {

/// A short description of a tinyxml2 parse error.
std::string describe(tinyxml2::XMLError e) {
  using namespace tinyxml2;
  switch (e) {
    case XML_ERROR_PARSING_ELEMENT: return "bad element";
    case XML_ERROR_PARSING_ATTRIBUTE: return "bad attribute";
    case XML_ERROR_PARSING_TEXT: return "bad text";
    case XML_ERROR_PARSING_CDATA: return "bad CDATA section";
    case XML_ERROR_PARSING_COMMENT: return "bad comment";
    case XML_ERROR_PARSING_DECLARATION: return "bad declaration";
    case XML_ERROR_PARSING_UNKNOWN: return "bad markup";
    case XML_ERROR_EMPTY_DOCUMENT: return "empty document";
    case XML_ERROR_MISMATCHED_ELEMENT: return "end tag does not match the open element";
    case XML_ELEMENT_DEPTH_EXCEEDED:
      return "elements nested more than " + std::to_string(kMaxElementDepth) +
             " levels deep (tinyxml2's limit; a genome deeper than " + std::to_string(kMaxXmlGenomeDepth) + ")";
    default: return XMLDocument::ErrorIDToName(e);
  }
}

/// Where an end tag first fails to match its start tag, found by a small scan of the raw
/// text (tinyxml2 reports the line of the open element instead). Returns false if the scan
/// finds no such end tag.
bool find_mismatched_end_tag(std::string_view t, int* line, int* column, std::string* message) {
  struct Open {
    std::string name;
    int line;
  };
  std::vector<Open> open;
  int ln = 1;
  size_t line_start = 0;
  auto col_at = [&](size_t at) {
    int c = 1;
    for (size_t k = line_start; k < at; ++k)
      if ((static_cast<unsigned char>(t[k]) & 0xC0) != 0x80) ++c;  // count code points, not bytes
    return c;
  };
  // Advances i to just past `end`, counting lines; false if `end` never comes.
  auto skip_past = [&](size_t& i, std::string_view end) {
    const size_t at = t.find(end, i);
    const size_t stop = at == std::string_view::npos ? t.size() : at + end.size();
    for (; i < stop; ++i)
      if (t[i] == '\n') ++ln, line_start = i + 1;
    return at != std::string_view::npos;
  };
  auto name_at = [&](size_t i) {
    size_t e = i;
    while (e < t.size() && t[e] != '>' && t[e] != '/' && t[e] != ' ' && t[e] != '\t' && t[e] != '\r' &&
           t[e] != '\n')
      ++e;
    return std::string(t.substr(i, e - i));
  };
  size_t i = 0;
  while (i < t.size()) {
    if (t[i] == '\n') {
      ++ln, line_start = ++i;
      continue;
    }
    if (t[i] != '<') {
      ++i;
      continue;
    }
    const std::string_view rest = t.substr(i);
    if (rest.starts_with("<!--")) {
      if (!skip_past(i, "-->")) return false;
    } else if (rest.starts_with("<![CDATA[")) {
      if (!skip_past(i, "]]>")) return false;
    } else if (rest.starts_with("<?")) {
      if (!skip_past(i, "?>")) return false;
    } else if (rest.starts_with("<!")) {
      if (!skip_past(i, ">")) return false;
    } else if (rest.starts_with("</")) {
      const std::string name = name_at(i + 2);
      if (open.empty() || open.back().name != name) {
        *line = ln;
        *column = col_at(i);
        *message = open.empty() ? "end tag </" + name + "> without a start tag"
                                : "end tag </" + name + "> does not match <" + open.back().name +
                                      "> (opened at line " + std::to_string(open.back().line) + ")";
        return true;
      }
      open.pop_back();
      if (!skip_past(i, ">")) return false;
    } else {
      const int start_line = ln;
      const std::string name = name_at(i + 1);
      // Find the tag's '>' outside quoted attribute values.
      char quote = 0;
      size_t k = i + 1;
      for (; k < t.size(); ++k) {
        if (t[k] == '\n') ++ln, line_start = k + 1;
        if (quote) {
          if (t[k] == quote) quote = 0;
        } else if (t[k] == '"' || t[k] == '\'') {
          quote = t[k];
        } else if (t[k] == '>') {
          break;
        }
      }
      if (k == t.size()) return false;
      if (t[k - 1] != '/') open.push_back({name, start_line});
      i = k + 1;
    }
  }
  return false;
}

/// The most attributes an element may have. evomotion's XML formats use at most a few;
/// tinyxml2's attribute handling is quadratic (100,000 attributes on one element took 55 s).
constexpr size_t kMaxAttributes = 256;

/// Throws a ParseError at the first start tag with more than kMaxAttributes attributes (its
/// '=' signs outside quoted values), before tinyxml2 sees the text. Linear in the text.
void check_attribute_counts(std::string_view t, const std::string& file) {
  int line = 1;
  size_t i = 0;
  auto skip_past = [&](std::string_view end) {
    const size_t at = t.find(end, i);
    const size_t stop = at == std::string_view::npos ? t.size() : at + end.size();
    for (; i < stop; ++i)
      if (t[i] == '\n') ++line;
  };
  while (i < t.size()) {
    if (t[i] == '\n') ++line;
    if (t[i] != '<') {
      ++i;
      continue;
    }
    const std::string_view rest = t.substr(i);
    if (rest.starts_with("<!--")) {
      skip_past("-->");
    } else if (rest.starts_with("<![CDATA[")) {
      skip_past("]]>");
    } else if (rest.starts_with("<?")) {
      skip_past("?>");
    } else if (rest.starts_with("<!") || rest.starts_with("</")) {
      skip_past(">");
    } else {
      const int start_line = line;
      size_t name_end = i + 1;
      while (name_end < t.size() && !std::strchr(" \t\r\n/>", t[name_end])) ++name_end;
      size_t attributes = 0;
      char quote = 0;
      size_t k = i + 1;
      for (; k < t.size(); ++k) {
        const char c = t[k];
        if (c == '\n') ++line;
        if (quote) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '=') {
          if (++attributes > kMaxAttributes)
            throw ParseError(file, start_line, 1,
                             "element <" + std::string(t.substr(i + 1, name_end - i - 1)) + "> has more than " +
                                 std::to_string(kMaxAttributes) +
                                 " attributes; evomotion's XML formats use a few per element");
        } else if (c == '>') {
          break;
        }
      }
      i = k + 1;
    }
  }
}

}  // namespace

const tinyxml2::XMLElement* parse_document(tinyxml2::XMLDocument& doc, std::string_view text, const std::string& file,
                                           std::string_view root_name) {
  check_attribute_counts(text, file);
  const tinyxml2::XMLError e = doc.Parse(text.data(), text.size());
  if (e != tinyxml2::XML_SUCCESS) {
    std::string msg = "malformed XML: " + describe(e);
    // tinyxml2's detail follows "Line number=N: " in ErrorStr(), e.g. "XMLElement name=h".
    const std::string full = doc.ErrorStr() ? doc.ErrorStr() : "";
    const size_t at = full.find("Line number=");
    if (at != std::string::npos) {
      const size_t colon = full.find(": ", at);
      if (colon != std::string::npos && colon + 2 < full.size()) msg += " (" + full.substr(colon + 2) + ")";
    }
    int line = doc.ErrorLineNum() > 0 ? doc.ErrorLineNum() : 1, column = 1;
    std::string exact;
    if (e == tinyxml2::XML_ERROR_MISMATCHED_ELEMENT && find_mismatched_end_tag(text, &line, &column, &exact))
      msg = "malformed XML: " + exact;
    throw ParseError(file, line, column, msg);
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root) throw ParseError(file, 1, 1, "malformed XML: no root element");
  if (const tinyxml2::XMLElement* extra = root->NextSiblingElement())
    throw ParseError(file, extra->GetLineNum(), 1,
                     std::string("malformed XML: a second root element <") + extra->Name() + "> after <" +
                         root->Name() + ">");
  if (std::string_view(root->Name()) != root_name)
    throw ParseError(file, root->GetLineNum(), 1,
                     "expected the root element <" + std::string(root_name) + ">, got <" + root->Name() + ">");
  return root;
}

std::string_view trim(std::string_view s) {
  const char* ws = " \t\r\n";
  const size_t b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  const size_t e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::string leaf_text(const tinyxml2::XMLElement* e, const std::string& file, int* line) {
  std::string raw;
  int first_line = 0;
  for (const tinyxml2::XMLNode* n = e->FirstChild(); n; n = n->NextSibling()) {
    if (const tinyxml2::XMLElement* child = n->ToElement())
      throw ParseError(file, child->GetLineNum(), 1,
                       std::string(e->Name()) + ": expected a value, got an element <" + child->Name() + ">");
    if (const tinyxml2::XMLText* t = n->ToText()) {
      const char* v = t->Value();
      // tinyxml2 records a text node's line after skipping its leading white space.
      if (first_line == 0 && !trim(v).empty()) first_line = t->GetLineNum();
      raw += v;
    }
  }
  if (line) *line = first_line > 0 ? first_line : e->GetLineNum();
  return std::string(trim(raw));
}

int line_of(const tinyxml2::XMLElement* e) { return e->GetLineNum(); }

bool parse_integer(std::string_view s, long long* out) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+') return false;
  const char* end = s.data() + s.size();
  long long v = 0;
  const auto r = std::from_chars(s.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end) return false;
  *out = v;
  return true;
}

bool parse_real(std::string_view s, double* out) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+' || s.front() == ' ') return false;
  const char* end = s.data() + s.size();
  double v = 0;
  const auto r = std::from_chars(s.data(), end, v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

std::string upper(std::string_view s) {
  std::string r(s);
  for (char& c : r)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return r;
}

bool symbol_primitive(std::string_view symbol, Op* op) {
  const std::string u = upper(symbol);
  if (u == "GT") return find_primitive(">", op);
  if (u == "LT") return find_primitive("<", op);
  std::string lower(symbol);
  for (char& c : lower)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return find_primitive(lower, op);
}

std::string primitive_symbol(Op op) {
  if (op == Op::Gt) return "GT";
  if (op == Op::Lt) return "LT";
  return upper(primitive(op).name);
}

}  // namespace detail

}  // namespace evo::xml
