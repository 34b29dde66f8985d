// scheme/population_glue.cpp: populations for the evolve loop of (evomotion evolve).
//
// A population is a Scheme vector of <controller>s sharing one operator set. Randomness comes
// only from streams named by (seed, generation, index, purpose) (interp's Rng::stream), so a
// population depends on nothing but its seed, generation and parents: this is what makes runs
// resumable bit for bit (docs/scheme.md, "Checkpoints").
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <unordered_set>

#include <sys/ioctl.h>
#include <unistd.h>

namespace evo::guile {
namespace {

/// BreedOptions from an alist of (KEY . VALUE), keys as interp's options table, each value
/// converted to a Datum by the one converter; validated once all are applied (one validation,
/// validate(BreedOptions)).
BreedOptions breed_options(SCM alist) {
  BreedOptions o;
  for (SCM s = alist; scm_is_pair(s); s = SCM_CDR(s)) {
    const std::string key = to_string(SCM_CAR(SCM_CAR(s)));
    apply_breed_option(o, key, to_datum("breeding option " + key, SCM_CDR(SCM_CAR(s))));
  }
  try {
    validate(o);
  } catch (const UsageError& e) {
    throw UsageError(std::string("breeding options: ") + e.what());
  }
  return o;
}

/// (%breed-option-table): ((KEY DEFAULT RECORDED DOC) ...) in table order, DEFAULT from
/// BreedOptions{}, RECORDED always, when-changed, with-islands or never (BreedOption::Recorded).
SCM prim_breed_option_table() {
  return guarded("breed-option-table", [&] {
    const BreedOptions defaults;
    SCM out = SCM_EOL;
    const auto rows = evo::breed_options();
    for (size_t i = rows.size(); i-- > 0;) {
      const BreedOption& r = rows[i];
      const char* recorded = r.recorded == BreedOption::Recorded::Always        ? "always"
                             : r.recorded == BreedOption::Recorded::WhenChanged ? "when-changed"
                             : r.recorded == BreedOption::Recorded::WithIslands ? "with-islands"
                                                                                : "never";
      out = scm_cons(scm_list_4(scm_from_utf8_symbol(r.key), datum_to_scm(r.write(defaults)), scm_from_utf8_symbol(recorded),
                                scm_from_utf8_string(r.doc)),
                     out);
    }
    return out;
  });
}

/// The vector of controllers for `cs`, all over `ops` for `creature`, views into one store.
/// Never raises.
SCM wrap_population(std::vector<Controller>& cs, const SharedOps& ops, const std::string& creature) {
  std::vector<ControllerBox> boxes(cs.size());
  for (size_t i = 0; i < cs.size(); ++i) {
    boxes[i].controller = std::move(cs[i]);
    boxes[i].ops = ops;
    boxes[i].creature = creature;
  }
  return wrap_controllers(std::move(boxes));
}

/// The scale of a residual generation 0's corrections (radians): (* 0.1 (sin TREE)).
constexpr double kResidualScale = 0.1;

/// Wraps genome T as (* kResidualScale (sin T)), in postfix: 0.1, T, sin, *.
void wrap_residual(Genome& g) {
  const uint32_t len = static_cast<uint32_t>(g.nodes.size());
  Node scale;
  scale.kind = NodeKind::Const;
  scale.value = kResidualScale;
  Node sine;
  sine.kind = NodeKind::Apply;
  sine.op = Op::Sin;
  sine.length = len + 1;
  Node times;
  times.kind = NodeKind::Apply;
  times.op = Op::Mul;
  times.length = len + 3;
  g.nodes.insert(g.nodes.begin(), scale);
  g.nodes.push_back(sine);
  g.nodes.push_back(times);
}

/// The body of %random-controllers and %random-residual-controllers (their arguments, checked
/// here under random-controllers' name); RESIDUAL wraps every genome (wrap_residual), drawn
/// within the limits less the wrapper's nodes or levels.
SCM random_population(SCM seed, SCM first, SCM count, SCM dofs, SCM ops, SCM creature, SCM options, bool residual) {
  const char* subr = "random-controllers";
  require(is_u64(seed), seed, 1, subr, "non-negative integer");
  require(is_int_in(first, 0, 1 << 30), first, 2, subr, "index");
  require(is_int_in(count, 0, 1 << 24), count, 3, subr, "count");
  require(is_list_of(dofs, is_name), dofs, 4, subr, "list of DOF names");
  require(is_operator_set(ops), ops, 5, subr, "operator-set");
  require(is_name(creature), creature, 6, subr, "creature name");
  require(is_list_of(options, is_symbol_entry), options, 7, subr, "alist of options");
  return guarded(subr, [&] {
    Profile* prof = active_profile();
    const ScopedSeconds timer(prof ? &prof->breed_seconds : nullptr);
    const BreedOptions o = breed_options(options);
    const std::vector<std::string> names = to_strings(dofs);
    const SharedOps& set = operator_set_of(ops);
    Limits limits = o.limits;
    int min_depth = o.init_min, max_depth = o.init_max;
    if (residual) {
      if (!set->has(Op::Mul) || !set->has(Op::Sin))
        throw UsageError("a residual task's generation 0 wraps each tree as (* 0.1 (sin TREE)): its operator set needs * and sin");
      limits.max -= limits.type == LimitType::Size ? 3 : 2;
      if (limits.max < 1)
        throw UsageError("a residual task's generation 0 wraps each tree as (* 0.1 (sin TREE)): the size limit leaves it no room");
      if (limits.type == LimitType::Depth) max_depth = std::min(max_depth, limits.max);
      min_depth = std::min(min_depth, max_depth);
    }
    std::vector<Controller> cs;
    const int n = to_int(count);
    const size_t from = static_cast<size_t>(to_int(first));
    for (int k = 0; k < n; ++k) {
      const size_t i = from + static_cast<size_t>(k);
      Rng rng = Rng::stream(to_u64(seed), 0, i, Purpose::Init);
      Controller c = random_controller(rng, names, *set, limits, i, min_depth, max_depth);
      if (residual)
        for (Genome& g : c.genomes) wrap_residual(g);
      cs.push_back(std::move(c));
    }
    return wrap_population(cs, set, to_string(creature));
  });
}

/// (%random-controllers SEED FIRST COUNT DOFS OPS CREATURE OPTIONS): individuals FIRST ..
/// FIRST+COUNT-1 of generation 0, each from Rng::stream(SEED, 0, i, Init), by ramped
/// half-and-half over depths [init-min, init-max] within the limits.
SCM prim_random_controllers(SCM seed, SCM first, SCM count, SCM dofs, SCM ops, SCM creature, SCM options) {
  return random_population(seed, first, count, dofs, ops, creature, options, false);
}

/// (%random-residual-controllers SEED FIRST COUNT DOFS OPS CREATURE OPTIONS): as
/// %random-controllers, for a task under residual control: each DOF's genome is a random tree
/// T drawn as %random-controllers draws it (the same stream) within the limits less the
/// wrapper's 3 nodes (size limit) or 2 levels (depth limit), then wrapped as (* 0.1 (sin T)),
/// a correction within 0.1 rad of the clip's angle. OPS must hold * and sin (UsageError).
SCM prim_random_residual_controllers(SCM seed, SCM first, SCM count, SCM dofs, SCM ops, SCM creature, SCM options) {
  return random_population(seed, first, count, dofs, ops, creature, options, true);
}

/// (%check-breed-options OPTIONS): #t if the alist OPTIONS (as %breed takes them) converts and
/// passes validate(BreedOptions); else the usage error breeding would raise ("breeding
/// options: ..."), before any breeding. The one check of the ranges evolve's options and run
/// edits must keep.
SCM prim_check_breed_options(SCM options) {
  const char* subr = "check-breed-options";
  require(is_list_of(options, is_symbol_entry), options, 1, subr, "alist of options");
  return guarded(subr, [&] {
    breed_options(options);
    return SCM_BOOL_T;
  });
}

/// (%breed SEED GENERATION POP FITNESS OPTIONS): two values, the next population (a vector)
/// and the breeding counts as an alist. FITNESS is a vector of reals (NaN and -inf worst).
SCM prim_breed(SCM seed, SCM generation, SCM pop, SCM fitness, SCM options) {
  const char* subr = "breed";
  require(is_u64(seed), seed, 1, subr, "non-negative integer");
  require(is_u64(generation), generation, 2, subr, "non-negative integer");
  require(scm_is_vector(pop) && scm_c_vector_length(pop) > 0, pop, 3, subr, "non-empty vector of controllers");
  const size_t n = scm_c_vector_length(pop);
  for (size_t i = 0; i < n; ++i) require(is_controller(scm_c_vector_ref(pop, i)), pop, 3, subr, "vector of controllers");
  require(scm_is_vector(fitness) && scm_c_vector_length(fitness) == n && is_real_sequence(fitness), fitness, 4, subr,
          "vector of reals, one per individual");
  require(is_list_of(options, is_symbol_entry), options, 5, subr, "alist of options");
  return guarded(subr, [&] {
    Profile* prof = active_profile();
    const ScopedSeconds timer(prof ? &prof->breed_seconds : nullptr);
    const BreedOptions o = breed_options(options);
    const ControllerBox& first = controller_of(scm_c_vector_ref(pop, 0));
    std::vector<const Controller*> parents(n);  // read in place: POP keeps them alive
    for (size_t i = 0; i < n; ++i) {
      const ControllerBox& b = controller_of(scm_c_vector_ref(pop, i));
      if (b.ops != first.ops && !same_operator_set(*b.ops, *first.ops))
        throw UsageError("individual " + std::to_string(i) + " has another operator set than individual 0");
      parents[i] = &b.controller;
    }
    std::vector<double> f = to_doubles(fitness);
    BreedStats stats;
    std::vector<Controller> next = breed_from(to_u64(seed), to_u64(generation), parents, f, *first.ops, o, &stats);
    SCM out = wrap_population(next, first.ops, first.creature);
    auto entry = [](const char* k, size_t v) { return scm_cons(scm_from_utf8_symbol(k), scm_from_size_t(v)); };
    SCM counts = scm_list_5(entry("crossovers", stats.crossovers), entry("reproductions", stats.reproductions),
                            entry("mutations", stats.mutations), entry("oversize-koza", stats.oversize_koza),
                            entry("oversize-regenerated", stats.oversize_regenerated));
    // Lineage: one #(OP PARENT-A PARENT-B POINT SUBTREE KOZA REGENERATED) per child, OP elite,
    // reproduction or crossover, a missing parent -1.

    // Each op's symbol is interned once per call, not once per child.
    SCM op_symbols[std::size(kBreedOpNames)];
    for (size_t k = 0; k < std::size(kBreedOpNames); ++k) op_symbols[k] = scm_from_utf8_symbol(kBreedOpNames[k].name);
    auto op_symbol = [&](BreedOp op) {
      for (size_t k = 0; k < std::size(kBreedOpNames); ++k)
        if (kBreedOpNames[k].value == op) return op_symbols[k];
      return scm_from_utf8_symbol("");
    };
    SCM origins = scm_c_make_vector(n, SCM_BOOL_F);
    for (size_t i = 0; i < n; ++i) {
      const Origin& o = stats.origins[i];
      SCM v = scm_c_make_vector(7, SCM_BOOL_F);
      scm_c_vector_set_x(v, 0, op_symbol(o.op));
      scm_c_vector_set_x(v, 1, scm_from_int64(o.parents[0]));
      scm_c_vector_set_x(v, 2, scm_from_int64(o.parents[1]));
      scm_c_vector_set_x(v, 3, scm_from_uint32(o.point_mutations));
      scm_c_vector_set_x(v, 4, scm_from_uint32(o.subtree_mutations));
      scm_c_vector_set_x(v, 5, scm_from_uint32(o.koza));
      scm_c_vector_set_x(v, 6, scm_from_uint32(o.regenerated));
      scm_c_vector_set_x(origins, i, v);
    }
    return scm_values(scm_list_3(out, counts, origins));
  });
}

/// (%breed-child SEED T POP FITNESS OPTIONS): child T of an asynchronous steady-state run
/// (interp's breed_child) bred from the vector POP with the vector FITNESS.
SCM prim_breed_child(SCM seed, SCM t, SCM pop, SCM fitness, SCM options) {
  const char* subr = "breed-child";
  require(is_u64(seed), seed, 1, subr, "non-negative integer");
  require(is_u64(t), t, 2, subr, "non-negative integer");
  require(scm_is_vector(pop) && scm_c_vector_length(pop) > 0, pop, 3, subr, "non-empty vector of controllers");
  const size_t n = scm_c_vector_length(pop);
  for (size_t i = 0; i < n; ++i) require(is_controller(scm_c_vector_ref(pop, i)), pop, 3, subr, "vector of controllers");
  require(scm_is_vector(fitness) && scm_c_vector_length(fitness) == n && is_real_sequence(fitness), fitness, 4, subr,
          "vector of reals, one per individual");
  require(is_list_of(options, is_symbol_entry), options, 5, subr, "alist of options");
  return guarded(subr, [&] {
    Profile* prof = active_profile();
    const ScopedSeconds timer(prof ? &prof->breed_seconds : nullptr);
    const BreedOptions o = breed_options(options);
    const ControllerBox& first = controller_of(scm_c_vector_ref(pop, 0));
    std::vector<const Controller*> parents(n);
    for (size_t i = 0; i < n; ++i) {
      const ControllerBox& b = controller_of(scm_c_vector_ref(pop, i));
      if (b.ops != first.ops && !same_operator_set(*b.ops, *first.ops))
        throw UsageError("individual " + std::to_string(i) + " has another operator set than individual 0");
      parents[i] = &b.controller;
    }
    std::vector<Controller> child;
    child.push_back(breed_child(to_u64(seed), to_u64(t), parents, to_doubles(fitness), *first.ops, o));
    return scm_c_vector_ref(wrap_population(child, first.ops, first.creature), 0);
  });
}

/// (%steady-replacement FITNESS F): the slot of the vector FITNESS a steady-state child of
/// fitness F replaces (interp's steady_replacement: the worst, ties to the higher slot), or #f
/// when F is worse than every individual.
SCM prim_steady_replacement(SCM fitness, SCM f) {
  const char* subr = "steady-replacement";
  require(scm_is_vector(fitness) && scm_c_vector_length(fitness) > 0 && is_real_sequence(fitness), fitness, 1, subr,
          "non-empty vector of reals");
  require(scm_is_real(f), f, 2, subr, "real");
  return guarded(subr, [&] {
    const size_t slot = steady_replacement(to_doubles(fitness), scm_to_double(f));
    return slot == static_cast<size_t>(-1) ? SCM_BOOL_F : scm_from_size_t(slot);
  });
}

/// (%string->controller TEXT OPS FILE): a controller from .gp text, over the operator set OPS
/// (the text's operators and constants must agree with it). FILE names the text in errors.
SCM prim_string_controller(SCM text, SCM ops, SCM file) {
  const char* subr = "string->controller";
  require(scm_is_string(text), text, 1, subr, "string");
  require(is_operator_set(ops), ops, 2, subr, "operator-set");
  require(scm_is_string(file), file, 3, subr, "string");
  return guarded(subr, [&] {
    const SharedOps& set = operator_set_of(ops);
    ReadOptions opt;
    opt.file = to_string(file);
    ControllerFile f = read_controller_file(to_string(text), [&](const std::string&) { return set->inputs; }, opt);
    OperatorSet declared = file_operator_set(f, set->inputs);
    declared.const_share = set->const_share;
    declared.terminals = set->terminals;
    if (!same_operator_set(declared, *set))
      throw UsageError(opt.file + ": the controller's operators or constants differ from the task's operator set");
    ControllerBox box;
    box.controller = std::move(f.controller);
    box.ops = set;
    box.creature = figure_name(f.creature);  // an old checkpoint's NAME+balance: NAME
    box.meta = std::move(f.meta);
    return wrap_controller(std::move(box));
  });
}

/// (%controller-size C): the total number of nodes over its genomes.
SCM prim_controller_size(SCM c) {
  require(is_controller(c), c, 1, "controller-size", "controller");
  size_t n = 0;
  for (const auto& g : controller_of(c).controller.genomes) n += g.size();
  return scm_from_size_t(n);
}

/// (%terminal-columns FD): the width in columns of the terminal on file descriptor FD, or #f
/// when FD is not a terminal or the terminal does not say (TIOCGWINSZ).
SCM prim_terminal_columns(SCM fd) {
  require(is_int_in(fd, 0, 1 << 20), fd, 1, "terminal-columns", "file descriptor");
  struct winsize w {};
  const int n = scm_to_int(fd);
  if (!isatty(n) || ioctl(n, TIOCGWINSZ, &w) != 0 || w.ws_col == 0) return SCM_BOOL_F;
  return scm_from_int(w.ws_col);
}

/// (%write-file-atomic PATH TEXT)
SCM prim_write_file_atomic(SCM path, SCM text) {
  require(scm_is_string(path), path, 1, "write-file-atomic", "string");
  require(scm_is_string(text), text, 2, "write-file-atomic", "string");
  return guarded("write-file-atomic", [&] {
    write_file_atomic(to_string(path), to_string(text));
    return SCM_UNSPECIFIED;
  });
}

/// (%read-file PATH): the text of PATH as every evomotion reader reads a file (read_file: a
/// regular file of at most 256 MiB, a FIFO or device refused at once, naming PATH), decoded as
/// UTF-8. Errors are evomotion-errors of read-file; read-text-file names the public procedure.
SCM prim_read_file(SCM path) {
  require(scm_is_string(path), path, 1, "read-file", "string");
  return guarded("read-file", [&] { return make_string(read_file(to_string(path))); });
}

/// (%text-checksum TEXT): the FNV-1a 64 hash of TEXT's UTF-8 bytes as 16 hex digits (the
/// checksum a checkpoint carries of its own text).
SCM prim_text_checksum(SCM text) {
  require(scm_is_string(text), text, 1, "text-checksum", "string");
  return guarded("text-checksum", [&] {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : to_string(text)) {
      h ^= c;
      h *= 0x100000001b3ULL;
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    return make_string(hex);
  });
}

/// (%operator-set-with-constant-share OPS SHARE): OPS with another chance that a terminal is
/// a constant (0: inputs only, as in Koza's symbolic regression).
SCM prim_with_share(SCM ops, SCM share) {
  require(is_operator_set(ops), ops, 1, "operator-set-with-constant-share", "operator-set");
  require(is_real(share), share, 2, "operator-set-with-constant-share", "real in [0, 1]");
  return guarded("operator-set-with-constant-share", [&] {
    const double s = to_double(share);
    if (!(s >= 0.0 && s <= 1.0)) throw UsageError("the constant share must be in [0, 1]");
    OperatorSet set = *operator_set_of(ops);
    set.const_share = s;
    return wrap_operator_set(std::make_shared<const OperatorSet>(std::move(set)));
  });
}

/// (%operator-set-with-terminals OPS NAMES): OPS drawing only the inputs NAMES (canonical
/// strings, each one of OPS's inputs) in generation and mutation; '() draws every input.
SCM prim_with_terminals(SCM ops, SCM names) {
  const char* subr = "operator-set-with-terminals";
  require(is_operator_set(ops), ops, 1, subr, "operator-set");
  require(is_list_of(names, is_name), names, 2, subr, "list of input names");
  return guarded(subr, [&] {
    OperatorSet set = *operator_set_of(ops);
    set.terminals.clear();
    for (const std::string& name : to_strings(names)) {
      const int slot = set.input_index(name);
      if (slot < 0) throw UsageError("terminal '" + name + "' is not one of the operator set's inputs");
      set.terminals.push_back(static_cast<uint16_t>(slot));
    }
    std::sort(set.terminals.begin(), set.terminals.end());
    if (std::adjacent_find(set.terminals.begin(), set.terminals.end()) != set.terminals.end())
      throw UsageError("a terminal is given twice");
    return wrap_operator_set(std::make_shared<const OperatorSet>(std::move(set)));
  });
}

/// (%operator-set-terminals OPS): the input names OPS draws, as canonical strings.
SCM prim_terminals(SCM ops) {
  require(is_operator_set(ops), ops, 1, "operator-set-terminals", "operator-set");
  return guarded("operator-set-terminals", [&] {
    const OperatorSet& set = *operator_set_of(ops);
    std::vector<std::string> names;
    for (size_t k = 0; k < set.drawn_count(); ++k) names.push_back(set.inputs[set.drawn_slot(k)]);
    return make_string_list(names);
  });
}

/// True for a finite flonum (an inexact real that is not an infinity or NaN).
bool is_finite_flonum(SCM x) { return SCM_REALP(x) && std::isfinite(SCM_REAL_VALUE(x)); }

/// (%sort-fitness VALUES): the list VALUES of finite flonums sorted ascending, stably:
/// exactly (sort VALUES <), without a Scheme call per comparison.
SCM prim_sort_fitness(SCM values) {
  require(is_list_of(values, is_finite_flonum), values, 1, "sort-fitness", "list of finite inexact reals");
  return guarded("sort-fitness", [&] {
    std::vector<double> v;
    for (SCM s = values; scm_is_pair(s); s = SCM_CDR(s)) v.push_back(SCM_REAL_VALUE(SCM_CAR(s)));
    std::stable_sort(v.begin(), v.end());  // operator<, as Scheme's <; equal values keep their order
    SCM out = SCM_EOL;
    for (auto it = v.rbegin(); it != v.rend(); ++it) out = scm_cons(scm_from_double(*it), out);
    return out;
  });
}

/// (%fitness-mean-median FITNESS): three values over the valid entries of the vector FITNESS
/// (finite reals): their number N, their mean and their median, each exactly what
/// generation-entry computed from (sort-fitness VALID): the sum in ascending order from the
/// smallest, (/ SUM N), the middle value or (/ (+ A B) 2) of the two middle ones; or #f when
/// some valid entry is not a flonum (the caller computes them in Scheme) or none is valid.
SCM prim_fitness_mean_median(SCM fitness) {
  require(scm_is_vector(fitness), fitness, 1, "fitness-mean-median", "vector");
  return guarded("fitness-mean-median", [&] {
    thread_local std::vector<double> v;  // reused: once per generation
    v.clear();
    const size_t n = scm_c_vector_length(fitness);
    for (size_t i = 0; i < n; ++i) {
      SCM f = scm_c_vector_ref(fitness, i);
      if (SCM_REALP(f)) {
        if (std::isfinite(SCM_REAL_VALUE(f))) v.push_back(SCM_REAL_VALUE(f));
      } else if (scm_is_real(f)) {
        return SCM_BOOL_F;  // an exact or other real: Scheme's arithmetic
      }
    }
    if (v.empty()) return SCM_BOOL_F;
    std::stable_sort(v.begin(), v.end());  // as %sort-fitness
    double sum = v[0];
    for (size_t i = 1; i < v.size(); ++i) sum += v[i];
    const size_t k = v.size();
    const double median = k % 2 ? v[k / 2] : (v[k / 2 - 1] + v[k / 2]) / 2.0;
    return scm_values(scm_list_3(scm_from_size_t(k), scm_from_double(sum / static_cast<double>(k)), scm_from_double(median)));
  });
}

/// (%controllers-distinct-count POP): the number of distinct controller hashes in the vector POP.
SCM prim_distinct_count(SCM pop) {
  const char* subr = "controllers-distinct-count";
  require(scm_is_vector(pop), pop, 1, subr, "vector of controllers");
  const size_t n = scm_c_vector_length(pop);
  for (size_t i = 0; i < n; ++i) require(is_controller(scm_c_vector_ref(pop, i)), pop, 1, subr, "vector of controllers");
  return guarded(subr, [&] {
    std::unordered_set<uint64_t> seen;
    seen.reserve(n);
    for (size_t i = 0; i < n; ++i) seen.insert(hash(controller_of(scm_c_vector_ref(pop, i)).controller));
    return scm_from_size_t(seen.size());
  });
}

}  // namespace

void init_population_glue() {
  define_primitive("%sort-fitness", prim_sort_fitness);
  define_primitive("%controllers-distinct-count", prim_distinct_count);
  define_primitive("%fitness-mean-median", prim_fitness_mean_median);
  define_primitive("%random-controllers", prim_random_controllers);
  define_primitive("%random-residual-controllers", prim_random_residual_controllers);
  define_primitive("%breed-option-table", prim_breed_option_table);
  define_primitive("%breed", prim_breed);
  define_primitive("%breed-child", prim_breed_child);
  define_primitive("%steady-replacement", prim_steady_replacement);
  define_primitive("%check-breed-options", prim_check_breed_options);
  define_primitive("%string->controller", prim_string_controller);
  define_primitive("%controller-size", prim_controller_size);
  define_primitive("%write-file-atomic", prim_write_file_atomic);
  define_primitive("%terminal-columns", prim_terminal_columns);
  define_primitive("%read-file", prim_read_file);
  define_primitive("%text-checksum", prim_text_checksum);
  define_primitive("%operator-set-with-constant-share", prim_with_share);
  define_primitive("%operator-set-with-terminals", prim_with_terminals);
  define_primitive("%operator-set-terminals", prim_terminals);
}

}  // namespace evo::guile
