// libFuzzer target: the .gp controller file reader (read_controller_file), with a resolver
// that knows the creature "sims" (Karl Sims' five-box creature's inputs).
//
// Oracles: only ParseError may escape the reader; a file that reads must write back to text
// that reads to the same contents (read(write(f)) == f, the documented round trip).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "interp/interp.hpp"
#include "sim/sim.hpp"

namespace {

/// The sims creature's inputs for "sims"; UsageError (as documented) for any other name.
std::vector<std::string> resolve_inputs(const std::string& creature) {
  static const std::vector<std::string> sims = evo::sim::sims_creature().inputs();
  if (creature == "sims") return sims;
  throw evo::UsageError("unknown creature " + creature);
}

/// Stops the run with a crash report when an oracle fails.
void require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

/// libFuzzer entry point: one input is one .gp file's text.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  evo::ReadOptions opt;
  opt.file = "fuzz.gp";
  evo::ControllerFile f;
  try {
    f = evo::read_controller_file(text, resolve_inputs, opt);
  } catch (const evo::ParseError&) {
    return 0;
  }
  const evo::OperatorSet ops = evo::file_operator_set(f, resolve_inputs(f.creature));
  const std::string written = evo::write_controller_file(f, ops);
  const evo::ControllerFile back = evo::read_controller_file(written, resolve_inputs);
  require(back.creature == f.creature && back.operators == f.operators && back.controller == f.controller &&
          back.meta == f.meta);
  return 0;
}
