// evomotion interp: the simplifier (constant folding and exact identities).
//
// One postfix pass with an explicit stack: no recursion. Every rewrite keeps
// the value exactly (up to the sign of a zero, which no primitive can turn
// into an unequal value: iflz, <, >, min, max and / treat -0 and +0 alike),
// given that all values are finite and already clamped:
//   folding       a constant subtree becomes apply(...) of its constants
//   (+ x 0) (+ 0 x) (- x 0) (* x 1) (* 1 x) (/ x 1)  -> x      (exact in IEEE)
//   (* x 0) (* 0 x)                                  -> 0      (x finite)
//   (- x x) -> 0   (/ x x) -> 1   (> x x) (< x x) -> 0         (same subtree)
//   (/ x c) with |c| < kDivEpsilon                   -> 1      (protected)
//   (min x x) (max x x) (iflz c x x)                 -> x
//   (iflz c a b) with c constant                     -> a if c < 0 else b
//   (iflz c a b) with c never negative               -> b      (abs, >, <, ...)
//   (abs x) with x never negative                    -> x      (abs abs, abs >)
//   (abs (neg x)) -> (abs x)   (neg (neg x)) -> x
// Rewrites that would be exact only without clamping, such as
// (* (* x 1e6) 1e-6), are deliberately not made.
// Each primitive's rewrite and sign rule are columns of the primitive table
// (interp/primitive_table.hpp); this file holds the pass and the rewrite functions.
#include <cmath>

#include "interp/interp.hpp"
#include "interp/primitive_forms.hpp"

namespace evo {

namespace {

/// A simplified subtree on the pass's stack: its segment of the output.
struct Item {
  size_t start = 0;          ///< first output node of the subtree
  size_t end = 0;            ///< one past its last output node
  bool constant = false;     ///< the subtree is a single constant
  double value = 0.0;        ///< constant: its (sanitised) value
  bool never_negative = false;  ///< the value is never < 0 on any input
};

/// True if the item is the constant `v` (so 0 matches -0).
bool is_const(const Item& it, double v) { return it.constant && it.value == v; }

/// The state of one bottom-up pass: the simplified output so far and the stack of its
/// pending subtrees. A node's result replaces its arguments' items; `first` is the start of
/// its first argument's segment.
struct Pass {
  std::vector<Node> out;
  std::vector<Item> st;

  /// True if the two segments of `out` hold the same subtree.
  bool same(const Item& a, const Item& b) const {
    if (a.end - a.start != b.end - b.start) return false;
    for (size_t i = 0; i < a.end - a.start; ++i)
      if (out[a.start + i] != out[b.start + i]) return false;
    return true;
  }
  /// A terminal, copied.
  void push_terminal(const Node& n) {
    Item it;
    it.start = out.size();
    it.end = it.start + 1;
    if (n.kind == NodeKind::Const) {
      it.constant = true;
      it.value = detail::sanitize(n.value);
      it.never_negative = !(it.value < 0.0);
    }
    out.push_back(n);
    st.push_back(it);
  }
  /// The node becomes the constant `v`.
  void push_const(size_t first, double v) {
    out.resize(first);
    Node n;
    n.kind = NodeKind::Const;
    n.value = v;
    out.push_back(n);
    st.push_back({first, first + 1, true, v, !(v < 0.0)});
  }
  /// The node becomes its argument `c` (moved down to `first`).
  void keep(size_t first, Item c) {
    const size_t len = c.end - c.start;
    if (c.start != first)
      for (size_t i = 0; i < len; ++i) out[first + i] = out[c.start + i];
    out.resize(first + len);
    c.start = first;
    c.end = first + len;
    st.push_back(c);
  }
  /// The node stays, over its (simplified) arguments `c`, with the primitive's sign rule.
  void push_apply(const Node& n, size_t first, const Item* c);
};

// The RULE column's functions: each gets the pass, the start of the node's first argument and
// its argument items, and returns true when it has replaced the node (pushed its result).
// Returning false leaves the node in place (a rule may first simplify its arguments' output).

bool no_rewrite(Pass&, size_t, Item*) { return false; }

/// (+ x 0) (+ 0 x) -> x
bool rewrite_add(Pass& p, size_t first, Item* c) {
  if (is_const(c[1], 0.0)) {
    p.keep(first, c[0]);
    return true;
  }
  if (is_const(c[0], 0.0)) {
    p.keep(first, c[1]);
    return true;
  }
  return false;
}

/// (- x 0) -> x, (- x x) -> 0
bool rewrite_sub(Pass& p, size_t first, Item* c) {
  if (is_const(c[1], 0.0)) {
    p.keep(first, c[0]);
    return true;
  }
  if (p.same(c[0], c[1])) {
    p.push_const(first, 0.0);
    return true;
  }
  return false;
}

/// (* x 1) (* 1 x) -> x, (* x 0) (* 0 x) -> 0
bool rewrite_mul(Pass& p, size_t first, Item* c) {
  if (is_const(c[1], 1.0)) {
    p.keep(first, c[0]);
    return true;
  }
  if (is_const(c[0], 1.0)) {
    p.keep(first, c[1]);
    return true;
  }
  if (is_const(c[0], 0.0) || is_const(c[1], 0.0)) {
    p.push_const(first, 0.0);
    return true;
  }
  return false;
}

/// (/ x c) with |c| < kDivEpsilon -> 1, (/ x 1) -> x, (/ x x) -> 1
bool rewrite_div(Pass& p, size_t first, Item* c) {
  if (c[1].constant && std::fabs(c[1].value) < kDivEpsilon) {
    p.push_const(first, 1.0);
    return true;
  }
  if (is_const(c[1], 1.0)) {
    p.keep(first, c[0]);
    return true;
  }
  if (p.same(c[0], c[1])) {
    p.push_const(first, 1.0);
    return true;
  }
  return false;
}

/// (> x x) (< x x) -> 0
bool rewrite_compare(Pass& p, size_t first, Item* c) {
  if (p.same(c[0], c[1])) {
    p.push_const(first, 0.0);
    return true;
  }
  return false;
}

/// (min x x) (max x x) -> x
bool rewrite_min_max(Pass& p, size_t first, Item* c) {
  if (p.same(c[0], c[1])) {
    p.keep(first, c[0]);
    return true;
  }
  return false;
}

/// (iflz c a b) -> a or b for a constant or never negative c; (iflz c x x) -> x
bool rewrite_iflz(Pass& p, size_t first, Item* c) {
  if (c[0].constant) {
    p.keep(first, c[0].value < 0.0 ? c[1] : c[2]);
    return true;
  }
  if (c[0].never_negative) {
    p.keep(first, c[2]);
    return true;
  }
  if (p.same(c[1], c[2])) {
    p.keep(first, c[1]);
    return true;
  }
  return false;
}

/// True if the subtree `c` is an application of `op`.
bool applies(const Pass& p, const Item& c, Op op) {
  const Node& top = p.out[c.end - 1];
  return top.kind == NodeKind::Apply && top.op == op;
}

/// (abs x) -> x for a never negative x; (abs (neg x)) -> (abs x)
bool rewrite_abs(Pass& p, size_t first, Item* c) {
  if (c[0].never_negative) {
    p.keep(first, c[0]);
    return true;
  }
  if (applies(p, c[0], Op::Neg)) {
    // Drop the neg, which is the argument's last node; the abs stays.
    p.out.pop_back();
    c[0].end -= 1;
  }
  return false;
}

/// (neg (neg x)) -> x
bool rewrite_neg(Pass& p, size_t first, Item* c) {
  if (!applies(p, c[0], Op::Neg)) return false;
  // x is the inner neg's argument, ending just before it.
  p.out.pop_back();
  Item x;
  x.start = first;
  x.end = p.out.size();
  x.constant = false;
  x.never_negative = false;  // not tracked through two negations
  p.st.push_back(x);
  return true;
}

/// The RULE of `op` applied to the node whose arguments are `c`.
bool rewrite(Op op, Pass& p, size_t first, Item* c) {
  switch (op) {
#define EVO_RULE_CASE(NAME, TEXT, ARITY, REF, FAST, PACKED, NONNEG, RULE, CFORM, SCHEME) \
  case Op::NAME: return RULE(p, first, c);
    EVO_PRIMITIVES(EVO_RULE_CASE)
#undef EVO_RULE_CASE
    case Op::Count_: break;
  }
  return false;
}

/// The NONNEG rule of `op`: its result is never negative, given its arguments `c`.
bool never_negative(Op op, const Pass& p, const Item* c) {
  const bool n0 = c[0].never_negative, n1 = c[1].never_negative, n2 = c[2].never_negative;
  const auto same = [&](int i, int j) { return p.same(c[i], c[j]); };
  switch (op) {
#define EVO_SIGN_CASE(NAME, TEXT, ARITY, REF, FAST, PACKED, NONNEG, RULE, CFORM, SCHEME) \
  case Op::NAME: return NONNEG;
    EVO_PRIMITIVES(EVO_SIGN_CASE)
#undef EVO_SIGN_CASE
    case Op::Count_: break;
  }
  (void)n0, (void)n1, (void)n2, (void)same;
  return false;
}

void Pass::push_apply(const Node& n, size_t first, const Item* c) {
  Node m = n;
  m.length = static_cast<uint32_t>(out.size() - first + 1);
  out.push_back(m);
  Item it;
  it.start = first;
  it.end = out.size();
  it.never_negative = never_negative(n.op, *this, c);
  st.push_back(it);
}

/// One bottom-up pass of folding and identities over `g`.
std::vector<Node> simplify_pass(const Genome& g) {
  Pass p;
  p.out.reserve(g.nodes.size());
  p.st.reserve(64);
  for (const Node& n : g.nodes) {
    if (n.kind != NodeKind::Apply) {
      p.push_terminal(n);
      continue;
    }
    const int k = primitive(n.op).arity;
    if (p.st.size() < static_cast<size_t>(k)) throw UsageError("simplify: inconsistent genome (arity underflow)");
    Item c[3];
    for (int j = k - 1; j >= 0; --j) {
      c[j] = p.st.back();
      p.st.pop_back();
    }
    const size_t first = c[0].start;
    bool all_const = true;
    double args[3];
    for (int j = 0; j < k; ++j) {
      all_const = all_const && c[j].constant;
      args[j] = c[j].value;
    }
    if (all_const) {
      p.push_const(first, apply(n.op, args));  // folding: exactly what evaluation gives
      continue;
    }
    if (!rewrite(n.op, p, first, c)) p.push_apply(n, first, c);
  }
  return std::move(p.out);
}

}  // namespace

SimplifyResult simplify(const Genome& g) {
  // A rewrite can expose another one above it only in rare cases (e.g.
  // (abs (neg (abs x))) becomes (abs (abs x))), so passes repeat until one
  // removes nothing; every pass but the last shrinks the genome.
  SimplifyResult r;
  r.genome.nodes = simplify_pass(g);
  for (;;) {
    std::vector<Node> next = simplify_pass(r.genome);
    if (next.size() == r.genome.nodes.size()) break;
    r.genome.nodes = std::move(next);
  }
  r.removed = g.nodes.size() - r.genome.nodes.size();
  r.intron_share = g.nodes.empty() ? 0.0 : static_cast<double>(r.removed) / static_cast<double>(g.nodes.size());
  return r;
}

}  // namespace evo
