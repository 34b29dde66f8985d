// The data-driven bad-input corpus (tests/corpus/READER/): every file is fed to its reader and
// the outcome compared with the file's sidecar NAME.expect:
//
//   ok                       the file must read without error
//   error LINE [COLUMN]      the reader must throw a ParseError naming the file, at LINE
//   message SUBSTRING        ... whose message contains SUBSTRING (what was expected there)
//
// Lines starting with '#' are comments. A file without a sidecar (an input a fuzzer found,
// see docs/reliability.md) must either read or throw a ParseError naming the file: anything
// else escaping the reader, or a crash, fails the test.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "interp/interp.hpp"

namespace corpus {

/// One corpus file and what its sidecar expects of it.
struct Case {
  std::string path;         ///< the file's path (also the file name given to the reader)
  std::string name;         ///< the file's name within its directory
  std::string text;         ///< its bytes
  bool has_expect = false;  ///< whether NAME.expect exists
  bool ok = false;          ///< "ok": must read without error
  int line = 0;             ///< "error LINE": the expected line
  int column = 0;           ///< "error LINE COLUMN": the expected column (0: not checked)
  std::string message;      ///< "message SUBSTRING": part of the expected message
};

/// The directory tests/corpus/READER.
inline std::string directory(const std::string& reader) { return std::string(EVO_TEST_DATA) + "/../corpus/" + reader; }

/// Reads a whole file as bytes.
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Parses a sidecar's text into `c`; fails the test on a malformed sidecar.
inline void parse_expect(const std::string& text, Case& c) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "ok") {
      c.ok = true;
    } else if (key == "error") {
      words >> c.line;
      if (!(words >> c.column)) c.column = 0;
      INFO(c.name << ".expect: " << line);
      REQUIRE(c.line > 0);
    } else if (key == "message") {
      std::getline(words >> std::ws, c.message);
    } else {
      FAIL(c.name << ".expect: unknown key '" << key << "'");
    }
  }
  INFO(c.name << ".expect must say either ok or error LINE with a message");
  REQUIRE(c.ok != (c.line > 0));
  if (!c.ok) REQUIRE(!c.message.empty());
}

/// Every input file of tests/corpus/READER (sidecars excluded), sorted by name.
inline std::vector<Case> cases(const std::string& reader) {
  std::vector<Case> out;
  for (const auto& entry : std::filesystem::directory_iterator(directory(reader))) {
    const std::filesystem::path& p = entry.path();
    if (!entry.is_regular_file() || p.extension() == ".expect") continue;
    Case c;
    c.path = p.string();
    c.name = p.filename().string();
    c.text = slurp(p);
    const std::filesystem::path sidecar = p.string() + ".expect";
    if (std::filesystem::exists(sidecar)) {
      c.has_expect = true;
      parse_expect(slurp(sidecar), c);
    }
    out.push_back(std::move(c));
  }
  std::sort(out.begin(), out.end(), [](const Case& a, const Case& b) { return a.name < b.name; });
  return out;
}

/// Runs `read` (which reads c.text with c.path as the file name) and checks the outcome
/// against the sidecar: a ParseError at the expected file, line and message, or success.
inline void check(const Case& c, const std::function<void()>& read) {
  INFO("corpus file: " << c.path);
  try {
    read();
  } catch (const evo::ParseError& e) {
    INFO("error: " << e.what());
    CHECK(e.file() == c.path);
    CHECK(std::string(e.what()).rfind(c.path + ":" + std::to_string(e.line()) + ":", 0) == 0);
    if (!c.has_expect) return;  // a fuzzer's input: a clean ParseError is all it must give
    CHECK_FALSE(c.ok);
    CHECK(e.line() == c.line);
    if (c.column > 0) CHECK(e.column() == c.column);
    CHECK_THAT(e.message(), Catch::Contains(c.message));
    return;
  }
  CHECK((c.ok || !c.has_expect));
}

/// A ParseError `read` must throw; fails the test if it throws nothing.
inline evo::ParseError error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const evo::ParseError& e) {
    return e;
  }
  FAIL("expected an evo::ParseError");
  throw std::logic_error("unreachable");
}

}  // namespace corpus
