// scheme/genome_glue.cpp: the <genome> foreign object and its primitives.
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"

#include <algorithm>
#include <cmath>

namespace evo::guile {
namespace {

SCM g_type = SCM_BOOL_F;
SCM g_cases_type = SCM_BOOL_F;


/// The C++ value behind a Scheme <fitness-cases>: rows of input values packed once, for
/// evaluating many genomes on the same cases without converting Scheme rows per call.
struct FitnessCasesBox {
  size_t slots = 0;              ///< input values per row
  size_t rows = 0;               ///< number of rows (> 0)
  std::vector<double> inputs;    ///< row after row
  std::vector<double> targets;   ///< one per row when has_targets
  bool has_targets = false;
};


/// True if `x` is a <fitness-cases>.
bool is_fitness_cases(SCM x) { return is_instance(x, g_cases_type); }

/// The box of a checked <fitness-cases>.
const FitnessCasesBox& fitness_cases_of(SCM x) {
  return *static_cast<const FitnessCasesBox*>(scm_foreign_object_ref(x, 0));
}

/// Wraps fitness cases in a new <fitness-cases>. Callable inside a guarded body.
SCM wrap_fitness_cases(FitnessCasesBox box) {
  const size_t bytes = sizeof(FitnessCasesBox) + (box.inputs.size() + box.targets.size()) * sizeof(double);
  auto* heap = new FitnessCasesBox(std::move(box));
  scm_gc_register_allocation(bytes);
  return scm_make_foreign_object_1(g_cases_type, heap);
}

/// The stream every Scheme-level random draw uses: named by the seed alone.
Rng experiment_rng(SCM seed) { return Rng::stream(to_u64(seed), 0, 0, Purpose::Experiment); }

/// 'size or 'depth.
LimitType to_limit_type(SCM sym) {
  const std::string name = to_string(sym);
  LimitType t{};
  if (!value_of(kLimitNames, name, &t)) throw UsageError("#:limit-type must be " + symbols_of(kLimitNames) + ", not " + name);
  return t;
}

/// (%string->genome TEXT OPS)
SCM prim_read(SCM text, SCM ops) {
  const char* subr = "string->genome";
  require(scm_is_string(text), text, 1, subr, "string");
  require(is_operator_set(ops), ops, 2, subr, "operator-set");
  return guarded(subr, [&] {
    ReadOptions opt;
    opt.file = "genome";
    const SharedOps& set = operator_set_of(ops);
    return wrap_genome(read_genome(to_string(text), *set, opt), set);
  });
}

/// (%genome->string G)
SCM prim_print(SCM g) {
  require(is_genome(g), g, 1, "genome->string", "genome");
  return guarded("genome->string", [&] {
    const GenomeBox& box = genome_of(g);
    return make_string(print_genome(box.genome, *box.ops));
  });
}

/// (%genome? X)
SCM prim_p(SCM x) { return scm_from_bool(is_genome(x)); }

/// (%genome-size G)
SCM prim_size(SCM g) {
  require(is_genome(g), g, 1, "genome-size", "genome");
  return scm_from_size_t(genome_of(g).genome.size());
}

/// (%genome-depth G)
SCM prim_depth(SCM g) {
  require(is_genome(g), g, 1, "genome-depth", "genome");
  return guarded("genome-depth", [&] { return scm_from_int(genome_of(g).genome.depth()); });
}

/// (%genome-operators G): the operator set the genome was read or made with.
SCM prim_operators(SCM g) {
  require(is_genome(g), g, 1, "genome-operators", "genome");
  return guarded("genome-operators", [&] { return wrap_operator_set(genome_of(g).ops); });
}

/// (%genome-eval G INPUTS)
SCM prim_eval(SCM g, SCM inputs) {
  const char* subr = "genome-eval";
  require(is_genome(g), g, 1, subr, "genome");
  require(is_real_sequence(inputs), inputs, 2, subr, "list or vector of numbers");
  return guarded(subr, [&] {
    const GenomeBox& box = genome_of(g);
    const std::vector<double> values = to_doubles(inputs);
    if (values.size() != box.ops->inputs.size())
      throw UsageError("expected " + std::to_string(box.ops->inputs.size()) + " input values (one per input of the genome's operator set), got " +
                       std::to_string(values.size()));
    // One evaluation by the compiled Program, which never recurses (a genome 200,000 levels
    // deep evaluates; the recursive eval_reference overflowed the C stack) and agrees with
    // the reference walk bit for bit (tests/interp/test_program.cpp).
    const Program program(box.genome);
    return scm_from_double(program.eval(values.data()));
  });
}

/// Checks that `rows` is a list or vector of input rows (lists or vectors of numbers) and
/// returns its length; raises wrong-type-arg for argument `pos` of `subr` otherwise. A plain C
/// check: call it only where no C++ object with a destructor is live.
size_t require_rows(SCM rows, int pos, const char* subr) {
  require(scm_is_vector(rows) || scm_is_true(scm_list_p(rows)), rows, pos, subr, "list or vector of input rows");
  const bool vec = scm_is_vector(rows);
  const size_t n = vec ? scm_c_vector_length(rows) : scm_to_size_t(scm_length(rows));
  SCM r = rows;
  for (size_t i = 0; i < n; ++i) {
    SCM row = vec ? scm_c_vector_ref(rows, i) : SCM_CAR(r);
    if (!vec) r = SCM_CDR(r);
    require(is_real_sequence(row), rows, pos, subr, "list or vector of input rows (lists or vectors of numbers)");
  }
  return n;
}

/// The numbers of the `n` checked rows of `rows`, row after row, each with `slots` numbers.
/// Throws UsageError for a row of another length. Called inside a guarded body.
std::vector<double> pack_rows(SCM rows, size_t n, size_t slots) {
  const bool vec = scm_is_vector(rows);
  std::vector<double> in;  // the rows' numbers (checked), row after row
  in.reserve(n * slots);
  SCM r = rows;
  for (size_t i = 0; i < n; ++i) {
    SCM row = vec ? scm_c_vector_ref(rows, i) : SCM_CAR(r);
    if (!vec) r = SCM_CDR(r);
    const size_t before = in.size();
    if (scm_is_vector(row)) {
      for (size_t k = 0; k < scm_c_vector_length(row); ++k) in.push_back(scm_to_double(scm_c_vector_ref(row, k)));
    } else {
      for (SCM c = row; scm_is_pair(c); c = SCM_CDR(c)) in.push_back(scm_to_double(SCM_CAR(c)));
    }
    if (in.size() - before != slots)
      throw UsageError("row " + std::to_string(i) + ": expected " + std::to_string(slots) +
                       " input values (one per input of the genome's operator set), got " +
                       std::to_string(in.size() - before));
  }
  return in;
}

/// `genome`'s values on the `n` packed rows `in` of `slots` numbers each, into `values`:
/// compiled once and evaluated over all rows at once (Program::eval_rows, bit for bit
/// Program::eval per row). One Program per thread is recompiled for each genome, so its
/// buffers are reused rather than allocated per call.
void values_on(const Genome& genome, const std::vector<double>& in, size_t slots, size_t n,
               std::vector<double>& values) {
  thread_local Program program;
  values.resize(n);
  if (n == 0) return;
  program.compile(genome);
  program.eval_rows(in.data(), slots, n, values.data());
}

/// values_on() into a new vector.
std::vector<double> values_on(const Genome& genome, const std::vector<double>& in, size_t slots, size_t n) {
  std::vector<double> values;
  values_on(genome, in, slots, n, values);
  return values;
}

/// A new f64vector holding `values`: one Scheme allocation. Never raises.
SCM to_f64vector(const std::vector<double>& values) {
  const size_t n = values.size();
  SCM out = scm_make_f64vector(scm_from_size_t(n), scm_from_double(0.0));
  scm_t_array_handle handle;
  size_t len = 0;
  ssize_t inc = 1;
  double* elems = scm_f64vector_writable_elements(out, &handle, &len, &inc);
  for (size_t i = 0; i < n; ++i) elems[static_cast<ssize_t>(i) * inc] = values[i];
  scm_array_handle_release(&handle);
  return out;
}

/// Throws UsageError unless `cases` rows have `slots` values each (the genome's input count).
void require_width(const FitnessCasesBox& cases, size_t slots) {
  if (cases.slots != slots)
    throw UsageError("the fitness cases have " + std::to_string(cases.slots) + " input values per row; the genome's operator set has " +
                     std::to_string(slots) + " inputs");
}

/// An f64vector of `genome`'s values on ROWS: a <fitness-cases> (already packed) or `n`
/// checked Scheme rows, each with `slots` numbers. Called inside a guarded body.
SCM eval_rows(const Genome& genome, size_t slots, SCM rows, size_t n) {
  if (is_fitness_cases(rows)) {
    const FitnessCasesBox& cases = fitness_cases_of(rows);
    require_width(cases, slots);
    return to_f64vector(values_on(genome, cases.inputs, slots, cases.rows));
  }
  return to_f64vector(values_on(genome, pack_rows(rows, n, slots), slots, n));
}

/// The genome of DOF `dof` (a checked name) in `box`; throws UsageError naming the known DOFs.
const Genome& dof_genome(const ControllerBox& box, SCM dof) {
  // A symbol is first compared by identity with each DOF's interned name, which finds an
  // existing symbol without allocating (controller-abs-error asks once per individual, and
  // the name's copy as a std::string was a tenth of its glue); an uninterned symbol or a
  // string takes the comparison by text below.
  if (scm_is_symbol(dof))
    for (size_t i = 0; i < box.controller.dofs.size(); ++i) {
      const std::string& d = box.controller.dofs[i];
      if (scm_is_eq(dof, scm_from_utf8_symboln(d.data(), d.size()))) return box.controller.genomes[i];
    }
  const std::string name = to_string(dof);
  const auto& dofs = box.controller.dofs;
  for (size_t i = 0; i < dofs.size(); ++i)
    if (dofs[i] == name) return box.controller.genomes[i];
  std::string known;
  for (const auto& d : dofs) known += (known.empty() ? "" : " ") + d;
  throw UsageError("no DOF " + name + " in this controller; its DOFs: " + known);
}

/// (%genome-eval-rows G ROWS): an f64vector of G's values on each row of ROWS, a list or
/// vector of input lists or vectors (one number per input slot each), or a <fitness-cases>.
SCM prim_eval_rows(SCM g, SCM rows) {
  const char* subr = "genome-eval-rows";
  require(is_genome(g), g, 1, subr, "genome");
  const size_t n = is_fitness_cases(rows) ? 0 : require_rows(rows, 2, subr);
  return guarded(subr, [&] {
    const GenomeBox& box = genome_of(g);
    return eval_rows(box.genome, box.ops->inputs.size(), rows, n);
  });
}

/// (%controller-eval-rows C DOF ROWS): what (%genome-eval-rows (%controller-genome C DOF) ROWS)
/// returns, bit for bit, evaluated on the controller's own genome: no genome copy, no new
/// finalized <genome> per call (for fitness functions of expression tasks).
SCM prim_controller_eval_rows(SCM c, SCM dof, SCM rows) {
  const char* subr = "controller-eval-rows";
  require(is_controller(c), c, 1, subr, "controller");
  require(is_name(dof), dof, 2, subr, "DOF name");
  const size_t n = is_fitness_cases(rows) ? 0 : require_rows(rows, 3, subr);
  return guarded(subr, [&] {
    const ControllerBox& box = controller_of(c);
    return eval_rows(dof_genome(box, dof), box.ops->inputs.size(), rows, n);
  });
}

/// (%make-fitness-cases ROWS TARGETS): the checked rows packed once, with TARGETS (#f or one
/// real per row).
SCM prim_make_fitness_cases(SCM rows, SCM targets) {
  const char* subr = "make-fitness-cases";
  const size_t n = require_rows(rows, 1, subr);
  require(scm_is_false(targets) || is_real_sequence(targets), targets, 2, subr, "#f or list or vector of reals");
  return guarded(subr, [&] {
    if (n == 0) throw UsageError("no fitness cases: ROWS is empty");
    SCM first = scm_is_vector(rows) ? scm_c_vector_ref(rows, 0) : SCM_CAR(rows);
    FitnessCasesBox box;
    box.slots = scm_is_vector(first) ? scm_c_vector_length(first) : scm_to_size_t(scm_length(first));
    box.rows = n;
    box.inputs = pack_rows(rows, n, box.slots);
    if (scm_is_true(targets)) {
      box.targets = to_doubles(targets);
      if (box.targets.size() != n)
        throw UsageError(std::to_string(box.targets.size()) + " targets for " + std::to_string(n) + " rows");
      box.has_targets = true;
    }
    return wrap_fitness_cases(std::move(box));
  });
}

/// (%fitness-cases? X)
SCM prim_fitness_cases_p(SCM x) { return scm_from_bool(is_fitness_cases(x)); }

/// (%fitness-cases-count CASES): the number of rows.
SCM prim_fitness_cases_count(SCM cases) {
  require(is_fitness_cases(cases), cases, 1, "fitness-cases-count", "fitness-cases");
  return scm_from_size_t(fitness_cases_of(cases).rows);
}

/// (%controller-abs-error C DOF CASES HIT): two values, the sum of |value - target| over the
/// cases in row order (added one by one from 0.0, as a Scheme loop would) and the number of
/// cases with |value - target| <= HIT. The values are those of %controller-eval-rows.
SCM prim_controller_abs_error(SCM c, SCM dof, SCM cases, SCM hit) {
  const char* subr = "controller-abs-error";
  require(is_controller(c), c, 1, subr, "controller");
  require(is_name(dof), dof, 2, subr, "DOF name");
  require(is_fitness_cases(cases), cases, 3, subr, "fitness-cases");
  require(is_real(hit), hit, 4, subr, "real");
  return guarded(subr, [&] {
    const ControllerBox& box = controller_of(c);
    const FitnessCasesBox& fc = fitness_cases_of(cases);
    if (!fc.has_targets) throw UsageError("the fitness cases have no targets (make-fitness-cases #:targets)");
    const size_t slots = box.ops->inputs.size();
    require_width(fc, slots);
    thread_local std::vector<double> values;  // reused: no allocation per call
    values_on(dof_genome(box, dof), fc.inputs, slots, fc.rows, values);
    const double threshold = to_double(hit);
    double sum = 0.0;
    size_t hits = 0;
    for (size_t i = 0; i < fc.rows; ++i) {
      const double e = std::fabs(values[i] - fc.targets[i]);
      sum += e;
      if (e <= threshold) ++hits;
    }
    return scm_values(scm_list_2(scm_from_double(sum), scm_from_size_t(hits)));
  });
}

/// (%genome-simplify G)
SCM prim_simplify(SCM g) {
  require(is_genome(g), g, 1, "genome-simplify", "genome");
  return guarded("genome-simplify", [&] {
    const GenomeBox& box = genome_of(g);
    return wrap_genome(simplify(box.genome).genome, box.ops);
  });
}

/// (%genome-intron-share G)
SCM prim_intron_share(SCM g) {
  require(is_genome(g), g, 1, "genome-intron-share", "genome");
  return guarded("genome-intron-share", [&] { return scm_from_double(simplify(genome_of(g).genome).intron_share); });
}

/// (%genome-hash G)
SCM prim_hash(SCM g) {
  require(is_genome(g), g, 1, "genome-hash", "genome");
  return guarded("genome-hash", [&] { return scm_from_uint64(hash(genome_of(g).genome)); });
}

/// (%genome-nodes G): G's nodes in postfix order (the root last), for code generation: a
/// constant as its value (a flonum, bit for bit), an input as (input . SLOT), an application
/// as the primitive's name (a symbol; its arity gives the number of operands before it).
SCM prim_nodes(SCM g) {
  require(is_genome(g), g, 1, "genome-nodes", "genome");
  SCM input = scm_from_utf8_symbol("input");
  SCM out = SCM_EOL;
  const Genome& genome = genome_of(g).genome;
  for (size_t i = genome.nodes.size(); i-- > 0;) {
    const Node& n = genome.nodes[i];
    SCM item = SCM_BOOL_F;
    switch (n.kind) {
      case NodeKind::Const: item = scm_from_double(n.value); break;
      case NodeKind::Input: item = scm_cons(input, scm_from_uint16(n.slot)); break;
      case NodeKind::Apply:  // a wrapped genome is validated: its opcodes are in the registry
        item = scm_from_utf8_symbol(primitives()[static_cast<size_t>(n.op)].name.c_str());
        break;
    }
    out = scm_cons(item, out);
  }
  return out;
}

/// (%genome=? A B): same nodes over the same input names.
SCM prim_equal(SCM a, SCM b) {
  require(is_genome(a), a, 1, "genome=?", "genome");
  require(is_genome(b), b, 2, "genome=?", "genome");
  const GenomeBox& x = genome_of(a);
  const GenomeBox& y = genome_of(b);
  return scm_from_bool(x.genome == y.genome && x.ops->inputs == y.ops->inputs);
}

/// random-genome's #:method, one row per method.
enum class GrowMethod { Grow, Full, Ramped };
const SymbolName<GrowMethod> kGrowMethods[] = {
    {GrowMethod::Grow, "grow"}, {GrowMethod::Full, "full"}, {GrowMethod::Ramped, "ramped"}};

/// genome-mutate's #:kind, one row per kind.
enum class MutationKind { Point, Subtree };
const SymbolName<MutationKind> kMutationKinds[] = {{MutationKind::Point, "point"}, {MutationKind::Subtree, "subtree"}};

/// (%random-genome OPS SEED METHOD LIMIT-TYPE LIMIT INDEX)
SCM prim_random(SCM ops, SCM seed, SCM method, SCM limit_type, SCM limit, SCM index) {
  const char* subr = "random-genome";
  require(is_operator_set(ops), ops, 1, subr, "operator-set");
  require(is_u64(seed), seed, 2, subr, "non-negative exact integer");
  require(scm_is_symbol(method), method, 3, subr, "symbol");
  require(scm_is_symbol(limit_type), limit_type, 4, subr, "symbol");
  require(is_int_in(limit, 1, 1 << 20), limit, 5, subr, "positive exact integer");
  require(scm_is_false(index) || is_u64(index), index, 6, subr, "#f or non-negative exact integer");
  return guarded(subr, [&] {
    GrowMethod how;
    if (!value_of(kGrowMethods, to_string(method), &how))
      throw UsageError("#:method must be " + symbols_of(kGrowMethods) + ", not " + to_string(method));
    const SharedOps& set = operator_set_of(ops);
    const LimitType type = to_limit_type(limit_type);
    const int n = to_int(limit);
    Rng rng = experiment_rng(seed);
    switch (how) {
      case GrowMethod::Grow: return wrap_genome(grow(rng, *set, type, n), set);
      case GrowMethod::Full: return wrap_genome(full(rng, *set, type, n), set);
      case GrowMethod::Ramped: break;
    }
    const size_t i = scm_is_false(index) ? static_cast<size_t>(rng.below(1u << 20)) : static_cast<size_t>(to_u64(index));
    return wrap_genome(ramped(rng, *set, type, std::min(2, n), n, i), set);
  });
}

/// (%genome-crossover A B SEED INTERNAL-BIAS): two values.
SCM prim_crossover(SCM a, SCM b, SCM seed, SCM bias) {
  const char* subr = "genome-crossover";
  require(is_genome(a), a, 1, subr, "genome");
  require(is_genome(b), b, 2, subr, "genome");
  require(is_u64(seed), seed, 3, subr, "non-negative exact integer");
  require(is_real(bias), bias, 4, subr, "real");
  return guarded(subr, [&] {
    const GenomeBox& x = genome_of(a);
    const GenomeBox& y = genome_of(b);
    if (x.ops->inputs != y.ops->inputs) throw UsageError("the two genomes have different input names");
    Rng rng = experiment_rng(seed);
    auto children = crossover(rng, x.genome, y.genome, to_double(bias));
    return scm_values(scm_list_2(wrap_genome(std::move(children.first), x.ops), wrap_genome(std::move(children.second), y.ops)));
  });
}

/// (%genome-mutate G SEED KIND MAX-SUBTREE)
SCM prim_mutate(SCM g, SCM seed, SCM kind, SCM max_subtree) {
  const char* subr = "genome-mutate";
  require(is_genome(g), g, 1, subr, "genome");
  require(is_u64(seed), seed, 2, subr, "non-negative exact integer");
  require(scm_is_symbol(kind), kind, 3, subr, "symbol");
  require(is_int_in(max_subtree, 1, 1 << 20), max_subtree, 4, subr, "positive exact integer");
  return guarded(subr, [&] {
    MutationKind how;
    if (!value_of(kMutationKinds, to_string(kind), &how))
      throw UsageError("#:kind must be " + symbols_of(kMutationKinds) + ", not " + to_string(kind));
    const GenomeBox& box = genome_of(g);
    Rng rng = experiment_rng(seed);
    if (how == MutationKind::Point) return wrap_genome(point_mutation(rng, box.genome, *box.ops), box.ops);
    return wrap_genome(subtree_mutation(rng, box.genome, *box.ops, to_int(max_subtree)), box.ops);
  });
}

}  // namespace

bool is_genome(SCM x) { return is_instance(x, g_type); }

const GenomeBox& genome_of(SCM x) { return *static_cast<GenomeBox*>(scm_foreign_object_ref(x, 0)); }

SCM wrap_genome(Genome genome, SharedOps ops) {
  const size_t bytes = sizeof(GenomeBox) + genome.nodes.size() * sizeof(Node);
  auto* box = new GenomeBox{std::move(genome), std::move(ops)};
  scm_gc_register_allocation(bytes);  // lets the collector see the C++ heap it keeps alive
  return scm_make_foreign_object_1(g_type, box);
}

void init_genome_glue() {
  define_foreign_type(g_type, "genome", {"box"}, delete_box<GenomeBox>);
  define_foreign_type(g_cases_type, "fitness-cases", {"box"}, delete_box<FitnessCasesBox>);
  define_primitive("%string->genome", prim_read);
  define_primitive("%genome->string", prim_print);
  define_primitive("%genome?", prim_p);
  define_primitive("%genome-size", prim_size);
  define_primitive("%genome-depth", prim_depth);
  define_primitive("%genome-operators", prim_operators);
  define_primitive("%genome-eval", prim_eval);
  define_primitive("%genome-eval-rows", prim_eval_rows);
  define_primitive("%controller-eval-rows", prim_controller_eval_rows);
  define_primitive("%make-fitness-cases", prim_make_fitness_cases);
  define_primitive("%fitness-cases?", prim_fitness_cases_p);
  define_primitive("%fitness-cases-count", prim_fitness_cases_count);
  define_primitive("%controller-abs-error", prim_controller_abs_error);
  define_primitive("%genome-simplify", prim_simplify);
  define_primitive("%genome-intron-share", prim_intron_share);
  define_primitive("%genome-hash", prim_hash);
  define_primitive("%genome-nodes", prim_nodes);
  define_primitive("%genome=?", prim_equal);
  define_primitive("%random-genome", prim_random);
  define_primitive("%genome-crossover", prim_crossover);
  define_primitive("%genome-mutate", prim_mutate);
}

}  // namespace evo::guile
