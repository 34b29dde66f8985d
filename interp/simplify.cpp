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
#include <cmath>

#include "interp/interp.hpp"

namespace evo {

namespace {

/// A constant as the evaluators see it (non-finite -> 0, clamped).
double sanitized(double v) {
  if (!std::isfinite(v)) return 0.0;
  return v < -kValueLimit ? -kValueLimit : (v > kValueLimit ? kValueLimit : v);
}

/// A simplified subtree on the pass's stack: its segment of the output.
struct Item {
  size_t start = 0;          ///< first output node of the subtree
  size_t end = 0;            ///< one past its last output node
  bool constant = false;     ///< the subtree is a single constant
  double value = 0.0;        ///< constant: its (sanitised) value
  bool never_negative = false;  ///< the value is never < 0 on any input
};

/// True if the two segments of `out` hold the same subtree.
bool same(const std::vector<Node>& out, const Item& a, const Item& b) {
  if (a.end - a.start != b.end - b.start) return false;
  for (size_t i = 0; i < a.end - a.start; ++i)
    if (out[a.start + i] != out[b.start + i]) return false;
  return true;
}

/// True if the item is the constant `v` (so 0 matches -0).
bool is_const(const Item& it, double v) { return it.constant && it.value == v; }

}  // namespace

namespace {

/// One bottom-up pass of folding and identities over `g`.
std::vector<Node> simplify_pass(const Genome& g) {
  std::vector<Node> out;
  out.reserve(g.nodes.size());
  std::vector<Item> st;
  st.reserve(64);

  // The result of the node being processed replaces its children's items.
  // `first` is the start of the leftmost child's segment.
  auto push_const = [&](size_t first, double v) {
    out.resize(first);
    Node n;
    n.kind = NodeKind::Const;
    n.value = v;
    out.push_back(n);
    st.push_back({first, first + 1, true, v, !(v < 0.0)});
  };
  // Keeps only child `c` (moved down to `first`).
  auto keep = [&](size_t first, Item c) {
    const size_t len = c.end - c.start;
    if (c.start != first)
      for (size_t i = 0; i < len; ++i) out[first + i] = out[c.start + i];
    out.resize(first + len);
    c.start = first;
    c.end = first + len;
    st.push_back(c);
  };

  for (const Node& n : g.nodes) {
    if (n.kind != NodeKind::Apply) {
      Item it;
      it.start = out.size();
      it.end = it.start + 1;
      if (n.kind == NodeKind::Const) {
        it.constant = true;
        it.value = sanitized(n.value);
        it.never_negative = !(it.value < 0.0);
      }
      out.push_back(n);
      st.push_back(it);
      continue;
    }
    const int k = primitive(n.op).arity;
    if (st.size() < static_cast<size_t>(k)) throw UsageError("simplify: inconsistent genome (arity underflow)");
    Item c[3];
    for (int j = k - 1; j >= 0; --j) {
      c[j] = st.back();
      st.pop_back();
    }
    const size_t first = c[0].start;

    bool all_const = true;
    double args[3];
    for (int j = 0; j < k; ++j) {
      all_const = all_const && c[j].constant;
      args[j] = c[j].value;
    }
    if (all_const) {
      push_const(first, apply(n.op, args));
      continue;
    }

    switch (n.op) {
      case Op::Add:
        if (is_const(c[1], 0.0)) { keep(first, c[0]); continue; }
        if (is_const(c[0], 0.0)) { keep(first, c[1]); continue; }
        break;
      case Op::Sub:
        if (is_const(c[1], 0.0)) { keep(first, c[0]); continue; }
        if (same(out, c[0], c[1])) { push_const(first, 0.0); continue; }
        break;
      case Op::Mul:
        if (is_const(c[1], 1.0)) { keep(first, c[0]); continue; }
        if (is_const(c[0], 1.0)) { keep(first, c[1]); continue; }
        if (is_const(c[0], 0.0) || is_const(c[1], 0.0)) { push_const(first, 0.0); continue; }
        break;
      case Op::Div:
        if (c[1].constant && std::fabs(c[1].value) < kDivEpsilon) { push_const(first, 1.0); continue; }
        if (is_const(c[1], 1.0)) { keep(first, c[0]); continue; }
        if (same(out, c[0], c[1])) { push_const(first, 1.0); continue; }
        break;
      case Op::Gt:
      case Op::Lt:
        if (same(out, c[0], c[1])) { push_const(first, 0.0); continue; }
        break;
      case Op::Min:
      case Op::Max:
        if (same(out, c[0], c[1])) { keep(first, c[0]); continue; }
        break;
      case Op::Iflz:
        if (c[0].constant) { keep(first, c[0].value < 0.0 ? c[1] : c[2]); continue; }
        if (c[0].never_negative) { keep(first, c[2]); continue; }
        if (same(out, c[1], c[2])) { keep(first, c[1]); continue; }
        break;
      case Op::Abs: {
        if (c[0].never_negative) { keep(first, c[0]); continue; }
        const Node& top = out[c[0].end - 1];
        if (top.kind == NodeKind::Apply && top.op == Op::Neg) {
          // (abs (neg x)) -> (abs x): drop the neg, which is the child's last node.
          out.pop_back();
          c[0].end -= 1;
        }
        break;
      }
      case Op::Neg: {
        const Node& top = out[c[0].end - 1];
        if (top.kind == NodeKind::Apply && top.op == Op::Neg) {
          // (neg (neg x)) -> x: x is the neg's child, ending just before it.
          out.pop_back();
          Item x;
          x.start = first;
          x.end = out.size();
          x.constant = false;
          x.never_negative = false;  // not tracked through two negations
          st.push_back(x);
          continue;
        }
        break;
      }
      default: break;
    }

    // No rewrite: the node stays, over its (simplified) children.
    Node m = n;
    m.length = static_cast<uint32_t>(out.size() - first + 1);
    out.push_back(m);
    Item it;
    it.start = first;
    it.end = out.size();
    switch (n.op) {
      case Op::Abs:
      case Op::Gt:
      case Op::Lt: it.never_negative = true; break;
      case Op::Iflz: it.never_negative = c[1].never_negative && c[2].never_negative; break;
      case Op::Min:
      case Op::Add:
      case Op::Div: it.never_negative = c[0].never_negative && c[1].never_negative; break;
      case Op::Max: it.never_negative = c[0].never_negative || c[1].never_negative; break;
      case Op::Mul:
        it.never_negative = (c[0].never_negative && c[1].never_negative) || same(out, c[0], c[1]);
        break;
      default: break;
    }
    st.push_back(it);
  }

  return out;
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
