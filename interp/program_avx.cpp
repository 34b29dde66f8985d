// evomotion interp: Program::eval_rows' block kernel with AVX, four rows an instruction
// (interp/program_block.inc), used where the processor has AVX (Program::avx_rows). This file
// alone is compiled with -mavx (interp/CMakeLists.txt); the kernel uses no library template,
// so no function this translation unit emits is one the others share. Each packed form below
// is the SSE2 one of interp/primitive_forms.hpp at twice the width: the same IEEE operation
// on each lane (the same compare predicates, the same operand order of min and max), so each
// row gets bit for bit the value the SSE2 kernel and eval() give it
// (tests/interp/test_program.cpp compares eval_rows with eval row by row).
#include "interp/interp.hpp"

#if defined(__AVX__)
#include <immintrin.h>

#include <limits>

#include "interp/primitive_forms.hpp"
#include "interp/program_codes.hpp"

namespace evo {
namespace detail {
// Internal linkage (static): nothing here is shared with another translation unit.

static inline __m256d p_clamp(__m256d v) {
  return _mm256_max_pd(_mm256_set1_pd(-kValueLimit), _mm256_min_pd(_mm256_set1_pd(kValueLimit), v));
}
static inline __m256d p_fabs(__m256d x) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x); }
static inline __m256d p_neg(__m256d x) { return _mm256_xor_pd(_mm256_set1_pd(-0.0), x); }
static inline __m256d p_div(__m256d a, __m256d b) {
  const __m256d tiny = _mm256_cmp_pd(p_fabs(b), _mm256_set1_pd(kDivEpsilon), _CMP_LT_OS);
  const __m256d q = p_clamp(_mm256_div_pd(a, b));
  return _mm256_or_pd(_mm256_and_pd(tiny, _mm256_set1_pd(1.0)), _mm256_andnot_pd(tiny, q));
}
static inline __m256d p_gt(__m256d a, __m256d b) { return _mm256_and_pd(_mm256_cmp_pd(a, b, _CMP_GT_OS), _mm256_set1_pd(1.0)); }
static inline __m256d p_lt(__m256d a, __m256d b) { return _mm256_and_pd(_mm256_cmp_pd(a, b, _CMP_LT_OS), _mm256_set1_pd(1.0)); }
static inline __m256d p_iflz(__m256d c, __m256d a, __m256d b) {
  const __m256d neg = _mm256_cmp_pd(c, _mm256_setzero_pd(), _CMP_LT_OS);
  return _mm256_or_pd(_mm256_and_pd(neg, a), _mm256_andnot_pd(neg, b));
}
template <class F>
static inline __m256d p_each_lane(__m256d x, F f) {
  alignas(32) double v[4];
  _mm256_store_pd(v, x);
  for (double& e : v) e = f(e);
  return _mm256_load_pd(v);
}

}  // namespace detail

using namespace detail;
using namespace detail::program_codes;

// The PACKED column's SSE2 intrinsics at 256 bits.
#define _mm_add_pd _mm256_add_pd
#define _mm_sub_pd _mm256_sub_pd
#define _mm_mul_pd _mm256_mul_pd
#define _mm_min_pd _mm256_min_pd
#define _mm_max_pd _mm256_max_pd
#define EVO_BLOCK_FN run_block_avx
#define EVO_PD __m256d
#define EVO_LANES 4
#define EVO_LOADU _mm256_loadu_pd
#define EVO_STOREU _mm256_storeu_pd
#define EVO_SET1 _mm256_set1_pd
#include "interp/program_block.inc"

bool Program::avx_rows() { return __builtin_cpu_supports("avx"); }

}  // namespace evo

#else

namespace evo {

bool Program::run_block_avx(const Instr*, size_t, const double*, double*, size_t) { return false; }
bool Program::avx_rows() { return false; }

}  // namespace evo

#endif
