// evomotion interp: evaluation. eval_reference is the plain recursive tree walk
// over apply(); Program is a compiled stack machine that must agree with it
// bit for bit (checked by tests/interp/test_program.cpp).
#include <algorithm>
#include <cmath>

#include "interp/interp.hpp"

namespace evo {

namespace {

/// Clamps to [-kValueLimit, kValueLimit]; the same expression as in operators.cpp.
inline double clamp_value(double v) { return v < -kValueLimit ? -kValueLimit : (v > kValueLimit ? kValueLimit : v); }

/// An input or constant as the evaluators see it: non-finite -> 0, then clamped.
inline double sanitize(double x) { return std::isfinite(x) ? clamp_value(x) : 0.0; }

/// Value of the subtree rooted at node i (recursion bounded by the genome's depth).
double eval_node(const Genome& g, size_t i, const double* inputs) {
  const Node& n = g.nodes[i];
  switch (n.kind) {
    case NodeKind::Const: return sanitize(n.value);
    case NodeKind::Input: return sanitize(inputs[n.slot]);
    case NodeKind::Apply: break;
  }
  const int k = primitive(n.op).arity;
  double args[3];
  size_t end = i;  // one past the last node of the child being located
  for (int j = k - 1; j >= 0; --j) {
    const size_t child = end - 1;
    args[j] = eval_node(g, child, inputs);
    end = child + 1 - g.nodes[child].length;
  }
  return apply(n.op, args);
}

// Instruction codes of the compiled program. Codes below kOpCount are the
// primitives (Op values) working on the stack; the rest are pushes and fused
// "binary op with a terminal operand" instructions, which halve the dispatch
// count: R = the terminal is the right operand, L = the left one; C = constant
// (in Instr::value, already sanitised), I = input slot (in Instr::arg).
constexpr uint8_t kOpCount = static_cast<uint8_t>(Op::Count_);
constexpr uint8_t kPushConst = kOpCount;
constexpr uint8_t kPushInput = kOpCount + 1;
constexpr uint8_t kFusedBase = kOpCount + 2;
/// Binary primitives in fused-code order.
constexpr Op kBinary[] = {Op::Add, Op::Sub, Op::Mul, Op::Div, Op::Gt, Op::Lt, Op::Min, Op::Max};
constexpr int kBinaryCount = 8;
/// Fused variant offsets within a binary op's block of four codes.
enum Variant : uint8_t { RC = 0, RI = 1, LC = 2, LI = 3 };

/// Index of `op` in kBinary, or -1 if it is not binary.
constexpr int binary_index(Op op) {
  for (int i = 0; i < kBinaryCount; ++i)
    if (kBinary[i] == op) return i;
  return -1;
}

/// The fused code of binary op number `b` (index in kBinary) and a variant.
constexpr uint8_t fused(int b, Variant v) { return static_cast<uint8_t>(kFusedBase + 4 * b + v); }

}  // namespace

double eval_reference(const Genome& g, const double* inputs) {
  if (g.nodes.empty()) return 0.0;
  return eval_node(g, g.nodes.size() - 1, inputs);
}

Program::Program(const Genome& g) {
  // One postfix pass. Each pending subtree is a contiguous segment of code_;
  // for a binary node with a terminal child the terminal's push is removed and
  // the op becomes a fused instruction. Evaluation has no side effects, so
  // evaluating the right operand before the left one changes nothing.
  struct Seg {
    size_t start;   // first instruction of the subtree's code
    bool terminal;  // the segment is a single push
  };
  std::vector<Seg> segs;
  segs.reserve(64);
  code_.reserve(g.nodes.size());
  for (const Node& n : g.nodes) {
    Instr ins{0.0, 0, 0};
    switch (n.kind) {
      case NodeKind::Const:
        ins.code = kPushConst;
        ins.value = sanitize(n.value);
        segs.push_back({code_.size(), true});
        code_.push_back(ins);
        continue;
      case NodeKind::Input:
        ins.code = kPushInput;
        ins.arg = n.slot;
        segs.push_back({code_.size(), true});
        code_.push_back(ins);
        continue;
      case NodeKind::Apply: break;
    }
    const int k = primitive(n.op).arity;
    if (segs.size() < static_cast<size_t>(k)) throw UsageError("Program: inconsistent genome (arity underflow)");
    const int b = binary_index(n.op);
    if (b >= 0) {
      const Seg right = segs.back();
      segs.pop_back();
      const Seg left = segs.back();
      segs.pop_back();
      if (right.terminal) {
        // [left..., push T] -> [left..., op_R T]
        Instr t = code_.back();
        t.code = fused(b, t.code == kPushConst ? RC : RI);
        code_.back() = t;
      } else if (left.terminal) {
        // [push T, right...] -> [right..., op_L T]
        Instr t = code_[left.start];
        t.code = fused(b, t.code == kPushConst ? LC : LI);
        code_.erase(code_.begin() + static_cast<std::ptrdiff_t>(left.start));
        code_.push_back(t);
      } else {
        ins.code = static_cast<uint8_t>(n.op);
        code_.push_back(ins);
      }
      segs.push_back({left.start, false});
    } else {
      size_t start = code_.size();
      for (int j = 0; j < k; ++j) {
        start = segs.back().start;
        segs.pop_back();
      }
      ins.code = static_cast<uint8_t>(n.op);
      code_.push_back(ins);
      segs.push_back({start, false});
    }
  }
  if (segs.size() > 1) throw UsageError("Program: genome has more than one root");
  // Stack size: the largest number of live values; the register-cached top
  // means memory holds at most (depth) entries (the bottom one is scratch).
  size_t depth = 0, max_depth = 1;
  for (const Instr& i : code_) {
    if (i.code == kPushConst || i.code == kPushInput) {
      ++depth;
    } else if (i.code < kOpCount) {
      depth -= static_cast<size_t>(primitive(static_cast<Op>(i.code)).arity - 1);
    }
    max_depth = std::max(max_depth, depth);
  }
  stack_.assign(max_depth + 1, 0.0);
}

double Program::eval(const double* in) const {
  const Instr* ip = code_.data();
  const Instr* const end = ip + code_.size();
  double* sp = stack_.data();
  double tos = 0.0;
#define EVO_BINARY(OP, EXPR_A_B)                                                         \
  case static_cast<uint8_t>(Op::OP): {                                                   \
    const double a = *--sp, b = tos;                                                     \
    tos = EXPR_A_B;                                                                      \
    break;                                                                               \
  }                                                                                      \
  case fused(binary_index(Op::OP), RC): {                                                \
    const double a = tos, b = ip->value;                                                 \
    tos = EXPR_A_B;                                                                      \
    break;                                                                               \
  }                                                                                      \
  case fused(binary_index(Op::OP), RI): {                                                \
    const double a = tos, b = sanitize(in[ip->arg]);                                     \
    tos = EXPR_A_B;                                                                      \
    break;                                                                               \
  }                                                                                      \
  case fused(binary_index(Op::OP), LC): {                                                \
    const double a = ip->value, b = tos;                                                 \
    tos = EXPR_A_B;                                                                      \
    break;                                                                               \
  }                                                                                      \
  case fused(binary_index(Op::OP), LI): {                                                \
    const double a = sanitize(in[ip->arg]), b = tos;                                     \
    tos = EXPR_A_B;                                                                      \
    break;                                                                               \
  }
  for (; ip != end; ++ip) {
    switch (ip->code) {
      case kPushConst:
        *sp++ = tos;
        tos = ip->value;
        break;
      case kPushInput:
        *sp++ = tos;
        tos = sanitize(in[ip->arg]);
        break;
      // The expressions below must match apply() in operators.cpp exactly.
      EVO_BINARY(Add, clamp_value(a + b))
      EVO_BINARY(Sub, clamp_value(a - b))
      EVO_BINARY(Mul, clamp_value(a * b))
      EVO_BINARY(Div, std::fabs(b) < kDivEpsilon ? 1.0 : clamp_value(a / b))
      EVO_BINARY(Gt, a > b ? 1.0 : 0.0)
      EVO_BINARY(Lt, a < b ? 1.0 : 0.0)
      EVO_BINARY(Min, b < a ? b : a)
      EVO_BINARY(Max, a < b ? b : a)
      case static_cast<uint8_t>(Op::Abs): tos = std::fabs(tos); break;
      case static_cast<uint8_t>(Op::Neg): tos = -tos; break;
      case static_cast<uint8_t>(Op::Sin): tos = std::sin(tos); break;
      case static_cast<uint8_t>(Op::Cos): tos = std::cos(tos); break;
      case static_cast<uint8_t>(Op::Iflz): {
        const double b = tos, a = *--sp, c = *--sp;
        tos = c < 0.0 ? a : b;
        break;
      }
      default: break;  // unreachable: the compiler emits only the codes above
    }
  }
#undef EVO_BINARY
  return tos;
}

}  // namespace evo
