// evomotion interp (internal): the body of Program::eval_rows for one block of rows, written
// once for two widths. Included by interp/program.cpp (SSE2, two rows an instruction) and
// interp/program_avx.cpp (AVX, four), each defining first:
//   EVO_BLOCK_FN  the Program member it defines
//   EVO_PD        the packed type; EVO_LANES its doubles
//   EVO_LOADU, EVO_STOREU, EVO_SET1  its unaligned load and store and its broadcast
// and, for the AVX one, the 256-bit spellings of the intrinsics and p_* forms the primitive
// table's PACKED column names. Each lane gets exactly the scalar value either way.
//
// The block: the sanitised input columns at COLS (one column of kRowBlock rows per input slot
// used), then every stack slot one block of rows at BASE; MM rows are computed (the block's
// rows rounded up to a multiple of EVO_LANES: the padding rows compute harmless values that
// are never copied out). False for an instruction it cannot run (a lazy iflz's jumps).
// No library template is used here: the AVX translation unit must emit no function the
// SSE2 ones share.
bool Program::EVO_BLOCK_FN(const Instr* code, size_t ncode, const double* cols, double* base, size_t mm) {
  constexpr size_t kBlock = detail::program_codes::kRowBlock;
  size_t t = 0;  // live stack slots
  for (const Instr* ip = code; ip != code + ncode; ++ip) {
    const Instr& ins = *ip;
    double* const top = t > 0 ? base + (t - 1) * kBlock : base;  // the top slot (unused when t == 0)
    const double* const col = cols + static_cast<size_t>(ins.arg) * kBlock;  // only read by input codes
    // The cases of one primitive, by arity, with its PACKED expression of a, b, c: the stack
    // form, and for a binary primitive the four fused forms.
#define EVO_ROWS_1(NAME, PACKED)                                              \
  case static_cast<uint8_t>(Op::NAME):                                        \
    for (size_t r = 0; r < mm; r += EVO_LANES) {                              \
      const EVO_PD a = EVO_LOADU(top + r);                                    \
      EVO_STOREU(top + r, PACKED);                                            \
    }                                                                         \
    break;
#define EVO_ROWS_2(NAME, PACKED)                                              \
  case static_cast<uint8_t>(Op::NAME): {                                      \
    double* const x = top - kBlock;                                           \
    for (size_t r = 0; r < mm; r += EVO_LANES) {                              \
      const EVO_PD a = EVO_LOADU(x + r), b = EVO_LOADU(top + r);              \
      EVO_STOREU(x + r, PACKED);                                              \
    }                                                                         \
    --t;                                                                      \
    break;                                                                    \
  }                                                                           \
  case fused(binary_index(Op::NAME), RC):                                     \
    for (size_t r = 0; r < mm; r += EVO_LANES) {                              \
      const EVO_PD a = EVO_LOADU(top + r), b = EVO_SET1(ins.value);           \
      EVO_STOREU(top + r, PACKED);                                            \
    }                                                                         \
    break;                                                                    \
  case fused(binary_index(Op::NAME), RI):                                     \
    for (size_t r = 0; r < mm; r += EVO_LANES) {                              \
      const EVO_PD a = EVO_LOADU(top + r), b = EVO_LOADU(col + r);            \
      EVO_STOREU(top + r, PACKED);                                            \
    }                                                                         \
    break;                                                                    \
  case fused(binary_index(Op::NAME), LC):                                     \
    for (size_t r = 0; r < mm; r += EVO_LANES) {                              \
      const EVO_PD a = EVO_SET1(ins.value), b = EVO_LOADU(top + r);           \
      EVO_STOREU(top + r, PACKED);                                            \
    }                                                                         \
    break;                                                                    \
  case fused(binary_index(Op::NAME), LI):                                     \
    for (size_t r = 0; r < mm; r += EVO_LANES) {                              \
      const EVO_PD a = EVO_LOADU(col + r), b = EVO_LOADU(top + r);            \
      EVO_STOREU(top + r, PACKED);                                            \
    }                                                                         \
    break;
#define EVO_ROWS_3(NAME, PACKED)                                              \
  case static_cast<uint8_t>(Op::NAME): {                                      \
    double* const x = top - 2 * kBlock;                                       \
    const double* const y = top - kBlock;                                     \
    for (size_t r = 0; r < mm; r += EVO_LANES) {                              \
      const EVO_PD a = EVO_LOADU(x + r), b = EVO_LOADU(y + r), c = EVO_LOADU(top + r); \
      EVO_STOREU(x + r, PACKED);                                              \
    }                                                                         \
    t -= 2;                                                                   \
    break;                                                                    \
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
        for (size_t r = 0; r < mm; ++r) x[r] = col[r];
        ++t;
        break;
      }
      EVO_PRIMITIVES(EVO_ROWS)
      default:
        // Only the jumps of a lazy iflz are left, and those programs take eval() per row
        // (the caller raises the error).
        return false;
    }
#undef EVO_ROWS
#undef EVO_ROWS_1
#undef EVO_ROWS_2
#undef EVO_ROWS_3
  }
  return true;
}
