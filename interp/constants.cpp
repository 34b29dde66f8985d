// Constants: the numbers of a controller's genomes, read and replaced in one fixed order
// (DOF by DOF, then postfix order), for constant tuning (docs/tuning-constants.md).
#include "interp/interp.hpp"

#include <cmath>
#include <string>

namespace evo {

size_t constant_count(const Controller& c) {
  size_t n = 0;
  for (const Genome& g : c.genomes)
    for (const Node& node : g.nodes)
      if (node.kind == NodeKind::Const) ++n;
  return n;
}

std::vector<double> controller_constants(const Controller& c) {
  std::vector<double> out;
  out.reserve(constant_count(c));
  for (const Genome& g : c.genomes)
    for (const Node& node : g.nodes)
      if (node.kind == NodeKind::Const) out.push_back(node.value);
  return out;
}

Controller with_constants(const Controller& c, const std::vector<double>& values) {
  if (c.dofs.size() != c.genomes.size())
    throw UsageError("with_constants: the controller has " + std::to_string(c.dofs.size()) + " DOFs but " +
                     std::to_string(c.genomes.size()) + " genomes");
  const size_t n = constant_count(c);
  if (values.size() != n)
    throw UsageError("with_constants: " + std::to_string(values.size()) + " values for a controller of " +
                     std::to_string(n) + " constants");
  for (size_t i = 0; i < n; ++i)
    if (!(std::fabs(values[i]) <= kValueLimit))
      throw UsageError("with_constants: value " + std::to_string(i) + " (" +
                       (std::isfinite(values[i]) ? format_number(values[i]) : std::string(std::isnan(values[i]) ? "nan" : "an infinity")) +
                       ") is not a finite number in [-" + format_number(kValueLimit) + ", " +
                       format_number(kValueLimit) + "]");
  Controller out = c;
  size_t k = 0;
  for (Genome& g : out.genomes)
    for (Node& node : g.nodes)
      if (node.kind == NodeKind::Const) node.value = values[k++];
  return out;
}

}  // namespace evo
