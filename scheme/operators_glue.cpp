// scheme/operators_glue.cpp: the <operator-set> foreign object and its primitives.
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"

#include <set>

namespace evo::guile {
namespace {

SCM g_type = SCM_BOOL_F;


/// Throws UsageError if an input name repeats.
void require_distinct_inputs(const std::vector<std::string>& inputs) {
  std::set<std::string> seen;
  for (const auto& in : inputs)
    if (!seen.insert(in).second) throw UsageError("input '" + in + "' is given twice");
}

/// Space-separated primitive names of a set.
std::string names_text(const OperatorSet& ops) {
  std::string out;
  for (Op op : ops.ops) out += (out.empty() ? "" : " ") + primitive(op).name;
  return out;
}

/// (%operator-set NAMES INPUTS CMIN CMAX)
SCM prim_make(SCM names, SCM inputs, SCM cmin, SCM cmax) {
  const char* subr = "operator-set";
  require(is_list_of(names, is_name), names, 1, subr, "list of symbols");
  require(is_list_of(inputs, is_name), inputs, 2, subr, "list of input names");
  require(is_real(cmin), cmin, 3, subr, "real");
  require(is_real(cmax), cmax, 4, subr, "real");
  return guarded(subr, [&] {
    const double lo = to_double(cmin), hi = to_double(cmax);
    if (!(lo <= hi)) throw UsageError("#:constants must be (LOW HIGH) with LOW <= HIGH");
    auto in = to_strings(inputs);
    require_distinct_inputs(in);
    return wrap_operator_set(std::make_shared<const OperatorSet>(make_operator_set(to_strings(names), in, lo, hi)));
  });
}

/// (%thesis-operators INPUTS)
SCM prim_thesis(SCM inputs) {
  const char* subr = "thesis-operators";
  require(is_list_of(inputs, is_name), inputs, 1, subr, "list of input names");
  return guarded(subr, [&] {
    auto in = to_strings(inputs);
    require_distinct_inputs(in);
    return wrap_operator_set(std::make_shared<const OperatorSet>(thesis_operators(in)));
  });
}

/// (%operator-set? X)
SCM prim_p(SCM x) { return scm_from_bool(is_operator_set(x)); }

/// (%operator-set-names OPS): primitive names, as symbols.
SCM prim_names(SCM ops) {
  require(is_operator_set(ops), ops, 1, "operator-set-names", "operator-set");
  return guarded("operator-set-names", [&] {
    std::vector<std::string> names;
    for (Op op : operator_set_of(ops)->ops) names.push_back(primitive(op).name);
    return make_symbol_list(names);
  });
}

/// (%operator-set-inputs OPS): input names, as canonical strings.
SCM prim_inputs(SCM ops) {
  require(is_operator_set(ops), ops, 1, "operator-set-inputs", "operator-set");
  return guarded("operator-set-inputs", [&] { return make_string_list(operator_set_of(ops)->inputs); });
}

/// (%operator-set-constants OPS): (LOW HIGH).
SCM prim_constants(SCM ops) {
  require(is_operator_set(ops), ops, 1, "operator-set-constants", "operator-set");
  const OperatorSet& set = *operator_set_of(ops);
  return scm_list_2(scm_from_double(set.const_min), scm_from_double(set.const_max));
}

/// (%operator-set-summary OPS): "+ - * / ... inputs: N", for the printer.
SCM prim_summary(SCM ops) {
  require(is_operator_set(ops), ops, 1, "operator-set-summary", "operator-set");
  return guarded("operator-set-summary", [&] {
    const OperatorSet& set = *operator_set_of(ops);
    return make_string(names_text(set) + ", " + std::to_string(set.inputs.size()) + " inputs");
  });
}

/// (%operator-set=? A B)
SCM prim_equal(SCM a, SCM b) {
  require(is_operator_set(a), a, 1, "operator-set=?", "operator-set");
  require(is_operator_set(b), b, 2, "operator-set=?", "operator-set");
  return scm_from_bool(same_operator_set(*operator_set_of(a), *operator_set_of(b)));
}

/// (%known-operators): every primitive name, as symbols.
SCM prim_known() {
  return guarded("known-operators", [&] {
    std::vector<std::string> names;
    for (const auto& p : primitives()) names.push_back(p.name);
    return make_symbol_list(names);
  });
}

/// (%primitive-forms): per primitive, (NAME ARITY C-FORM SCHEME-FORM), from the primitive
/// table's rows (interp/primitive_table.hpp), for (evomotion codegen).
SCM prim_forms() {
  return guarded("primitive-forms", [&] {
    SCM out = SCM_EOL;
    const std::vector<Primitive>& all = primitives();
    for (auto p = all.rbegin(); p != all.rend(); ++p)
      out = scm_cons(scm_list_4(scm_from_utf8_symbol(p->name.c_str()), scm_from_int(p->arity),
                                scm_from_utf8_string(p->c_form.c_str()), scm_from_utf8_string(p->scheme_form.c_str())),
                     out);
    return out;
  });
}

}  // namespace

bool is_operator_set(SCM x) { return is_instance(x, g_type); }

const SharedOps& operator_set_of(SCM x) { return static_cast<OperatorSetBox*>(scm_foreign_object_ref(x, 0))->ops; }

SCM wrap_operator_set(SharedOps ops) {
  auto* box = new OperatorSetBox{std::move(ops)};
  return scm_make_foreign_object_1(g_type, box);
}

// The sets' `terminals` (which inputs generation draws) are not compared: a genome means the
// same under either, and a .gp file does not record them, so a controller a thesis task wrote
// reads back equal (controller=?). Breeding draws with the population's own set.
bool same_operator_set(const OperatorSet& a, const OperatorSet& b) {
  return a.ops == b.ops && a.inputs == b.inputs && a.const_min == b.const_min && a.const_max == b.const_max &&
         a.const_share == b.const_share;
}

void init_operators_glue() {
  define_foreign_type(g_type, "operator-set", {"box"}, delete_box<OperatorSetBox>);
  define_primitive("%operator-set", prim_make);
  define_primitive("%thesis-operators", prim_thesis);
  define_primitive("%operator-set?", prim_p);
  define_primitive("%operator-set-names", prim_names);
  define_primitive("%operator-set-inputs", prim_inputs);
  define_primitive("%operator-set-constants", prim_constants);
  define_primitive("%operator-set-summary", prim_summary);
  define_primitive("%operator-set=?", prim_equal);
  define_primitive("%known-operators", prim_known);
  define_primitive("%primitive-forms", prim_forms);
}

}  // namespace evo::guile
