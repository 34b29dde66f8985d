// evomotion interp: random genome generation (grow, full, ramped) and limits.
//
// Generation is iterative. Trees are built top-down as an explicit node list
// (each node knows its children), then emitted in postfix by an explicit-stack
// walk, so nothing recurses on the limit.
#include <algorithm>
#include <cmath>

#include "interp/interp.hpp"

namespace evo {

namespace {

/// A node under construction: the genome node and the indices of its children.
struct Building {
  Node node;
  uint32_t child[3] = {0, 0, 0};
};

/// Emits the tree rooted at `nodes[0]` in postfix order, with lengths.
Genome emit_postfix(const std::vector<Building>& nodes) {
  Genome g;
  g.nodes.reserve(nodes.size());
  // (node index, next child to visit)
  std::vector<std::pair<uint32_t, int>> st;
  st.reserve(64);
  st.push_back({0, 0});
  while (!st.empty()) {
    auto& [i, next] = st.back();
    const Building& b = nodes[i];
    if (next < b.node.arity()) {
      const uint32_t c = b.child[next++];
      st.push_back({c, 0});
    } else {
      g.nodes.push_back(b.node);
      st.pop_back();
    }
  }
  recompute_lengths(g);
  return g;
}

/// Checks the arguments shared by grow and full.
void check_limit(const char* who, int limit) {
  if (limit < 1) throw UsageError(std::string(who) + ": limit must be >= 1, got " + std::to_string(limit));
}

/// A function node for `op`.
Node function_node(Op op) {
  Node n;
  n.kind = NodeKind::Apply;
  n.op = op;
  return n;
}

/// The ops of `ops` with arity <= max_arity, into `out`.
void ops_up_to(const OperatorSet& ops, int max_arity, std::vector<Op>& out) {
  out.clear();
  for (Op op : ops.ops)
    if (primitive(op).arity <= max_arity) out.push_back(op);
}

/// Shared generator. `grow`: a node is a terminal with probability
/// t / (t + f) (Koza's uniform choice over functions and terminals; t =
/// inputs + 1 for the constant, f = the functions that still fit), else a
/// function. Not grow (full): always a function while one fits.
/// Depth limit: slots are filled depth first; nodes at depth `limit` are terminals.
/// Size limit: slots are filled breadth first (so full trees are as bushy as
/// possible); a function of arity k fits while (nodes so far, open slots
/// included) + k <= limit.
Genome generate(Rng& rng, const OperatorSet& ops, LimitType type, int limit, bool grow) {
  const double terminals = static_cast<double>(ops.inputs.size() + 1);
  std::vector<Building> nodes;
  std::vector<Op> fit;
  // Open slots: (node index, depth of the node). For a size limit a FIFO
  // queue is used (a vector with a read position), for depth a LIFO stack.
  std::vector<std::pair<uint32_t, int>> open;
  size_t head = 0;
  nodes.push_back({});
  open.push_back({0, 1});
  while (head < open.size()) {
    std::pair<uint32_t, int> slot;
    if (type == LimitType::Size) {
      slot = open[head++];
    } else {
      slot = open.back();
      open.pop_back();
    }
    const auto [index, depth] = slot;
    int max_arity;
    if (type == LimitType::Size) {
      // nodes.size() already counts this node and one node for every open slot,
      // so a function of arity k fits while nodes.size() + k <= limit.
      const long room = static_cast<long>(limit) - static_cast<long>(nodes.size());
      max_arity = static_cast<int>(std::clamp(room, 0L, 3L));
    } else {
      max_arity = depth < limit ? 3 : 0;
    }
    ops_up_to(ops, max_arity, fit);
    bool function = !fit.empty();
    if (function && grow) {
      function = !rng.chance(terminals / (terminals + static_cast<double>(fit.size())));
    }
    if (!function) {
      nodes[index].node = random_terminal(rng, ops);
      continue;
    }
    const Op op = fit[rng.below(fit.size())];
    nodes[index].node = function_node(op);
    const int k = primitive(op).arity;
    for (int j = 0; j < k; ++j) {
      const auto c = static_cast<uint32_t>(nodes.size());
      nodes[index].child[j] = c;
      nodes.push_back({});
      open.push_back({c, depth + 1});
    }
  }
  return emit_postfix(nodes);
}

}  // namespace

int Limits::bound() const {
  // The small epsilon keeps e.g. 10 * 1.1 = 11.000000000000002 and
  // 100 * 1.07 = 107.00000000000001 from being misread in either direction.
  return static_cast<int>(std::floor(static_cast<double>(max) * (1.0 + buffer) + 1e-9));
}

int Limits::bound(long current) const {
  if (buffer_of == BufferOf::Limit) return bound();
  return static_cast<int>(std::floor(static_cast<double>(max) + buffer * static_cast<double>(current) + 1e-9));
}

long Limits::measure(const Genome& g) const {
  return type == LimitType::Size ? static_cast<long>(g.size()) : static_cast<long>(g.depth());
}

namespace {

/// True if `g` is within `limit` and, where `limit` passes kMaxGenomeDepth, no deeper than it.
bool within(const Genome& g, long v, int limit) {
  if (v > limit) return false;
  // Only a bound past kMaxGenomeDepth can admit a genome too deep to write: check it then.
  return limit <= kMaxGenomeDepth || g.depth() <= kMaxGenomeDepth;
}

}  // namespace

bool Limits::admits(const Genome& g) const { return within(g, measure(g), bound()); }

bool Limits::admits(const Genome& g, const Genome& parent) const {
  return within(g, measure(g), buffer_of == BufferOf::Limit ? bound() : bound(measure(parent)));
}

Node random_terminal(Rng& rng, const OperatorSet& ops) {
  Node n;
  if (ops.drawn_count() == 0 || rng.chance(ops.const_share)) {
    n.kind = NodeKind::Const;
    n.value = rng.uniform(ops.const_min, ops.const_max);
  } else {
    n.kind = NodeKind::Input;
    n.slot = ops.drawn_slot(static_cast<size_t>(rng.below(ops.drawn_count())));
  }
  return n;
}

Genome grow(Rng& rng, const OperatorSet& ops, LimitType type, int limit) {
  check_limit("grow", limit);
  return generate(rng, ops, type, limit, true);
}

Genome full(Rng& rng, const OperatorSet& ops, LimitType type, int limit) {
  check_limit("full", limit);
  return generate(rng, ops, type, limit, false);
}

Genome ramped(Rng& rng, const OperatorSet& ops, LimitType type, int min_limit, int max_limit, size_t index) {
  if (min_limit < 1 || max_limit < min_limit)
    throw UsageError("ramped: need 1 <= min_limit <= max_limit, got " + std::to_string(min_limit) + ", " +
                     std::to_string(max_limit));
  const size_t span = static_cast<size_t>(max_limit - min_limit) + 1;
  const int limit = min_limit + static_cast<int>((index / 2) % span);
  return index % 2 == 0 ? full(rng, ops, type, limit) : grow(rng, ops, type, limit);
}

}  // namespace evo
