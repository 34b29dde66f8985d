// libFuzzer target: the genome reader (read_genome) over a fixed operator set.
//
// Oracles beyond "no crash, no sanitizer report": a genome that reads must validate, print
// to text that reads back to the same genome, and give the same value from the reference
// evaluator and the compiled Program; anything but a ParseError escaping the reader is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "interp/interp.hpp"

namespace {

/// Every primitive, with a few inputs, so that every reader path is reachable.
const evo::OperatorSet& fuzz_operators() {
  static const evo::OperatorSet ops = evo::make_operator_set(
      {"+", "-", "*", "/", "abs", "iflz", ">", "<", "sin", "cos", "min", "max", "neg"},
      {"time", "(pos y root)", "(angle z left-shoulder)"});
  return ops;
}

/// Stops the run with a crash report when an oracle fails.
void require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

/// libFuzzer entry point: one input is one genome text.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const evo::OperatorSet& ops = fuzz_operators();
  evo::ReadOptions opt;
  opt.file = "fuzz.gp";
  evo::Genome g;
  try {
    g = evo::read_genome(text, ops, opt);
  } catch (const evo::ParseError&) {
    return 0;
  }
  g.validate(ops);
  const std::string printed = evo::print_genome(g, ops);
  require(evo::read_genome(printed, ops) == g);
  const double inputs[3] = {0.25, -1.5, 3.0};
  const double reference = evo::eval_reference(g, inputs);
  const double compiled = evo::Program(g).eval(inputs);
  require(std::isfinite(reference));
  require(std::memcmp(&reference, &compiled, sizeof reference) == 0);
  return 0;
}
