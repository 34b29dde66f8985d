// evomotion interp: genome nodes, invariants and small helpers.
#include <algorithm>
#include <bit>
#include <cmath>

#include "interp/interp.hpp"

namespace evo {


bool Node::operator==(const Node& o) const {
  if (kind != o.kind || length != o.length) return false;
  switch (kind) {
    case NodeKind::Const: return std::bit_cast<uint64_t>(value) == std::bit_cast<uint64_t>(o.value);
    case NodeKind::Input: return slot == o.slot;
    case NodeKind::Apply: return op == o.op;
  }
  return false;
}

int Genome::depth() const {
  // Postfix walk with a stack of subtree depths: no recursion. Genomes of up to kLocal nodes
  // (nearly all) use a stack on the C stack; larger ones one buffer per thread, reused
  // (breeding measures every child under a depth limit). The common arities have their own
  // cases: this runs once per child of every generation.
  constexpr size_t kLocal = 512;
  int local[kLocal];
  int* st = local;
  if (nodes.size() > kLocal) {
    thread_local std::vector<int> buffer;
    if (buffer.size() < nodes.size()) buffer.resize(nodes.size());
    st = buffer.data();
  }
  size_t top = 0;  // entries in use
  for (const Node& n : nodes) {
    const int k = n.arity();
    if (top < static_cast<size_t>(k)) throw UsageError("Genome::depth: inconsistent genome (arity underflow)");
    switch (k) {
      case 0: st[top++] = 1; break;
      case 1: ++st[top - 1]; break;
      case 2: {
        const int b = st[--top];
        st[top - 1] = std::max(st[top - 1], b) + 1;
        break;
      }
      default: {
        int d = 0;
        for (int j = 0; j < k; ++j) d = std::max(d, st[--top]);
        st[top++] = d + 1;
      }
    }
  }
  return top == 0 ? 0 : st[top - 1];
}

void Genome::validate(const OperatorSet& ops) const {
  if (nodes.empty()) throw UsageError("genome is empty");
  std::vector<uint32_t> st;  // lengths of the pending subtrees
  st.reserve(64);
  for (size_t i = 0; i < nodes.size(); ++i) {
    const Node& n = nodes[i];
    // The message prefix is built only for an error: validate runs on every controller of
    // every generation, and a string per node was most of its cost.
    const auto at = [i] { return "genome node " + std::to_string(i) + ": "; };
    uint64_t len = 1;
    switch (n.kind) {
      case NodeKind::Const:
        if (!std::isfinite(n.value) || std::fabs(n.value) > kValueLimit)
          throw UsageError(at() + "constant outside [-1e12, 1e12]");
        break;
      case NodeKind::Input:
        if (n.slot >= ops.inputs.size())
          throw UsageError(at() + "input slot " + std::to_string(n.slot) + " outside the " +
                           std::to_string(ops.inputs.size()) + " inputs");
        break;
      case NodeKind::Apply: {
        if (static_cast<size_t>(n.op) >= static_cast<size_t>(Op::Count_)) throw UsageError(at() + "invalid opcode");
        const int k = primitive(n.op).arity;
        if (st.size() < static_cast<size_t>(k))
          throw UsageError(at() + "'" + primitive(n.op).name + "' needs " + std::to_string(k) + " arguments");
        for (int j = 0; j < k; ++j) {
          len += st.back();
          st.pop_back();
        }
        break;
      }
      default: throw UsageError(at() + "invalid node kind");
    }
    if (n.length != len)
      throw UsageError(at() + "length " + std::to_string(n.length) + " but subtree has " + std::to_string(len) + " nodes");
    st.push_back(static_cast<uint32_t>(len));
  }
  if (st.size() != 1) throw UsageError("genome has " + std::to_string(st.size()) + " roots");
}

Genome constant_genome(double value) {
  Genome g;
  Node n;
  n.kind = NodeKind::Const;
  n.value = value;
  g.nodes.push_back(n);
  return g;
}

void recompute_lengths(Genome& g) {
  std::vector<uint32_t> st;
  st.reserve(64);
  for (Node& n : g.nodes) {
    const int k = n.arity();
    if (st.size() < static_cast<size_t>(k)) throw UsageError("recompute_lengths: arity underflow");
    uint64_t len = 1;
    for (int j = 0; j < k; ++j) {
      len += st.back();
      st.pop_back();
    }
    n.length = static_cast<uint32_t>(len);
    st.push_back(n.length);
  }
  if (st.size() > 1) throw UsageError("recompute_lengths: genome has " + std::to_string(st.size()) + " roots");
}

}  // namespace evo
