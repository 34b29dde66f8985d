// Test support: build postfix genomes node by node, e.g. make({I(1), A(Op::Abs), C(2.5), A(Op::Add)})
// for (+ (abs in1) 2.5). Lengths are derived by recompute_lengths.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "interp/interp.hpp"

namespace evo::test {

/// A constant node.
inline Node C(double v) {
  Node n;
  n.kind = NodeKind::Const;
  n.value = v;
  return n;
}

/// An input node reading slot `s`.
inline Node I(uint16_t s) {
  Node n;
  n.kind = NodeKind::Input;
  n.slot = s;
  return n;
}

/// An application of `op` to the subtrees before it.
inline Node A(Op op) {
  Node n;
  n.kind = NodeKind::Apply;
  n.op = op;
  return n;
}

/// A genome from postfix nodes, with lengths recomputed.
inline Genome make(std::vector<Node> nodes) {
  Genome g;
  g.nodes = std::move(nodes);
  recompute_lengths(g);
  return g;
}

}  // namespace evo::test
