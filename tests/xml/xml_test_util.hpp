// Helpers shared by the xml tests.
#pragma once

#include <catch2/catch.hpp>

#include <functional>
#include <stdexcept>
#include <string>

#include "interp/interp.hpp"

namespace xml_test {

/// The ParseError `f` throws; fails the test if it throws nothing or something else.
inline evo::ParseError parse_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const evo::ParseError& e) {
    return e;
  }
  FAIL("expected an evo::ParseError");
  throw std::logic_error("unreachable");
}

/// 1-based line of the first occurrence of `needle` in `text`; fails the test if absent.
inline int line_of(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  REQUIRE(at != std::string::npos);
  int line = 1;
  for (size_t i = 0; i < at; ++i)
    if (text[i] == '\n') ++line;
  return line;
}

/// `text` with the first occurrence of `from` replaced by `to`; fails the test if absent.
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  return text;
}

/// `text` with every LF turned into CRLF and every run of four spaces into a tab.
inline std::string crlf_tabs(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 4, "    ") == 0) {
      out += '\t';
      i += 3;
    } else if (text[i] == '\n') {
      out += "\r\n";
    } else {
      out += text[i];
    }
  }
  return out;
}

/// Path of a file in tests/data.
inline std::string data(const std::string& name) { return std::string(EVO_TEST_DATA) + "/" + name; }
/// Path of a file in examples/.
inline std::string example(const std::string& name) { return std::string(EVO_TEST_DATA) + "/../../examples/" + name; }

}  // namespace xml_test
