// bench/arguments.hpp: command-line options of the benchmark programs. Every option is checked
// before any work; a bad one ends the program with status 2 and a message naming the program,
// the option and what was expected.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/spread.hpp"

namespace evo::bench {

/// Prints "PROGRAM: MESSAGE" and the usage on stderr and exits with status 2.
[[noreturn]] inline void usage_error(const std::string& message, const char* usage) {
  std::fprintf(stderr, "%s: %s\nusage: %s\n", program_name(), message.c_str(), usage);
  std::exit(2);
}

/// The integer value of option argv[i] (the option) taken from argv[i + 1], within [lo, hi];
/// advances i past it. Anything else is a usage error.
inline long long int_option(int argc, char** argv, int& i, long long lo, long long hi, const char* usage) {
  const std::string option = argv[i];
  if (i + 1 >= argc) usage_error(option + " needs a value (an integer in " + std::to_string(lo) + ".." +
                                     std::to_string(hi) + ")", usage);
  const char* text = argv[++i];
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi)
    usage_error(option + " expects an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
                    ", got '" + text + "'",
                usage);
  return v;
}

/// The string value of option argv[i] taken from argv[i + 1]; advances i past it.
inline std::string string_option(int argc, char** argv, int& i, const char* usage) {
  const std::string option = argv[i];
  if (i + 1 >= argc || argv[i + 1][0] == '\0') usage_error(option + " needs a value", usage);
  return argv[++i];
}

}  // namespace evo::bench
