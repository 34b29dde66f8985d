// The canonical printer: Genome -> text. See docs/gp-format.md.
#include "interp/interp.hpp"

#include <charconv>
#include <cmath>

namespace evo {

std::string format_number(double v) {
  if (!std::isfinite(v))
    throw UsageError(std::string("format_number: ") + (std::isnan(v) ? "nan" : "an infinity") +
                     " has no readable text (only finite numbers can be printed)");
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, r.ptr);
}

std::string print_genome(const Genome& g, const OperatorSet& ops) {
  if (g.nodes.empty()) throw UsageError("print_genome: empty genome");
  std::string out;
  // Prefix walk over the postfix array. An entry is a node index, or
  // kClose for a pending ")". Spaces go before every argument.
  constexpr size_t kClose = static_cast<size_t>(-1);
  struct Item {
    size_t index;
    bool space;
  };
  std::vector<Item> stack{{g.nodes.size() - 1, false}};
  std::vector<size_t> children;
  while (!stack.empty()) {
    Item it = stack.back();
    stack.pop_back();
    if (it.index == kClose) {
      out += ')';
      continue;
    }
    if (it.space) out += ' ';
    const Node& n = g.nodes[it.index];
    switch (n.kind) {
      case NodeKind::Const:
        out += format_number(n.value);
        break;
      case NodeKind::Input:
        if (n.slot >= ops.inputs.size())
          throw UsageError("print_genome: input slot " + std::to_string(n.slot) + " outside the operator set's " +
                           std::to_string(ops.inputs.size()) + " inputs");
        out += ops.inputs[n.slot];
        break;
      case NodeKind::Apply: {
        const Primitive& p = primitive(n.op);
        out += '(';
        out += p.name;
        stack.push_back({kClose, false});
        // Children end at i-1, then before the previous child's subtree, ...: last to first.
        children.clear();
        size_t end = it.index;  // one past the current child's last node
        for (int k = 0; k < p.arity; ++k) {
          if (end == 0) throw UsageError("print_genome: inconsistent subtree lengths");
          size_t c = end - 1;
          children.push_back(c);
          uint32_t len = g.nodes[c].length;
          if (len == 0 || len > c + 1) throw UsageError("print_genome: inconsistent subtree lengths");
          end = c + 1 - len;
        }
        for (size_t c : children) stack.push_back({c, true});  // last child pushed first
        break;
      }
    }
  }
  return out;
}

}  // namespace evo
