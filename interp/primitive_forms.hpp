// evomotion interp (internal): the value policy and the building blocks of the primitive
// table's forms (interp/primitive_table.hpp). Included only by interp/'s own sources.
//
// The plain forms (clamp_value, sanitize) define the values. GCC turns their ternaries into
// data-dependent jumps, which mispredict on every other evaluation, so the compiled loop uses
// the fast_* forms: with SSE2 the same functions written with min/max/compare-and-mask
// instructions, each exactly the value of its plain counterpart for every finite argument (and
// for every input, for fast_sanitize). The p_* forms are the packed (two-row) versions of the
// fast ones: the same SSE2 operation, packed instead of scalar, so each lane gets exactly the
// scalar value. tests/interp/test_program.cpp checks the agreement bit for bit.
#pragma once

#include <cmath>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "interp/interp.hpp"

namespace evo::detail {

/// Clamps a value to [-kValueLimit, kValueLimit].
inline double clamp_value(double v) { return v < -kValueLimit ? -kValueLimit : (v > kValueLimit ? kValueLimit : v); }

/// An input or constant as the evaluators see it: non-finite -> 0, then clamped.
inline double sanitize(double x) { return std::isfinite(x) ? clamp_value(x) : 0.0; }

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

/// Packed clamp_value.
inline __m128d p_clamp(__m128d v) { return _mm_max_pd(_mm_set1_pd(-kValueLimit), _mm_min_pd(_mm_set1_pd(kValueLimit), v)); }
/// Packed std::fabs: the sign bit cleared.
inline __m128d p_fabs(__m128d x) { return _mm_andnot_pd(_mm_set1_pd(-0.0), x); }
/// Packed negation: the sign bit flipped, as -x.
inline __m128d p_neg(__m128d x) { return _mm_xor_pd(_mm_set1_pd(-0.0), x); }
/// Packed fast_sanitize.
inline __m128d p_sanitize(__m128d x) {
  const __m128d finite = _mm_cmple_pd(p_fabs(x), _mm_set1_pd(std::numeric_limits<double>::max()));
  return _mm_and_pd(finite, p_clamp(x));
}
/// Packed fast_div.
inline __m128d p_div(__m128d a, __m128d b) {
  const __m128d tiny = _mm_cmplt_pd(p_fabs(b), _mm_set1_pd(kDivEpsilon));
  const __m128d q = p_clamp(_mm_div_pd(a, b));
  return _mm_or_pd(_mm_and_pd(tiny, _mm_set1_pd(1.0)), _mm_andnot_pd(tiny, q));
}
/// Packed fast_gt.
inline __m128d p_gt(__m128d a, __m128d b) { return _mm_and_pd(_mm_cmpgt_pd(a, b), _mm_set1_pd(1.0)); }
/// Packed fast_lt.
inline __m128d p_lt(__m128d a, __m128d b) { return _mm_and_pd(_mm_cmplt_pd(a, b), _mm_set1_pd(1.0)); }
/// Packed fast_iflz.
inline __m128d p_iflz(__m128d c, __m128d a, __m128d b) {
  const __m128d neg = _mm_cmplt_pd(c, _mm_setzero_pd());
  return _mm_or_pd(_mm_and_pd(neg, a), _mm_andnot_pd(neg, b));
}
/// Applies the scalar function `f` to each lane of `x` (for primitives without a packed
/// instruction, such as sin): each lane is exactly f of it.
template <class F>
inline __m128d p_each_lane(__m128d x, F f) {
  return _mm_set_pd(f(_mm_cvtsd_f64(_mm_unpackhi_pd(x, x))), f(_mm_cvtsd_f64(x)));
}
/// The PACKED column's spelling of p_each_lane for a library function such as std::sin.
#define EVO_EACH_LANE(f, x) ::evo::detail::p_each_lane((x), [](double v_) { return f(v_); })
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

}  // namespace evo::detail
