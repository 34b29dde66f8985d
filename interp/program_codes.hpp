// evomotion interp (internal): the instruction codes of the compiled Program and the row
// block of Program::eval_rows, shared by interp/program.cpp and the AVX kernel
// (interp/program_avx.cpp). Included only by those two.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "interp/interp.hpp"

namespace evo::detail::program_codes {

// Instruction codes of the compiled program. Codes below kOpCount are the
// primitives (Op values) working on the stack; the rest are pushes and fused
// "binary op with a terminal operand" instructions, which halve the dispatch
// count: R = the terminal is the right operand, L = the left one; C = constant
// (in Instr::value, already sanitised), I = input slot (in Instr::arg).
inline constexpr uint8_t kOpCount = static_cast<uint8_t>(Op::Count_);
inline constexpr uint8_t kPushConst = kOpCount;
inline constexpr uint8_t kPushInput = kOpCount + 1;
inline constexpr uint8_t kFusedBase = kOpCount + 2;
/// Number of binary primitives (each has four fused codes).
inline constexpr int kBinaryCount = [] {
  int n = 0;
  for (int k : kArity) n += k == 2;
  return n;
}();
/// Fused variant offsets within a binary op's block of four codes.
enum Variant : uint8_t { RC = 0, RI = 1, LC = 2, LI = 3 };

/// Control flow for lazy iflz: pop the condition, skip `arg` instructions if it is not negative.
inline constexpr uint8_t kJumpIfNotNeg = kFusedBase + 4 * kBinaryCount;
/// Control flow for lazy iflz: skip `arg` instructions.
inline constexpr uint8_t kJump = kJumpIfNotNeg + 1;
/// An iflz whose two branches together compile to at least this many
/// instructions is evaluated lazily (only the chosen branch runs); smaller
/// ones use the branch-free select over both values.
inline constexpr size_t kLazyIflz = 6;

/// Each opcode's index among the binary primitives (in Op order), or -1 if it is not binary.
inline constexpr std::array<int, kOpCount> kBinaryIndex = [] {
  std::array<int, kOpCount> index{};
  int n = 0;
  for (size_t i = 0; i < index.size(); ++i) index[i] = kArity[i] == 2 ? n++ : -1;
  return index;
}();

/// Index of `op` among the binary primitives, or -1 if it is not binary.
constexpr int binary_index(Op op) {
  return static_cast<size_t>(op) < kBinaryIndex.size() ? kBinaryIndex[static_cast<size_t>(op)] : -1;
}

/// The fused code of binary op number `b` (binary_index) and a variant.
constexpr uint8_t fused(int b, Variant v) { return static_cast<uint8_t>(kFusedBase + 4 * b + v); }

/// eval_rows evaluates rows in blocks of this many: each stack slot holds one block.
inline constexpr size_t kRowBlock = 32;

}  // namespace evo::detail::program_codes
