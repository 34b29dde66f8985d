// The JSON reader of sim/json.hpp: recursive descent over the text with a depth limit, keeping
// the line and column (in characters) of every value.
#include "sim/json.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

#include "interp/interp.hpp"

namespace evo::sim::detail {

const Json* Json::find(std::string_view key) const {
  if (type != Type::Object) return nullptr;
  for (const auto& m : members)
    if (m.first == key) return &m.second;
  return nullptr;
}

const char* Json::type_name(Type t) {
  switch (t) {
    case Type::Null: return "null";
    case Type::Bool: return "a boolean";
    case Type::Number: return "a number";
    case Type::String: return "a string";
    case Type::Array: return "an array";
    case Type::Object: return "an object";
  }
  return "?";
}

namespace {

constexpr int kMaxDepth = 1000;

class Parser {
 public:
  Parser(std::string_view text, const std::string& file) : s_(text), file_(file) {}

  Json document() {
    // A UTF-8 byte order mark is allowed before the value (RFC 8259, section 8.1).
    if (s_.substr(0, 3) == "\xEF\xBB\xBF") advance(3);
    space();
    if (at_ >= s_.size()) fail("expected a JSON value, found the end of the file");
    Json v = value(0);
    space();
    if (at_ < s_.size()) fail("expected the end of the file after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw evo::ParseError(file_, line_, column_, what); }

  void advance(size_t n = 1) {
    for (size_t i = 0; i < n && at_ < s_.size(); ++i, ++at_) {
      const unsigned char c = static_cast<unsigned char>(s_[at_]);
      if (c == '\n') {
        ++line_;
        column_ = 1;
      } else if ((c & 0xC0) != 0x80) {  // a UTF-8 continuation byte is not a new character
        ++column_;
      }
    }
  }

  void space() {
    while (at_ < s_.size() && (s_[at_] == ' ' || s_[at_] == '\t' || s_[at_] == '\n' || s_[at_] == '\r')) advance();
  }

  void expect_word(std::string_view w) {
    if (s_.substr(at_, w.size()) != w) fail("expected a JSON value");
    advance(w.size());
  }

  Json value(int depth) {
    if (depth >= kMaxDepth) fail("JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
    Json v;
    v.line = line_;
    v.column = column_;
    const char c = s_[at_];
    if (c == '{') {
      v.type = Json::Type::Object;
      advance();
      space();
      if (at_ < s_.size() && s_[at_] == '}') {
        advance();
        return v;
      }
      for (;;) {
        space();
        if (at_ >= s_.size() || s_[at_] != '"') fail("expected a string key in the object");
        const int kl = line_, kc = column_;
        std::string key = string_literal();
        for (const auto& m : v.members)
          if (m.first == key) throw evo::ParseError(file_, kl, kc, "duplicate key \"" + key + "\" in the object");
        space();
        if (at_ >= s_.size() || s_[at_] != ':') fail("expected ':' after the key \"" + key + "\"");
        advance();
        space();
        if (at_ >= s_.size()) fail("expected a value for the key \"" + key + "\", found the end of the file");
        Json item = value(depth + 1);
        v.members.push_back(JsonMember{std::move(key), std::move(item)});
        space();
        if (at_ < s_.size() && s_[at_] == ',') {
          advance();
          continue;
        }
        if (at_ < s_.size() && s_[at_] == '}') {
          advance();
          return v;
        }
        fail("expected ',' or '}' in the object");
      }
    }
    if (c == '[') {
      v.type = Json::Type::Array;
      advance();
      space();
      if (at_ < s_.size() && s_[at_] == ']') {
        advance();
        return v;
      }
      for (;;) {
        space();
        if (at_ >= s_.size()) fail("expected a value in the array, found the end of the file");
        v.items.push_back(value(depth + 1));
        space();
        if (at_ < s_.size() && s_[at_] == ',') {
          advance();
          continue;
        }
        if (at_ < s_.size() && s_[at_] == ']') {
          advance();
          return v;
        }
        fail("expected ',' or ']' in the array");
      }
    }
    if (c == '"') {
      v.type = Json::Type::String;
      v.string = string_literal();
      return v;
    }
    if (c == 't') {
      expect_word("true");
      v.type = Json::Type::Bool;
      v.boolean = true;
      return v;
    }
    if (c == 'f') {
      expect_word("false");
      v.type = Json::Type::Bool;
      return v;
    }
    if (c == 'n') {
      expect_word("null");
      return v;
    }
    if (c == '-' || (c >= '0' && c <= '9')) {
      v.type = Json::Type::Number;
      v.number = number();
      return v;
    }
    fail("expected a JSON value");
  }

  double number() {
    const size_t start = at_;
    size_t i = at_;
    auto digits = [&] {
      const size_t b = i;
      while (i < s_.size() && s_[i] >= '0' && s_[i] <= '9') ++i;
      return i > b;
    };
    if (i < s_.size() && s_[i] == '-') ++i;
    if (i < s_.size() && s_[i] == '0') {
      ++i;
    } else if (!digits()) {
      fail("expected digits in the number");
    }
    if (i < s_.size() && s_[i] == '.') {
      ++i;
      if (!digits()) fail("expected digits after the decimal point");
    }
    if (i < s_.size() && (s_[i] == 'e' || s_[i] == 'E')) {
      ++i;
      if (i < s_.size() && (s_[i] == '+' || s_[i] == '-')) ++i;
      if (!digits()) fail("expected digits in the exponent");
    }
    const std::string text(s_.substr(start, i - start));
    errno = 0;
    const double d = std::strtod(text.c_str(), nullptr);
    if (!std::isfinite(d) || (errno == ERANGE && std::fabs(d) > 1.0)) fail("number " + text + " is out of range");
    advance(i - start);
    return d;
  }

  static void put_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  unsigned hex4() {
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      if (at_ >= s_.size()) fail("expected 4 hex digits after \\u");
      const char h = s_[at_];
      v <<= 4;
      if (h >= '0' && h <= '9')
        v |= static_cast<unsigned>(h - '0');
      else if (h >= 'a' && h <= 'f')
        v |= static_cast<unsigned>(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F')
        v |= static_cast<unsigned>(h - 'A' + 10);
      else
        fail("expected 4 hex digits after \\u");
      advance();
    }
    return v;
  }

  std::string string_literal() {
    advance();  // the opening quote
    std::string out;
    for (;;) {
      if (at_ >= s_.size()) fail("unterminated string");
      const unsigned char c = static_cast<unsigned char>(s_[at_]);
      if (c == '"') {
        advance();
        return out;
      }
      if (c < 0x20) fail("control character in a string (escape it)");
      if (c != '\\') {
        out += static_cast<char>(c);
        advance();
        continue;
      }
      advance();
      if (at_ >= s_.size()) fail("unterminated string");
      const char e = s_[at_];
      advance();
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned cp = hex4();
          if (cp >= 0xD800 && cp <= 0xDBFF) {  // a surrogate pair
            if (s_.substr(at_, 2) != "\\u") fail("expected the second half of a surrogate pair");
            advance(2);
            const unsigned lo = hex4();
            if (lo < 0xDC00 || lo > 0xDFFF) fail("expected the second half of a surrogate pair");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            fail("a lone second half of a surrogate pair");
          }
          put_utf8(out, cp);
          break;
        }
        default: fail(std::string("unknown escape \\") + e);
      }
    }
  }

  std::string_view s_;
  const std::string& file_;
  size_t at_ = 0;
  int line_ = 1, column_ = 1;
};

}  // namespace

Json parse_json(std::string_view text, const std::string& file) { return Parser(text, file).document(); }

}  // namespace evo::sim::detail
