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
#include "interp/program_codes.hpp"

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

using namespace detail::program_codes;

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
    slots_ = 0;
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
  // In the same pass, the input slots the code reads (eval_rows packs one column for each).
  size_t depth = 0, max_depth = 1, slots = 0;
  for (const Instr& i : code_) {
    const bool reads = i.code == kPushInput || (i.code >= kFusedBase && i.code < kJumpIfNotNeg &&
                                                ((i.code - kFusedBase) % 4 == RI || (i.code - kFusedBase) % 4 == LI));
    if (reads) slots = std::max<size_t>(slots, i.arg + 1);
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
  slots_ = slots;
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

#if defined(__SSE2__)
#define EVO_BLOCK_FN run_block_sse2
#define EVO_PD __m128d
#define EVO_LANES 2
#define EVO_LOADU _mm_loadu_pd
#define EVO_STOREU _mm_storeu_pd
#define EVO_SET1 _mm_set1_pd
#include "interp/program_block.inc"
#undef EVO_BLOCK_FN
#undef EVO_PD
#undef EVO_LANES
#undef EVO_LOADU
#undef EVO_STOREU
#undef EVO_SET1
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
  // per slot used, its padding rows zeros), then every stack slot holds one
  // block of rows. Each instruction is applied to the whole block, two rows at a time with
  // the packed SSE2 forms of eval()'s expressions, or four with their AVX forms where the
  // processor has AVX (interp/program_avx.cpp): the same operations on each row either way.
  constexpr size_t kBlock = kRowBlock;
  static const bool avx = avx_rows();
  const size_t lanes = avx ? 4 : 2;
  const size_t slots = slots_;
  rows_.resize((slots + stack_.size() + 1) * kBlock);
  double* const cols = rows_.data();
  double* const base = cols + slots * kBlock;
  for (size_t first = 0; first < n; first += kBlock) {
    const size_t m = std::min(kBlock, n - first);
    const double* const rows = in + first * stride;
    const size_t mm = (m + lanes - 1) / lanes * lanes;  // rows computed: m rounded up to the lanes
    for (size_t k = 0; k < slots; ++k) {
      double* const col = cols + k * kBlock;
      for (size_t r = 0; r < m; ++r) col[r] = fast_sanitize(rows[r * stride + k]);
      for (size_t r = m; r < mm; ++r) col[r] = 0.0;  // the padding rows read zeros
    }
    const bool ran = avx ? run_block_avx(code_.data(), code_.size(), cols, base, mm)
                         : run_block_sse2(code_.data(), code_.size(), cols, base, mm);
    if (!ran) throw UsageError("Program::eval_rows: unexpected instruction");
    std::copy(base, base + m, out + first);
  }
#endif
}

}  // namespace evo
