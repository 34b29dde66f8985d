// Helpers shared by the xml tests.
#pragma once

#include <catch2/catch.hpp>

#include <functional>
#include <stdexcept>
#include <string>

#include "interp/interp.hpp"

namespace xml_test {

/// `base` with 1..max_edits random edits: a character replaced by one of `alphabet`, 1..8
/// characters erased, or one of `alphabet` inserted (for the mutation-fuzz loops).
inline std::string mutated(evo::Rng& rng, const std::string& base, const std::string& alphabet, int max_edits) {
  std::string t = base;
  const int edits = 1 + static_cast<int>(rng.below(static_cast<uint64_t>(max_edits)));
  for (int k = 0; k < edits; ++k) {
    const size_t at = rng.below(t.size());
    switch (rng.below(3)) {
      case 0: t[at] = alphabet[rng.below(alphabet.size())]; break;
      case 1: t.erase(at, 1 + rng.below(8)); break;
      default: t.insert(at, 1, alphabet[rng.below(alphabet.size())]); break;
    }
  }
  return t;
}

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
