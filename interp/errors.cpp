// evomotion interp: error types.
#include "interp/interp.hpp"

namespace evo {

namespace {
/// "FILE:LINE:COL: MESSAGE", or "LINE:COL: MESSAGE" when `file` is empty.
std::string located(const std::string& file, int line, int column, const std::string& message) {
  std::string out;
  if (!file.empty()) {
    out += file;
    out += ':';
  }
  out += std::to_string(line);
  out += ':';
  out += std::to_string(column);
  out += ": ";
  out += message;
  return out;
}
}  // namespace

ParseError::ParseError(std::string file, int line, int column, std::string message)
    : std::runtime_error(located(file, line, column, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(std::move(message)) {}

}  // namespace evo
