// evomotion interp: the primitive table, the one place a primitive is defined.
//
// Each row of EVO_PRIMITIVES is one primitive, and every other description of it is generated
// from the row: the Op enumerator, the registry entry (name, arity), arity_of(), apply()'s
// case, the compiled Program's handlers and dispatch-table labels (the stack form, and for a
// binary primitive the four fused forms), eval_rows' cases, and the simplifier's sign rule and
// rewrite dispatch. Every site expands the row with all ten columns, so a row that lacks a
// column does not compile ("macro X requires 10 arguments, but only 9 given"), nor does one
// that names a form that does not exist. The registry carries the C and Scheme forms to
// (evomotion codegen) (%primitive-forms), so a controller translated to C or to a Scheme
// procedure follows the same row.
//
// Columns:
//   NAME    the enumerator, Op::NAME. A new primitive goes at the end: opcodes are hashed
//           (hash(Genome)) and carried by the wire format, so existing ones never move.
//   TEXT    its name as read and printed, in .gp files and in Scheme (operator-set).
//   ARITY   1, 2 or 3, as a literal (it selects the handler shapes).
//   REF     the definition: a plain expression of the arguments a, b, c (finite doubles,
//           already within +-kValueLimit) whose value is finite and within the limit. apply()
//           and through it eval_reference() and the simplifier's folding use it.
//   FAST    the scalar form of Program::eval, bit for bit REF on every such argument, without
//           data-dependent branches where REF has them (interp/primitive_forms.hpp's fast_*).
//   PACKED  the two-row form of Program::eval_rows: the same expression on __m128d a, b, c,
//           each lane bit for bit REF (primitive_forms.hpp's p_*; EVO_EACH_LANE(f, a) applies
//           a scalar function to each lane).
//   NONNEG  the simplifier's sign rule: true only if the result is never negative, given n0, n1,
//           n2 (argument i is never negative) and same(i, j) (arguments i and j are the same
//           subtree). `false` is always safe.
//   RULE    the simplifier's rewrite (interp/simplify.cpp): a function of the pass, the
//           position of the node's first argument and the argument items, returning true when
//           it replaced the node; no_rewrite when there is none. Every rewrite keeps the value
//           exactly (docs/interp.md, "Simplifier").
//   C       the C99 form (evomotion codegen's controller->c): REF as C text, A, B and C standing
//           for the argument expressions and P for the generated file's prefix, whose helpers
//           P_clamp, P_div, P_min and P_max codegen writes (they are REF's clamp_value, the
//           protected quotient, min and max). Bit for bit REF under IEEE doubles.
//   SCHEME  the Scheme form (controller->procedure): REF as a Scheme expression of a, b and c
//           made of numbers, (if T X Y) and calls of procedures (evomotion codegen) sees (the
//           standard ones and its clamp; div-epsilon is a variable). Bit for bit REF.
//
// docs/ARCHITECTURE.md ("interp") says how to add a primitive.
#pragma once

// clang-format off
#define EVO_PRIMITIVES(X)                                                                                  \
  /*  NAME  TEXT    ARITY  REF                                                 FAST                PACKED                       NONNEG                     RULE             C                     SCHEME */ \
  X(Add,  "+",    2, clamp_value(a + b),                                 fast_clamp(a + b),  p_clamp(_mm_add_pd(a, b)),   n0 && n1,                  rewrite_add,     "P_clamp(A + B)",     "(clamp (+ a b))") \
  X(Sub,  "-",    2, clamp_value(a - b),                                 fast_clamp(a - b),  p_clamp(_mm_sub_pd(a, b)),   false,                     rewrite_sub,     "P_clamp(A - B)",     "(clamp (- a b))") \
  X(Mul,  "*",    2, clamp_value(a * b),                                 fast_clamp(a * b),  p_clamp(_mm_mul_pd(a, b)),   (n0 && n1) || same(0, 1),  rewrite_mul,     "P_clamp(A * B)",     "(clamp (* a b))") \
  X(Div,  "/",    2, std::fabs(b) < kDivEpsilon ? 1.0 : clamp_value(a / b), fast_div(a, b),  p_div(a, b),                 n0 && n1,                  rewrite_div,     "P_div(A, B)",        "(if (< (abs b) div-epsilon) 1.0 (clamp (/ a b)))") \
  X(Abs,  "abs",  1, std::fabs(a),                                       std::fabs(a),       p_fabs(a),                   true,                      rewrite_abs,     "fabs(A)",            "(abs a)") \
  X(Iflz, "iflz", 3, a < 0.0 ? b : c,                                    fast_iflz(a, b, c), p_iflz(a, b, c),             n1 && n2,                  rewrite_iflz,    "A < 0.0 ? B : C",    "(if (< a 0.0) b c)") \
  X(Gt,   ">",    2, a > b ? 1.0 : 0.0,                                  fast_gt(a, b),      p_gt(a, b),                  true,                      rewrite_compare, "A > B ? 1.0 : 0.0",  "(if (> a b) 1.0 0.0)") \
  X(Lt,   "<",    2, a < b ? 1.0 : 0.0,                                  fast_lt(a, b),      p_lt(a, b),                  true,                      rewrite_compare, "A < B ? 1.0 : 0.0",  "(if (< a b) 1.0 0.0)") \
  X(Sin,  "sin",  1, std::sin(a),                                        std::sin(a),        EVO_EACH_LANE(std::sin, a),  false,                     no_rewrite,      "sin(A)",             "(sin a)") \
  X(Cos,  "cos",  1, std::cos(a),                                        std::cos(a),        EVO_EACH_LANE(std::cos, a),  false,                     no_rewrite,      "cos(A)",             "(cos a)") \
  X(Min,  "min",  2, b < a ? b : a,                                      fast_min(a, b),     _mm_min_pd(b, a),            n0 && n1,                  rewrite_min_max, "P_min(A, B)",        "(if (< b a) b a)") \
  X(Max,  "max",  2, a < b ? b : a,                                      fast_max(a, b),     _mm_max_pd(b, a),            n0 || n1,                  rewrite_min_max, "P_max(A, B)",        "(if (< a b) b a)") \
  X(Neg,  "neg",  1, -a,                                                 -a,                 p_neg(a),                    false,                     rewrite_neg,     "-A",                 "(- a)") \
  X(Tanh, "tanh", 1, std::tanh(a),                                       std::tanh(a),       EVO_EACH_LANE(std::tanh, a), n0,                        no_rewrite,      "tanh(A)",            "(tanh a)")
// clang-format on
