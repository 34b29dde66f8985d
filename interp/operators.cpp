// evomotion interp: the primitive registry and apply(), both generated from the primitive
// table (interp/primitive_table.hpp), and operator sets.
#include <cmath>

#include "interp/interp.hpp"
#include "interp/primitive_forms.hpp"

namespace evo {

namespace {

using detail::clamp_value;

/// True if the C form `f` of a primitive of `arity` arguments names each of its arguments
/// (A, B, C) and no other: checked at compile time for every row.
constexpr bool c_form_fits(const char* f, int arity) {
  bool seen[3] = {false, false, false};
  for (; *f; ++f)
    if (*f >= 'A' && *f <= 'C') {
      if (*f - 'A' >= arity) return false;
      seen[*f - 'A'] = true;
    }
  for (int i = 0; i < arity; ++i)
    if (!seen[i]) return false;
  return true;
}
#define EVO_FORMS_GIVEN(NAME, TEXT, ARITY, REF, FAST, PACKED, NONNEG, RULE, CFORM, SCHEME)                       \
  static_assert(c_form_fits(CFORM, ARITY), "primitive " TEXT ": its C form must use A, B, C for its arguments"); \
  static_assert(sizeof(SCHEME) > 1, "primitive " TEXT " needs its Scheme form");
EVO_PRIMITIVES(EVO_FORMS_GIVEN)
#undef EVO_FORMS_GIVEN

/// Builds the registry, indexed by Op: one entry per row of the primitive table.
std::vector<Primitive> make_registry() {
  return {
#define EVO_REGISTRY_ENTRY(NAME, TEXT, ARITY, REF, FAST, PACKED, NONNEG, RULE, CFORM, SCHEME) {Op::NAME, TEXT, ARITY, CFORM, SCHEME},
      EVO_PRIMITIVES(EVO_REGISTRY_ENTRY)
#undef EVO_REGISTRY_ENTRY
  };
}

}  // namespace

const std::vector<Primitive>& primitives() {
  static const std::vector<Primitive> registry = make_registry();  // immutable after construction
  return registry;
}

std::string primitive_names_text() {
  std::string s;
  for (const Primitive& p : primitives()) {
    if (!s.empty()) s += ' ';
    s += p.name;
  }
  return s;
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

// The arguments a primitive's expressions see, by arity.
#define EVO_ARGS_1 const double a = args[0]
#define EVO_ARGS_2 const double a = args[0], b = args[1]
#define EVO_ARGS_3 const double a = args[0], b = args[1], c = args[2]

double apply(Op op, const double* args) {
  switch (op) {
#define EVO_APPLY_CASE(NAME, TEXT, ARITY, REF, FAST, PACKED, NONNEG, RULE, CFORM, SCHEME) \
  case Op::NAME: {                                                          \
    EVO_ARGS_##ARITY;                                                       \
    return REF;                                                             \
  }
    EVO_PRIMITIVES(EVO_APPLY_CASE)
#undef EVO_APPLY_CASE
    case Op::Count_: break;
  }
  throw UsageError("apply: invalid opcode " + std::to_string(static_cast<int>(op)));
}

#undef EVO_ARGS_1
#undef EVO_ARGS_2
#undef EVO_ARGS_3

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
      throw UsageError("unknown primitive '" + name + "'; known primitives: " + primitive_names_text());
    if (!set.has(op)) set.ops.push_back(op);  // a repeated name is accepted once
  }
  set.inputs = std::move(inputs);
  set.const_min = const_min;
  set.const_max = const_max;
  return set;
}

}  // namespace evo
