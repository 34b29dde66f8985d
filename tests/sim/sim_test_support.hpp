// Shared helpers for the sim tests: hand-written controllers from genome text.
#pragma once

#include <string>
#include <vector>

#include "sim/sim.hpp"

namespace sim_test {

/// The operator set the hand-written test genomes use: the thesis's plus sin/cos.
inline evo::OperatorSet test_operators(const evo::sim::CreatureDef& c) {
  return evo::make_operator_set({"+", "-", "*", "/", "abs", "iflz", ">", "<", "sin", "cos"}, c.inputs());
}

/// A controller for `c` with one genome text per DOF, in DOF order.
inline evo::Controller controller(const evo::sim::CreatureDef& c, const std::vector<std::string>& texts) {
  const evo::OperatorSet ops = test_operators(c);
  evo::Controller out;
  out.dofs = c.dof_names();
  for (const std::string& t : texts) out.genomes.push_back(evo::read_genome(t, ops));
  return out;
}

/// Every DOF driven by the constant `v`.
inline evo::Controller constant_controller(const evo::sim::CreatureDef& c, double v) {
  evo::Controller out;
  out.dofs = c.dof_names();
  for (size_t i = 0; i < out.dofs.size(); ++i) out.genomes.push_back(evo::constant_genome(v));
  return out;
}

/// An alternating arm gait for the Sims creature: each shoulder lowers and
/// sweeps back in turn, the right half a period behind the left. With
/// frequency 7 and offset -0.5 it walks about 14 m toward +Z in 2500 steps.
inline evo::Controller gait(const evo::sim::CreatureDef& c, double w, double offset, double phase, bool elbows) {
  auto f = [](const char* fmt, double a, double b, double d) {
    char buf[200];
    std::snprintf(buf, sizeof buf, fmt, a, b, d);
    return std::string(buf);
  };
  const std::string el = elbows ? "(+ 0.4 (* 0.4 (sin (+ %.17g (* %.17g time)))))" : "0.3";
  return controller(c, {
      f("(- %.17g (sin (+ %.17g (* %.17g time))))", offset, 0.0, w),
      f("(+ 0.6 (* 0.6 (cos (+ %.17g (* %.17g time)))))", 0.0, w, 0),
      elbows ? f(el.c_str(), 0.0, w, 0) : el,
      f("(- %.17g (sin (+ %.17g (* %.17g time))))", offset, phase, w),
      f("(+ 0.6 (* 0.6 (cos (+ %.17g (* %.17g time)))))", phase, w, 0),
      elbows ? f(el.c_str(), phase, w, 0) : el,
  });
}

}  // namespace sim_test
