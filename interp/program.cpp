// evomotion interp: evaluation. eval_reference is the plain recursive tree walk
// over apply(); Program is a compiled stack machine that must agree with it
// bit for bit (checked by tests/interp/test_program.cpp). Both take every primitive's
// forms from the primitive table (interp/primitive_table.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "interp/interp.hpp"
#include "interp/primitive_forms.hpp"

namespace evo {

namespace {

using namespace detail;  // the value policy and the forms' building blocks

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
/// Number of binary primitives (each has four fused codes).
constexpr int kBinaryCount = [] {
  int n = 0;
  for (int k : kArity) n += k == 2;
  return n;
}();
/// Fused variant offsets within a binary op's block of four codes.
enum Variant : uint8_t { RC = 0, RI = 1, LC = 2, LI = 3 };

/// Control flow for lazy iflz: pop the condition, skip `arg` instructions if it is not negative.
constexpr uint8_t kJumpIfNotNeg = kFusedBase + 4 * kBinaryCount;
/// Control flow for lazy iflz: skip `arg` instructions.
constexpr uint8_t kJump = kJumpIfNotNeg + 1;
/// An iflz whose two branches together compile to at least this many
/// instructions is evaluated lazily (only the chosen branch runs); smaller
/// ones use the branch-free select over both values.
constexpr size_t kLazyIflz = 6;

/// Each opcode's index among the binary primitives (in Op order), or -1 if it is not binary.
constexpr std::array<int, kOpCount> kBinaryIndex = [] {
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

}  // namespace

double eval_reference(const Genome& g, const double* inputs) {
  if (g.nodes.empty()) return 0.0;
  return eval_node(g, g.nodes.size() - 1, inputs);
}

void Program::compile(const Genome& g) {
  try {
    compile_into(g);
  } catch (...) {
    code_.clear();
    stack_.clear();
    jumps_ = false;
    throw;
  }
}

void Program::compile_into(const Genome& g) {
  // One postfix pass. Each pending subtree is a contiguous segment of code_;
  // for a binary node with a terminal child the terminal's push is removed and
  // the op becomes a fused instruction. Evaluation has no side effects, so
  // evaluating the right operand before the left one changes nothing.
  code_.clear();
  jumps_ = false;
  std::vector<Seg>& segs = segs_;
  segs.clear();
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
    const int k = n.arity();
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
    } else if (n.op == Op::Iflz) {
      const Seg b_seg = segs.back();
      segs.pop_back();
      const Seg a_seg = segs.back();
      segs.pop_back();
      const Seg c_seg = segs.back();
      segs.pop_back();
      const size_t a_len = b_seg.start - a_seg.start, b_len = code_.size() - b_seg.start;
      if (a_len + b_len >= kLazyIflz) {
        jumps_ = true;
        // [c][a][b] -> [c][jnn a_len+1][a][jmp b_len][b]: jumps are relative,
        // so they stay valid when this segment is moved later.
        Instr jnn{0.0, static_cast<uint32_t>(a_len + 1), kJumpIfNotNeg};
        Instr jmp{0.0, static_cast<uint32_t>(b_len), kJump};
        code_.insert(code_.begin() + static_cast<std::ptrdiff_t>(b_seg.start), jmp);
        code_.insert(code_.begin() + static_cast<std::ptrdiff_t>(a_seg.start), jnn);
      } else {
        ins.code = static_cast<uint8_t>(n.op);
        code_.push_back(ins);
      }
      segs.push_back({c_seg.start, false});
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
    } else if (i.code == kJumpIfNotNeg || i.code == kJump) {
      // jnn pops the condition; at jmp the then-branch's value is dropped
      // from the count, since the else-branch (scanned next) runs instead.
      --depth;
    } else if (i.code < kOpCount) {
      depth -= static_cast<size_t>(arity_of(static_cast<Op>(i.code)) - 1);  // valid: compiled from checked nodes
    }
    max_depth = std::max(max_depth, depth);
  }
  stack_.assign(max_depth + 1, 0.0);
}

double Program::eval(const double* in) const {
  const Instr* ip = code_.data();
  const Instr* const end = ip + code_.size();
  if (ip == end) return 0.0;
  double* sp = stack_.data();
  double tos = 0.0;
  // Dispatch: with GCC/Clang, threaded code (computed goto) so every handler
  // has its own indirect jump and the branch predictor sees per-op history;
  // otherwise a plain switch. EVO_AT names a handler, EVO_NEXT moves on.
#if defined(__GNUC__)
#define EVO_AT(label, code) label:
#define EVO_NEXT                   \
  if (++ip == end) return tos;     \
  goto* kTable[ip->code]
  // Order: the Op values' stack handlers, the two pushes, then the fused codes of the binary
  // primitives in Op order, RC RI LC LI each, then the jumps.
#define EVO_STACK_LABEL(NAME, TEXT, ARITY, REF, FAST, PACKED, NONNEG, RULE, CFORM, SCHEME) &&NAME##_s,
#define EVO_FUSED_LABELS_1(NAME)
#define EVO_FUSED_LABELS_2(NAME) &&NAME##_rc, &&NAME##_ri, &&NAME##_lc, &&NAME##_li,
#define EVO_FUSED_LABELS_3(NAME)
#define EVO_FUSED_LABELS(NAME, TEXT, ARITY, REF, FAST, PACKED, NONNEG, RULE, CFORM, SCHEME) EVO_FUSED_LABELS_##ARITY(NAME)
  static const void* const kTable[] = {
      EVO_PRIMITIVES(EVO_STACK_LABEL)
      &&push_const, &&push_input,
      EVO_PRIMITIVES(EVO_FUSED_LABELS)
      &&jump_if_not_neg, &&jump,
  };
  static_assert(sizeof(kTable) / sizeof(kTable[0]) == kJump + 1);
#undef EVO_STACK_LABEL
#undef EVO_FUSED_LABELS_1
#undef EVO_FUSED_LABELS_2
#undef EVO_FUSED_LABELS_3
#undef EVO_FUSED_LABELS
  goto* kTable[ip->code];
#else
#define EVO_AT(label, code) case code:
#define EVO_NEXT break
  for (; ip != end; ++ip) {
    switch (ip->code) {
#endif
// The handlers of one primitive, by arity, with its FAST expression of a, b, c: the stack
// form, and for a binary primitive the four fused forms.
#define EVO_HANDLERS_1(NAME, FAST)                                    \
  EVO_AT(NAME##_s, static_cast<uint8_t>(Op::NAME)) {                  \
    const double a = tos;                                             \
    tos = FAST;                                                       \
    EVO_NEXT;                                                         \
  }
#define EVO_HANDLERS_2(NAME, FAST)                                    \
  EVO_AT(NAME##_s, static_cast<uint8_t>(Op::NAME)) {                  \
    const double a = *--sp, b = tos;                                  \
    tos = FAST;                                                       \
    EVO_NEXT;                                                         \
  }                                                                   \
  EVO_AT(NAME##_rc, fused(binary_index(Op::NAME), RC)) {              \
    const double a = tos, b = ip->value;                              \
    tos = FAST;                                                       \
    EVO_NEXT;                                                         \
  }                                                                   \
  EVO_AT(NAME##_ri, fused(binary_index(Op::NAME), RI)) {              \
    const double a = tos, b = fast_sanitize(in[ip->arg]);             \
    tos = FAST;                                                       \
    EVO_NEXT;                                                         \
  }                                                                   \
  EVO_AT(NAME##_lc, fused(binary_index(Op::NAME), LC)) {              \
    const double a = ip->value, b = tos;                              \
    tos = FAST;                                                       \
    EVO_NEXT;                                                         \
  }                                                                   \
  EVO_AT(NAME##_li, fused(binary_index(Op::NAME), LI)) {              \
    const double a = fast_sanitize(in[ip->arg]), b = tos;             \
    tos = FAST;                                                       \
    EVO_NEXT;                                                         \
  }
#define EVO_HANDLERS_3(NAME, FAST)                                    \
  EVO_AT(NAME##_s, static_cast<uint8_t>(Op::NAME)) {                  \
    const double a = sp[-2], b = sp[-1], c = tos;                     \
    sp -= 2;                                                          \
    tos = FAST;                                                       \
    EVO_NEXT;                                                         \
  }
#define EVO_HANDLERS(NAME, TEXT, ARITY, REF, FAST, PACKED, NONNEG, RULE, CFORM, SCHEME) EVO_HANDLERS_##ARITY(NAME, FAST)
      EVO_AT(push_const, kPushConst) {
        *sp++ = tos;
        tos = ip->value;
        EVO_NEXT;
      }
      EVO_AT(push_input, kPushInput) {
        *sp++ = tos;
        tos = fast_sanitize(in[ip->arg]);
        EVO_NEXT;
      }
      EVO_PRIMITIVES(EVO_HANDLERS)
      EVO_AT(jump_if_not_neg, kJumpIfNotNeg) {
        const double c = tos;
        tos = *--sp;
        if (!(c < 0.0)) ip += ip->arg;
        EVO_NEXT;
      }
      EVO_AT(jump, kJump) {
        ip += ip->arg;
        EVO_NEXT;
      }
#if !defined(__GNUC__)
      default: break;  // unreachable: the compiler emits only the codes above
    }
  }
  return tos;
#endif
#undef EVO_HANDLERS
#undef EVO_HANDLERS_1
#undef EVO_HANDLERS_2
#undef EVO_HANDLERS_3
#undef EVO_AT
#undef EVO_NEXT
}

void Program::eval_rows(const double* in, size_t stride, size_t n, double* out) const {
  if (code_.empty()) {
    std::fill(out, out + n, 0.0);
    return;
  }
#if defined(__SSE2__)
  if (jumps_) {
#endif
    for (size_t r = 0; r < n; ++r) out[r] = eval(in + r * stride);
    return;
#if defined(__SSE2__)
  }
  // Rows go in blocks of kBlock: first the sanitised input columns of the block (one column
  // per slot used, padded with zeros to the block size), then every stack slot holds one
  // block of rows, `t` counting the live slots. Each instruction is applied to the whole
  // block two rows at a time with the packed forms of eval()'s expressions; the padding rows
  // compute harmless finite values that are never copied out.
  constexpr size_t kBlock = 32;
  size_t slots = 0;
  for (const Instr& ins : code_) {
    const bool reads = ins.code == kPushInput || (ins.code >= kFusedBase && ins.code < kJumpIfNotNeg &&
                                                  ((ins.code - kFusedBase) % 4 == RI || (ins.code - kFusedBase) % 4 == LI));
    if (reads) slots = std::max<size_t>(slots, ins.arg + 1);
  }
  rows_.resize((slots + stack_.size() + 1) * kBlock);
  double* const cols = rows_.data();
  double* const base = cols + slots * kBlock;
  for (size_t first = 0; first < n; first += kBlock) {
    const size_t m = std::min(kBlock, n - first);
    const double* const rows = in + first * stride;
    for (size_t k = 0; k < slots; ++k) {
      double* const col = cols + k * kBlock;
      for (size_t r = 0; r < m; ++r) col[r] = fast_sanitize(rows[r * stride + k]);
      std::fill(col + m, col + kBlock, 0.0);
    }
    const size_t mm = (m + 1) & ~size_t{1};  // rows computed: m rounded up to a pair
    size_t t = 0;
    for (const Instr& ins : code_) {
      double* const top = t > 0 ? base + (t - 1) * kBlock : base;  // the top slot (unused when t == 0)
      const double* const col = cols + static_cast<size_t>(ins.arg) * kBlock;  // only read by input codes
      // The cases of one primitive, by arity, with its PACKED expression of a, b, c: the stack
      // form, and for a binary primitive the four fused forms.
#define EVO_ROWS_1(NAME, PACKED)                                                                   \
  case static_cast<uint8_t>(Op::NAME):                                                             \
    for (size_t r = 0; r < mm; r += 2) {                                                           \
      const __m128d a = _mm_loadu_pd(top + r);                                                     \
      _mm_storeu_pd(top + r, PACKED);                                                              \
    }                                                                                              \
    break;
#define EVO_ROWS_2(NAME, PACKED)                                                                   \
  case static_cast<uint8_t>(Op::NAME): {                                                           \
    double* const x = top - kBlock;                                                                \
    for (size_t r = 0; r < mm; r += 2) {                                                           \
      const __m128d a = _mm_loadu_pd(x + r), b = _mm_loadu_pd(top + r);                            \
      _mm_storeu_pd(x + r, PACKED);                                                                \
    }                                                                                              \
    --t;                                                                                           \
    break;                                                                                         \
  }                                                                                                \
  case fused(binary_index(Op::NAME), RC):                                                          \
    for (size_t r = 0; r < mm; r += 2) {                                                           \
      const __m128d a = _mm_loadu_pd(top + r), b = _mm_set1_pd(ins.value);                         \
      _mm_storeu_pd(top + r, PACKED);                                                              \
    }                                                                                              \
    break;                                                                                         \
  case fused(binary_index(Op::NAME), RI):                                                          \
    for (size_t r = 0; r < mm; r += 2) {                                                           \
      const __m128d a = _mm_loadu_pd(top + r), b = _mm_loadu_pd(col + r);                          \
      _mm_storeu_pd(top + r, PACKED);                                                              \
    }                                                                                              \
    break;                                                                                         \
  case fused(binary_index(Op::NAME), LC):                                                          \
    for (size_t r = 0; r < mm; r += 2) {                                                           \
      const __m128d a = _mm_set1_pd(ins.value), b = _mm_loadu_pd(top + r);                         \
      _mm_storeu_pd(top + r, PACKED);                                                              \
    }                                                                                              \
    break;                                                                                         \
  case fused(binary_index(Op::NAME), LI):                                                          \
    for (size_t r = 0; r < mm; r += 2) {                                                           \
      const __m128d a = _mm_loadu_pd(col + r), b = _mm_loadu_pd(top + r);                          \
      _mm_storeu_pd(top + r, PACKED);                                                              \
    }                                                                                              \
    break;
#define EVO_ROWS_3(NAME, PACKED)                                                                   \
  case static_cast<uint8_t>(Op::NAME): {                                                           \
    double* const x = top - 2 * kBlock;                                                            \
    const double* const y = top - kBlock;                                                          \
    for (size_t r = 0; r < mm; r += 2) {                                                           \
      const __m128d a = _mm_loadu_pd(x + r), b = _mm_loadu_pd(y + r), c = _mm_loadu_pd(top + r);   \
      _mm_storeu_pd(x + r, PACKED);                                                                \
    }                                                                                              \
    t -= 2;                                                                                        \
    break;                                                                                         \
  }
#define EVO_ROWS(NAME, TEXT, ARITY, REF, FAST, PACKED, NONNEG, RULE, CFORM, SCHEME) EVO_ROWS_##ARITY(NAME, PACKED)
      switch (ins.code) {
        case kPushConst: {
          double* const x = base + t * kBlock;
          for (size_t r = 0; r < mm; ++r) x[r] = ins.value;
          ++t;
          break;
        }
        case kPushInput: {
          double* const x = base + t * kBlock;
          std::copy(col, col + mm, x);
          ++t;
          break;
        }
        EVO_PRIMITIVES(EVO_ROWS)
        default:
          // Only the jumps of a lazy iflz are left, and those programs take eval() above.
          throw UsageError("Program::eval_rows: unexpected instruction");
      }
#undef EVO_ROWS
#undef EVO_ROWS_1
#undef EVO_ROWS_2
#undef EVO_ROWS_3
    }
    std::copy(base, base + m, out + first);
  }
#endif
}

}  // namespace evo
