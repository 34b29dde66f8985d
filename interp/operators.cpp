// evomotion interp: the primitive registry, protected semantics and operator sets.
#include <cmath>

#include "interp/interp.hpp"

namespace evo {

namespace {

/// Clamps a value to [-kValueLimit, kValueLimit]. The same expression is used
/// by the compiled Program so both give bit-identical results.
inline double clamp_value(double v) { return v < -kValueLimit ? -kValueLimit : (v > kValueLimit ? kValueLimit : v); }

/// Builds the registry, indexed by Op.
std::vector<Primitive> make_registry() {
  return {
      {Op::Add, "+", 2},   {Op::Sub, "-", 2},   {Op::Mul, "*", 2},     {Op::Div, "/", 2},     {Op::Abs, "abs", 1},
      {Op::Iflz, "iflz", 3}, {Op::Gt, ">", 2},  {Op::Lt, "<", 2},      {Op::Sin, "sin", 1},   {Op::Cos, "cos", 1},
      {Op::Min, "min", 2}, {Op::Max, "max", 2}, {Op::Neg, "neg", 1},
  };
}

/// All known primitive names, space separated, for error messages.
std::string known_names() {
  std::string s;
  for (const Primitive& p : primitives()) {
    if (!s.empty()) s += ' ';
    s += p.name;
  }
  return s;
}

}  // namespace

const std::vector<Primitive>& primitives() {
  static const std::vector<Primitive> registry = make_registry();  // immutable after construction
  return registry;
}

const Primitive& primitive(Op op) {
  const auto i = static_cast<size_t>(op);
  if (i >= static_cast<size_t>(Op::Count_)) throw UsageError("primitive: invalid opcode " + std::to_string(i));
  return primitives()[i];
}

bool find_primitive(std::string_view name, Op* out) {
  for (const Primitive& p : primitives()) {
    if (p.name == name) {
      if (out) *out = p.op;
      return true;
    }
  }
  return false;
}

double apply(Op op, const double* a) {
  switch (op) {
    case Op::Add: return clamp_value(a[0] + a[1]);
    case Op::Sub: return clamp_value(a[0] - a[1]);
    case Op::Mul: return clamp_value(a[0] * a[1]);
    case Op::Div: return std::fabs(a[1]) < kDivEpsilon ? 1.0 : clamp_value(a[0] / a[1]);
    case Op::Abs: return std::fabs(a[0]);
    case Op::Iflz: return a[0] < 0.0 ? a[1] : a[2];
    case Op::Gt: return a[0] > a[1] ? 1.0 : 0.0;
    case Op::Lt: return a[0] < a[1] ? 1.0 : 0.0;
    case Op::Sin: return std::sin(a[0]);
    case Op::Cos: return std::cos(a[0]);
    case Op::Min: return a[1] < a[0] ? a[1] : a[0];
    case Op::Max: return a[0] < a[1] ? a[1] : a[0];
    case Op::Neg: return -a[0];
    case Op::Count_: break;
  }
  throw UsageError("apply: invalid opcode " + std::to_string(static_cast<int>(op)));
}

bool OperatorSet::has(Op op) const {
  for (Op o : ops)
    if (o == op) return true;
  return false;
}

int OperatorSet::input_index(std::string_view name) const {
  for (size_t i = 0; i < inputs.size(); ++i)
    if (inputs[i] == name) return static_cast<int>(i);
  return -1;
}

OperatorSet thesis_operators(std::vector<std::string> inputs) {
  return make_operator_set({"+", "-", "*", "/", "abs", "iflz", ">", "<"}, std::move(inputs), -5.0, 5.0);
}

OperatorSet make_operator_set(const std::vector<std::string>& names, std::vector<std::string> inputs,
                              double const_min, double const_max) {
  if (!std::isfinite(const_min) || !std::isfinite(const_max) || const_min > const_max)
    throw UsageError("make_operator_set: constant range [" + std::to_string(const_min) + ", " +
                     std::to_string(const_max) + "] is not a finite interval");
  if (std::fabs(const_min) > kValueLimit || std::fabs(const_max) > kValueLimit)
    throw UsageError("constant range [" + format_number(const_min) + ", " + format_number(const_max) +
                     "] is outside [-" + format_number(kValueLimit) + ", " + format_number(kValueLimit) +
                     "]: constants beyond the value limit could not be written to a .gp file and read back");
  if (inputs.size() > 65536) throw UsageError("make_operator_set: more than 65536 input slots");
  OperatorSet set;
  for (const std::string& name : names) {
    Op op;
    if (!find_primitive(name, &op))
      throw UsageError("unknown primitive '" + name + "'; known primitives: " + known_names());
    if (!set.has(op)) set.ops.push_back(op);  // a repeated name is accepted once
  }
  set.inputs = std::move(inputs);
  set.const_min = const_min;
  set.const_max = const_max;
  return set;
}

}  // namespace evo
