// evomotion interp: evaluation. eval_reference is the plain recursive tree walk
// over apply(); Program is a compiled stack machine that must agree with it
// bit for bit (checked by tests/interp/test_program.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "interp/interp.hpp"

namespace evo {

namespace {

/// Clamps to [-kValueLimit, kValueLimit]; the same expression as in operators.cpp.
inline double clamp_value(double v) { return v < -kValueLimit ? -kValueLimit : (v > kValueLimit ? kValueLimit : v); }

/// An input or constant as the evaluators see it: non-finite -> 0, then clamped.
inline double sanitize(double x) { return std::isfinite(x) ? clamp_value(x) : 0.0; }

// Branch-free forms of the primitives for the compiled loop. GCC turns the
// plain ternaries above into data-dependent jumps, which mispredict on every
// other evaluation; with SSE2 the same functions are written with min/max/
// compare-and-mask instructions. Each has exactly the value of its plain
// counterpart in apply() for every finite argument (and every input, for
// fast_sanitize); test_program.cpp checks this bit for bit.
#if defined(__SSE2__)
/// SSE2 minsd: a < b ? a : b.
inline double min_sd(double a, double b) { return _mm_cvtsd_f64(_mm_min_sd(_mm_set_sd(a), _mm_set_sd(b))); }
/// SSE2 maxsd: a > b ? a : b.
inline double max_sd(double a, double b) { return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(a), _mm_set_sd(b))); }
/// `cond_mask ? x : 0.0` where cond_mask is an all-ones/all-zeros compare result.
inline double and_sd(__m128d cond_mask, double x) { return _mm_cvtsd_f64(_mm_and_pd(cond_mask, _mm_set_sd(x))); }
/// clamp_value without branches.
inline double fast_clamp(double v) { return max_sd(-kValueLimit, min_sd(kValueLimit, v)); }
/// sanitize without branches: |x| <= DBL_MAX is false exactly for inf and NaN.
inline double fast_sanitize(double x) {
  const __m128d finite = _mm_cmple_sd(_mm_set_sd(std::fabs(x)), _mm_set_sd(std::numeric_limits<double>::max()));
  return and_sd(finite, fast_clamp(x));
}
/// a > b ? 1.0 : 0.0 without branches.
inline double fast_gt(double a, double b) { return and_sd(_mm_cmpgt_sd(_mm_set_sd(a), _mm_set_sd(b)), 1.0); }
/// a < b ? 1.0 : 0.0 without branches.
inline double fast_lt(double a, double b) { return and_sd(_mm_cmplt_sd(_mm_set_sd(a), _mm_set_sd(b)), 1.0); }
/// Protected division without branches: the quotient is computed even for a
/// tiny divisor (inf/NaN are harmless there) and then masked out.
inline double fast_div(double a, double b) {
  const __m128d tiny = _mm_cmplt_sd(_mm_set_sd(std::fabs(b)), _mm_set_sd(kDivEpsilon));
  const __m128d q = _mm_set_sd(fast_clamp(a / b));
  return _mm_cvtsd_f64(_mm_or_pd(_mm_and_pd(tiny, _mm_set_sd(1.0)), _mm_andnot_pd(tiny, q)));
}
/// c < 0 ? a : b without branches.
inline double fast_iflz(double c, double a, double b) {
  const __m128d neg = _mm_cmplt_sd(_mm_set_sd(c), _mm_setzero_pd());
  return _mm_cvtsd_f64(_mm_or_pd(_mm_and_pd(neg, _mm_set_sd(a)), _mm_andnot_pd(neg, _mm_set_sd(b))));
}
/// (min a b): b < a ? b : a, i.e. minsd(b, a).
inline double fast_min(double a, double b) { return min_sd(b, a); }
/// (max a b): a < b ? b : a, i.e. maxsd(b, a).
inline double fast_max(double a, double b) { return max_sd(b, a); }
#else
inline double fast_clamp(double v) { return clamp_value(v); }
inline double fast_sanitize(double x) { return sanitize(x); }
inline double fast_gt(double a, double b) { return a > b ? 1.0 : 0.0; }
inline double fast_lt(double a, double b) { return a < b ? 1.0 : 0.0; }
inline double fast_div(double a, double b) { return std::fabs(b) < kDivEpsilon ? 1.0 : clamp_value(a / b); }
inline double fast_iflz(double c, double a, double b) { return c < 0.0 ? a : b; }
inline double fast_min(double a, double b) { return b < a ? b : a; }
inline double fast_max(double a, double b) { return a < b ? b : a; }
#endif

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

/// Control flow for lazy iflz: pop the condition, skip `arg` instructions if it is not negative.
constexpr uint8_t kJumpIfNotNeg = kFusedBase + 4 * kBinaryCount;
/// Control flow for lazy iflz: skip `arg` instructions.
constexpr uint8_t kJump = kJumpIfNotNeg + 1;
/// An iflz whose two branches together compile to at least this many
/// instructions is evaluated lazily (only the chosen branch runs); smaller
/// ones use the branch-free select over both values.
constexpr size_t kLazyIflz = 6;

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
#define EVO_BLOCK(OP)                                                                               \
  &&OP##_s, &&OP##_rc, &&OP##_ri, &&OP##_lc, &&OP##_li
  // Order: Op values (binary ops jump to their stack handler), the two pushes,
  // then the fused codes of kBinary in order, RC RI LC LI each.
  static const void* const kTable[] = {
      &&Add_s, &&Sub_s, &&Mul_s, &&Div_s, &&Abs_s, &&Iflz_s, &&Gt_s, &&Lt_s, &&Sin_s, &&Cos_s, &&Min_s, &&Max_s,
      &&Neg_s, &&push_const, &&push_input,
      &&Add_rc, &&Add_ri, &&Add_lc, &&Add_li, &&Sub_rc, &&Sub_ri, &&Sub_lc, &&Sub_li,
      &&Mul_rc, &&Mul_ri, &&Mul_lc, &&Mul_li, &&Div_rc, &&Div_ri, &&Div_lc, &&Div_li,
      &&Gt_rc, &&Gt_ri, &&Gt_lc, &&Gt_li, &&Lt_rc, &&Lt_ri, &&Lt_lc, &&Lt_li,
      &&Min_rc, &&Min_ri, &&Min_lc, &&Min_li, &&Max_rc, &&Max_ri, &&Max_lc, &&Max_li,
      &&jump_if_not_neg, &&jump,
  };
  static_assert(sizeof(kTable) / sizeof(kTable[0]) == kJump + 1);
#undef EVO_BLOCK
  goto* kTable[ip->code];
#else
#define EVO_AT(label, code) case code:
#define EVO_NEXT break
  for (; ip != end; ++ip) {
    switch (ip->code) {
#endif
// The stack form and the four fused forms of one binary primitive. The
// expressions must give exactly the values of apply() in operators.cpp.
#define EVO_BINARY(OP, EXPR_A_B)                                      \
  EVO_AT(OP##_s, static_cast<uint8_t>(Op::OP)) {                      \
    const double a = *--sp, b = tos;                                  \
    tos = EXPR_A_B;                                                   \
    EVO_NEXT;                                                         \
  }                                                                   \
  EVO_AT(OP##_rc, fused(binary_index(Op::OP), RC)) {                  \
    const double a = tos, b = ip->value;                              \
    tos = EXPR_A_B;                                                   \
    EVO_NEXT;                                                         \
  }                                                                   \
  EVO_AT(OP##_ri, fused(binary_index(Op::OP), RI)) {                  \
    const double a = tos, b = fast_sanitize(in[ip->arg]);             \
    tos = EXPR_A_B;                                                   \
    EVO_NEXT;                                                         \
  }                                                                   \
  EVO_AT(OP##_lc, fused(binary_index(Op::OP), LC)) {                  \
    const double a = ip->value, b = tos;                              \
    tos = EXPR_A_B;                                                   \
    EVO_NEXT;                                                         \
  }                                                                   \
  EVO_AT(OP##_li, fused(binary_index(Op::OP), LI)) {                  \
    const double a = fast_sanitize(in[ip->arg]), b = tos;             \
    tos = EXPR_A_B;                                                   \
    EVO_NEXT;                                                         \
  }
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
      EVO_BINARY(Add, fast_clamp(a + b))
      EVO_BINARY(Sub, fast_clamp(a - b))
      EVO_BINARY(Mul, fast_clamp(a * b))
      EVO_BINARY(Div, fast_div(a, b))
      EVO_BINARY(Gt, fast_gt(a, b))
      EVO_BINARY(Lt, fast_lt(a, b))
      EVO_BINARY(Min, fast_min(a, b))
      EVO_BINARY(Max, fast_max(a, b))
      EVO_AT(Abs_s, static_cast<uint8_t>(Op::Abs)) {
        tos = std::fabs(tos);
        EVO_NEXT;
      }
      EVO_AT(Neg_s, static_cast<uint8_t>(Op::Neg)) {
        tos = -tos;
        EVO_NEXT;
      }
      EVO_AT(Sin_s, static_cast<uint8_t>(Op::Sin)) {
        tos = std::sin(tos);
        EVO_NEXT;
      }
      EVO_AT(Cos_s, static_cast<uint8_t>(Op::Cos)) {
        tos = std::cos(tos);
        EVO_NEXT;
      }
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
      EVO_AT(Iflz_s, static_cast<uint8_t>(Op::Iflz)) {
        const double b = tos, a = sp[-1], c = sp[-2];
        sp -= 2;
        tos = fast_iflz(c, a, b);
        EVO_NEXT;
      }
#if !defined(__GNUC__)
      default: break;  // unreachable: the compiler emits only the codes above
    }
  }
  return tos;
#endif
#undef EVO_BINARY
#undef EVO_AT
#undef EVO_NEXT
}

#if defined(__SSE2__)
namespace {

// Packed (two-row) forms of the branch-free primitives above: each lane gets exactly the
// value the scalar form gives (the same SSE2 operation, packed instead of scalar).
inline __m128d p_clamp(__m128d v) { return _mm_max_pd(_mm_set1_pd(-kValueLimit), _mm_min_pd(_mm_set1_pd(kValueLimit), v)); }
inline __m128d p_fabs(__m128d x) { return _mm_andnot_pd(_mm_set1_pd(-0.0), x); }
inline __m128d p_sanitize(__m128d x) {
  const __m128d finite = _mm_cmple_pd(p_fabs(x), _mm_set1_pd(std::numeric_limits<double>::max()));
  return _mm_and_pd(finite, p_clamp(x));
}
inline __m128d p_div(__m128d a, __m128d b) {
  const __m128d tiny = _mm_cmplt_pd(p_fabs(b), _mm_set1_pd(kDivEpsilon));
  const __m128d q = p_clamp(_mm_div_pd(a, b));
  return _mm_or_pd(_mm_and_pd(tiny, _mm_set1_pd(1.0)), _mm_andnot_pd(tiny, q));
}
inline __m128d p_gt(__m128d a, __m128d b) { return _mm_and_pd(_mm_cmpgt_pd(a, b), _mm_set1_pd(1.0)); }
inline __m128d p_lt(__m128d a, __m128d b) { return _mm_and_pd(_mm_cmplt_pd(a, b), _mm_set1_pd(1.0)); }
inline __m128d p_iflz(__m128d c, __m128d a, __m128d b) {
  const __m128d neg = _mm_cmplt_pd(c, _mm_setzero_pd());
  return _mm_or_pd(_mm_and_pd(neg, a), _mm_andnot_pd(neg, b));
}
inline __m128d p_add(__m128d a, __m128d b) { return p_clamp(_mm_add_pd(a, b)); }
inline __m128d p_sub(__m128d a, __m128d b) { return p_clamp(_mm_sub_pd(a, b)); }
inline __m128d p_mul(__m128d a, __m128d b) { return p_clamp(_mm_mul_pd(a, b)); }
inline __m128d p_min(__m128d a, __m128d b) { return _mm_min_pd(b, a); }  // fast_min: minsd(b, a)
inline __m128d p_max(__m128d a, __m128d b) { return _mm_max_pd(b, a); }  // fast_max: maxsd(b, a)

}  // namespace
#endif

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
      // The stack form and the four fused forms of one binary primitive (packed form F).
#define EVO_ROWS_BINARY(OP, F)                                                                     \
  case static_cast<uint8_t>(Op::OP): {                                                             \
    double* const x = top - kBlock;                                                                \
    for (size_t r = 0; r < mm; r += 2) _mm_storeu_pd(x + r, F(_mm_loadu_pd(x + r), _mm_loadu_pd(top + r))); \
    --t;                                                                                           \
    break;                                                                                         \
  }                                                                                                \
  case fused(binary_index(Op::OP), RC):                                                            \
    for (size_t r = 0; r < mm; r += 2) _mm_storeu_pd(top + r, F(_mm_loadu_pd(top + r), _mm_set1_pd(ins.value))); \
    break;                                                                                         \
  case fused(binary_index(Op::OP), RI):                                                            \
    for (size_t r = 0; r < mm; r += 2) _mm_storeu_pd(top + r, F(_mm_loadu_pd(top + r), _mm_loadu_pd(col + r))); \
    break;                                                                                         \
  case fused(binary_index(Op::OP), LC):                                                            \
    for (size_t r = 0; r < mm; r += 2) _mm_storeu_pd(top + r, F(_mm_set1_pd(ins.value), _mm_loadu_pd(top + r))); \
    break;                                                                                         \
  case fused(binary_index(Op::OP), LI):                                                            \
    for (size_t r = 0; r < mm; r += 2) _mm_storeu_pd(top + r, F(_mm_loadu_pd(col + r), _mm_loadu_pd(top + r))); \
    break;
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
        EVO_ROWS_BINARY(Add, p_add)
        EVO_ROWS_BINARY(Sub, p_sub)
        EVO_ROWS_BINARY(Mul, p_mul)
        EVO_ROWS_BINARY(Div, p_div)
        EVO_ROWS_BINARY(Gt, p_gt)
        EVO_ROWS_BINARY(Lt, p_lt)
        EVO_ROWS_BINARY(Min, p_min)
        EVO_ROWS_BINARY(Max, p_max)
        case static_cast<uint8_t>(Op::Abs):
          for (size_t r = 0; r < mm; ++r) top[r] = std::fabs(top[r]);
          break;
        case static_cast<uint8_t>(Op::Neg):
          for (size_t r = 0; r < mm; ++r) top[r] = -top[r];
          break;
        case static_cast<uint8_t>(Op::Sin):
          for (size_t r = 0; r < mm; ++r) top[r] = std::sin(top[r]);
          break;
        case static_cast<uint8_t>(Op::Cos):
          for (size_t r = 0; r < mm; ++r) top[r] = std::cos(top[r]);
          break;
        case static_cast<uint8_t>(Op::Iflz): {
          double* const c = top - 2 * kBlock;
          const double* const a = top - kBlock;
          for (size_t r = 0; r < mm; r += 2)
            _mm_storeu_pd(c + r, p_iflz(_mm_loadu_pd(c + r), _mm_loadu_pd(a + r), _mm_loadu_pd(top + r)));
          t -= 2;
          break;
        }
        default:
          // Only the jumps of a lazy iflz are left, and those programs take eval() above.
          throw UsageError("Program::eval_rows: unexpected instruction");
      }
#undef EVO_ROWS_BINARY
    }
    std::copy(base, base + m, out + first);
  }
#endif
}

}  // namespace evo
