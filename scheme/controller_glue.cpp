// scheme/controller_glue.cpp: the <controller> foreign object, .gp files, and its primitives.
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"
#include "sim/creature_spec.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

namespace evo::guile {
namespace {

// A <controller> is a view without a finalizer: slot 0 points at its ControllerBox, slot 1
// holds the finalized controller-store object that owns the box (a struct's slots are
// scanned by the collector, so the view keeps its store alive). One store holds a whole bred
// population: one finalizer and one scm_gc_register_allocation per generation, not 500.
SCM g_type = SCM_BOOL_F;        ///< <controller>: slots (box store), no finalizer
SCM g_store_type = SCM_BOOL_F;  ///< controller-store: slot (ControllerStore*), finalized

/// The boxes of one store, never resized once wrapped (views point into it).
struct ControllerStore {
  std::vector<ControllerBox> boxes;
};


/// True for (KEY . VALUE-TEXT) with a name key and a string value: a prepared meta entry.
bool is_meta_entry(SCM x) { return scm_is_pair(x) && is_name(SCM_CAR(x)) && scm_is_string(SCM_CDR(x)); }

/// The (key, text) pairs of a checked meta list.
std::vector<std::pair<std::string, std::string>> to_meta(SCM list) {
  std::vector<std::pair<std::string, std::string>> out;
  for (; scm_is_pair(list); list = SCM_CDR(list))
    out.emplace_back(to_string(SCM_CAR(SCM_CAR(list))), to_string(SCM_CDR(SCM_CAR(list))));
  return out;
}

/// The index of `dof` in `c`; throws UsageError naming the known DOFs.
size_t dof_index(const Controller& c, const std::string& dof) {
  for (size_t i = 0; i < c.dofs.size(); ++i)
    if (c.dofs[i] == dof) return i;
  std::string known;
  for (const auto& d : c.dofs) known += (known.empty() ? "" : " ") + d;
  throw UsageError("no DOF " + dof + " in this controller; its DOFs: " + known);
}

/// The ControllerFile that writes `box`.
ControllerFile file_of(const ControllerBox& box) {
  ControllerFile f;
  f.creature = box.creature;
  if (box.creature != "expression") f.sensors = sensors_for_inputs(box.creature, box.ops->inputs);
  for (Op op : box.ops->ops) f.operators.push_back(primitive(op).name);
  f.const_min = box.ops->const_min;
  f.const_max = box.ops->const_max;
  f.controller = box.controller;
  f.meta = box.meta;
  return f;
}

/// Throws UsageError unless `g` can be a genome of a controller over `ops`.
void require_compatible(const GenomeBox& g, const OperatorSet& ops, const std::string& dof) {
  if (g.ops->inputs != ops.inputs)
    throw UsageError("the genome for DOF " + dof + " has other input names than the controller's operator set");
  for (const Node& n : g.genome.nodes)
    if (n.kind == NodeKind::Apply && !ops.has(n.op))
      throw UsageError("the genome for DOF " + dof + " uses " + primitive(n.op).name +
                       ", which is not in the controller's operator set");
}

/// The list of `names`, space separated.
std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : " ") + n;
  return s;
}

/// (%make-controller DOFS GENOMES CREATURE META)
SCM prim_make(SCM dofs, SCM genomes, SCM creature, SCM meta) {
  const char* subr = "make-controller";
  require(is_list_of(dofs, is_name), dofs, 1, subr, "list of DOF names");
  require(is_list_of(genomes, is_genome), genomes, 2, subr, "list of genomes");
  require(scm_is_false(creature) || is_name(creature), creature, 3, subr, "#f or creature name");
  require(is_list_of(meta, is_meta_entry), meta, 4, subr, "list of (KEY . TEXT) pairs");
  return guarded(subr, [&] {
    ControllerBox box;
    box.controller.dofs = to_strings(dofs);
    if (box.controller.dofs.empty()) throw UsageError("a controller needs at least one DOF");
    std::set<std::string> seen;
    for (const auto& d : box.controller.dofs)
      if (!seen.insert(d).second) throw UsageError("DOF " + d + " is given twice");
    size_t i = 0;
    for (SCM g = genomes; scm_is_pair(g); g = SCM_CDR(g), ++i) {
      const GenomeBox& gb = genome_of(SCM_CAR(g));
      if (!box.ops) box.ops = gb.ops;
      else if (!same_operator_set(*gb.ops, *box.ops))
        throw UsageError("the genome for DOF " + box.controller.dofs[i] +
                         " has another operator set than the first genome; a controller has one operator set");
      box.controller.genomes.push_back(gb.genome);
    }
    if (box.controller.genomes.size() != box.controller.dofs.size())
      throw UsageError(std::to_string(box.controller.dofs.size()) + " DOF names but " +
                       std::to_string(box.controller.genomes.size()) + " genomes");
    for (const auto& d : box.controller.dofs)
      if (!is_name_text(d))
        throw UsageError("DOF " + quoted_name(d) + " cannot be written to a .gp file and read back (a name must be " +
                         kNameRule + ")");
    if (scm_is_false(creature)) {
      // No #:creature: the registered creature with exactly these DOFs ('sims first).
      std::vector<std::string> known = known_creatures();
      std::stable_partition(known.begin(), known.end(), [](const std::string& n) { return n == "sims"; });
      for (const std::string& n : known)
        if (registered_creature(n).dof_names() == box.controller.dofs) {
          box.creature = n;
          break;
        }
      if (box.creature.empty())
        throw UsageError("no registered creature has the DOFs " + joined(box.controller.dofs) +
                         "; give #:creature (the creature's name, or 'expression for a controller of any DOFs)");
    } else {
      box.creature = figure_name(to_string(creature));  // an old NAME+balance: NAME
    }
    // Refuse at the start a controller naming a creature the registry does not know: its .gp
    // file would name an unknown creature ('expression, the marker of expression tasks, whose
    // files are read with #:inputs, is accepted).
    if (box.creature != "expression") (void)creature_inputs(box.creature);  // throws if unknown
    // Refuse what its .gp file could not hold or read back (issue 35): a DOF name outside the
    // one name rule, and for a registered creature other DOFs than the creature's, in its order
    // (read-controller checks a file's DOFs against its creature).
    if (box.creature != "expression") {
      const std::vector<std::string> want = registered_creature(box.creature).dof_names();
      if (box.controller.dofs != want)
        throw UsageError("a controller of creature " + box.creature + " has its DOFs, in its order (" + joined(want) +
                         "), not " + joined(box.controller.dofs) +
                         "; its .gp file would not read back (make one of other DOFs with #:creature 'expression)");
    }
    box.meta = to_meta(meta);
    return wrap_controller(std::move(box));
  });
}

/// (%read-controller FILE RESOLVER DOFS): RESOLVER is #f (the creature registry), a list of input
/// names, or a procedure from a creature name (a symbol) to a list of input names; DOFS is #f
/// (check against the registered creature the file names, if any) or the DOF names to check.

/// Throws a ParseError, positioned in `file`, unless the controller's DOFs are exactly the
/// creature's, in its order: an unknown or repeated-out-of-order DOF at its name, a missing one
/// at the (controller form. The creature's DOFs are `given` (a creature the caller named, any
/// figure, registered or not) or else those of the registered creature the file names; with
/// neither nothing is checked.
void check_file_dofs(const std::string& file, std::string_view text, const ControllerFile& f,
                     const std::optional<std::vector<std::string>>& given) {
  std::vector<std::string> want;
  if (given) {
    want = *given;
  } else {
    if (!is_known_creature(f.creature)) return;
    want = registered_creature(f.creature).dof_names();
  }
  const std::vector<std::string>& have = f.controller.dofs;
  if (have == want) return;
  ReadOptions opt;
  opt.file = file;
  const std::vector<Datum> data = read_data(text, opt);
  int top_line = 1, top_column = 1;
  std::vector<const Datum*> names;  // the NAME datum of each (dof NAME ...), in file order
  if (!data.empty()) {
    top_line = data[0].line;
    top_column = data[0].column;
    for (const Datum& d : data[0].items)
      if (d.kind == Datum::Kind::List && d.items.size() >= 2 && d.items[0].kind == Datum::Kind::Symbol &&
          d.items[0].text == "dof")
        names.push_back(&d.items[1]);
  }
  const std::string dofs = "creature " + f.creature + " has the DOFs " + joined(want);
  for (size_t i = 0; i < have.size(); ++i)
    if (std::find(want.begin(), want.end(), have[i]) == want.end()) {
      const int line = i < names.size() ? names[i]->line : top_line;
      const int column = i < names.size() ? names[i]->column : top_column;
      throw ParseError(file, line, column, "unknown DOF " + have[i] + ": " + dofs);
    }
  std::vector<std::string> missing;
  for (const std::string& w : want)
    if (std::find(have.begin(), have.end(), w) == have.end()) missing.push_back(w);
  if (!missing.empty())
    throw ParseError(file, top_line, top_column,
                     "missing (dof " + missing.front() + " ...)" +
                         (missing.size() > 1 ? " and " + std::to_string(missing.size() - 1) + " more (" +
                                                   joined(std::vector<std::string>(missing.begin() + 1, missing.end())) + ")"
                                             : std::string()) +
                         ": " + dofs + ", one genome each");
  for (size_t i = 0; i < have.size(); ++i)
    if (have[i] != want[i]) {
      const int line = i < names.size() ? names[i]->line : top_line;
      const int column = i < names.size() ? names[i]->column : top_column;
      throw ParseError(file, line, column, "DOF " + have[i] + " is out of order: expected " + want[i] + " here; " +
                                               dofs + ", in this order");
    }
}

/// The (creature ...) datum of a .gp text's (meta ... (creature-form (creature ...))) entry,
/// or none (none there, or text the controller reader will refuse with its own error).
std::optional<Datum> file_creature_form(std::string_view text, const std::string& file) {
  std::vector<Datum> data;
  ReadOptions opt;
  opt.file = file;
  try {
    data = read_data(text, opt);
  } catch (const ParseError&) {
    return std::nullopt;
  }
  if (data.empty() || data[0].kind != Datum::Kind::List) return std::nullopt;
  for (const Datum& form : data[0].items) {
    if (form.kind != Datum::Kind::List || form.items.empty() || !form.items[0].is_symbol("meta")) continue;
    for (const Datum& e : form.items)
      if (e.kind == Datum::Kind::List && e.items.size() == 2 && e.items[0].is_symbol("creature-form") &&
          e.items[1].kind == Datum::Kind::List)
        return e.items[1];
  }
  return std::nullopt;
}

SCM prim_read(SCM path, SCM resolver, SCM dofs) {
  const char* subr = "read-controller";
  require(scm_is_string(path), path, 1, subr, "string");
  require(scm_is_false(resolver) || is_list_of(resolver, is_name) || is_procedure(resolver), resolver, 2, subr,
          "#f, list of input names or procedure");
  require(scm_is_false(dofs) || is_list_of(dofs, is_name), dofs, 3, subr, "#f or list of DOF names");
  return guarded(subr, [&](Frame& frame) {
    const std::string file = to_string(path);
    const std::string text = read_file(file);
    std::optional<std::vector<std::string>> resolved;  // the resolver runs once; its answer is reused
    FigureInputResolver inputs_for = [&](const std::string& creature, const std::optional<std::vector<std::string>>& sensors) {
      if (scm_is_false(resolver)) {
        // The file's figure, (meta ... (creature-form (creature NAME ...))), if it carries one:
        // it was written with the sensor groups the controller reads.
        const bool known = is_known_creature(creature);
        const std::optional<Datum> form = known && sensors ? std::nullopt : file_creature_form(text, file);
        std::optional<sim::CreatureDef> carried;
        if (form) {
          carried = figure_of(sim::creature_from_datum(*form, file));
          if (carried->name != sim::legacy_figure_name(creature, nullptr))
            throw ParseError(file, form->line, form->column,
                             "the file's creature-form is creature " + carried->name + ", but its (creature NAME) is " + creature);
        }
        if (!known) {
          // A file that carries its figure stands alone: the figure is registered from it
          // (docs/sim.md, "Files that stand alone").
          if (carried) {
            register_creature(*carried);
          } else {
            const std::vector<std::string> known = known_creatures();
            std::string names;
            for (const auto& n : known) names += (names.empty() ? "" : " ") + n;
            throw UsageError("known creatures: " + names +
                             "; the file does not carry its figure (no (creature-form ...) in its meta: written before "
                             "2026-12-25 or by hand): build the figure first (bvh->creature, deepmimic->creature, "
                             "read-creature) or pass #:creature");
          }
        }
        // Its sensor groups: the (sensors ...) form; else those of the figure it carries (a file
        // of before the form); else the figure's own (an old NAME+balance: NAME's and balance).
        if (sensors) resolved = figure_inputs(creature, sensors);
        else if (carried) resolved = figure_inputs(creature, sim::sensor_group_names(*carried));
        else resolved = creature_inputs(creature);
      } else if (!is_procedure(resolver)) {
        resolved = to_strings(resolver);
      } else {
        SCM answer = frame.call(resolver, scm_list_1(make_symbol(creature)));
        if (!is_list_of(answer, is_name))
          throw UsageError("the #:inputs procedure must return a list of input names for creature " + creature);
        resolved = to_strings(answer);
      }
      return *resolved;
    };
    ReadOptions opt;
    opt.file = file;
    ControllerFile f = read_controller_file(text, inputs_for, opt);
    check_file_dofs(file, text, f,
                    scm_is_false(dofs) ? std::nullopt : std::optional<std::vector<std::string>>(to_strings(dofs)));
    ControllerBox box;
    box.ops = std::make_shared<const OperatorSet>(file_operator_set(f, resolved.value_or(std::vector<std::string>{})));
    box.controller = std::move(f.controller);
    box.creature = figure_name(f.creature);
    box.meta = std::move(f.meta);
    return wrap_controller(std::move(box));
  });
}

/// The canonical .gp text of controller C with META as its metadata (both checked), which
/// %controller->string returns and %write-controller writes.
std::string gp_text(SCM c, SCM meta) {
  const ControllerBox& box = controller_of(c);
  ControllerFile f = file_of(box);
  f.meta = to_meta(meta);
  return write_controller_file(f, *box.ops);
}

/// (%controller->string C META): the canonical .gp text, with META as its metadata.
SCM prim_to_string(SCM c, SCM meta) {
  const char* subr = "controller->string";
  require(is_controller(c), c, 1, subr, "controller");
  require(is_list_of(meta, is_meta_entry), meta, 2, subr, "list of (KEY . TEXT) pairs");
  return guarded(subr, [&] { return make_string(gp_text(c, meta)); });
}

/// (%write-controller C FILE META): writes the .gp file atomically.
SCM prim_write(SCM c, SCM path, SCM meta) {
  const char* subr = "write-controller";
  require(is_controller(c), c, 1, subr, "controller");
  require(scm_is_string(path), path, 2, subr, "string");
  require(is_list_of(meta, is_meta_entry), meta, 3, subr, "list of (KEY . TEXT) pairs");
  return guarded(subr, [&] {
    write_file_atomic(to_string(path), gp_text(c, meta));
    return SCM_UNSPECIFIED;
  });
}

/// (%controller-with-meta C META): C with META, ((KEY . TEXT) ...), as its whole metadata,
/// each value in the canonical text a .gp file would give back (canonical_meta_value): what
/// writing C with META and reading it back gives, without the text.
SCM prim_with_meta(SCM c, SCM meta) {
  const char* subr = "controller-with-meta";
  require(is_controller(c), c, 1, subr, "controller");
  require(is_list_of(meta, is_meta_entry), meta, 2, subr, "list of (KEY . TEXT) pairs");
  return guarded(subr, [&] {
    ControllerBox box = controller_of(c);
    box.meta.clear();
    for (auto& [key, text] : to_meta(meta)) box.meta.emplace_back(key, canonical_meta_value(key, text));
    return wrap_controller(std::move(box));
  });
}

/// (%controller? X)
SCM prim_p(SCM x) { return scm_from_bool(is_controller(x)); }

/// (%controller-genome C DOF)
SCM prim_genome(SCM c, SCM dof) {
  const char* subr = "controller-genome";
  require(is_controller(c), c, 1, subr, "controller");
  require(is_name(dof), dof, 2, subr, "DOF name");
  return guarded(subr, [&] {
    const ControllerBox& box = controller_of(c);
    return wrap_genome(box.controller.genomes[dof_index(box.controller, to_string(dof))], box.ops);
  });
}

/// (%controller-set-genome C DOF G): a new controller.
SCM prim_set_genome(SCM c, SCM dof, SCM g) {
  const char* subr = "controller-set-genome";
  require(is_controller(c), c, 1, subr, "controller");
  require(is_name(dof), dof, 2, subr, "DOF name");
  require(is_genome(g), g, 3, subr, "genome");
  return guarded(subr, [&] {
    ControllerBox box = controller_of(c);
    const std::string name = to_string(dof);
    const size_t i = dof_index(box.controller, name);
    const GenomeBox& gb = genome_of(g);
    require_compatible(gb, *box.ops, name);
    box.controller.genomes[i] = gb.genome;
    // A fitness in the metadata was scored for the old genomes: it would now be wrong.
    std::erase_if(box.meta, [](const std::pair<std::string, std::string>& e) { return e.first == "fitness"; });
    return wrap_controller(std::move(box));
  });
}

/// (%controller-dofs C): DOF names, as symbols.
SCM prim_dofs(SCM c) {
  require(is_controller(c), c, 1, "controller-dofs", "controller");
  return guarded("controller-dofs", [&] { return make_symbol_list(controller_of(c).controller.dofs); });
}

/// (%controller-meta C): ((KEY . TEXT) ...) with string keys and canonical value text.
SCM prim_meta(SCM c) {
  require(is_controller(c), c, 1, "controller-meta", "controller");
  return guarded("controller-meta", [&] {
    SCM out = SCM_EOL;
    const auto& meta = controller_of(c).meta;
    for (auto it = meta.rbegin(); it != meta.rend(); ++it)
      out = scm_cons(scm_cons(make_string(it->first), make_string(it->second)), out);
    return out;
  });
}

/// True if a .gp file's text can hold the symbol `s` and Guile's `read` gives it back: no
/// spaces, parentheses, ';', quotes, '#' (but #t and #f), '|' or '\\', and not like a number.
bool meta_symbol_reads_back(const std::string& s) {
  if (s == "#t" || s == "#f") return true;
  if (s.empty() || s.find_first_of(" \t\n\r\f\v()\";'`,#|\\") != std::string::npos) return false;
  size_t i = 0;
  while (i < s.size() && (s[i] == '+' || s[i] == '-' || s[i] == '.')) ++i;
  return !(i < s.size() && s[i] >= '0' && s[i] <= '9') && s != ".";
}

/// Throws UsageError for the first symbol in `d` that meta_symbol_reads_back refuses.
void check_meta_symbols(const Datum& d) {
  if (d.kind == Datum::Kind::Symbol && !meta_symbol_reads_back(d.text))
    throw UsageError("the metadata symbol named \"" + d.text +
                     "\" cannot be written to a .gp file and read back (no spaces, parentheses, ';', quotes or '#')");
  for (const Datum& x : d.items) check_meta_symbols(x);
}

/// (%datum->text VALUE): the canonical .gp text of a metadata value (print_datum of the value
/// as a Datum): numbers, symbols, booleans, strings, lists and vectors.
SCM prim_datum_text(SCM v) {
  return guarded("controller-with-meta", [&] {
    const Datum d = to_datum("a metadata value", v);
    check_meta_symbols(d);
    return make_string(print_datum(d));
  });
}

/// (%controller-hash C)
SCM prim_hash(SCM c) {
  require(is_controller(c), c, 1, "controller-hash", "controller");
  return guarded("controller-hash", [&] { return scm_from_uint64(hash(controller_of(c).controller)); });
}

/// (%controller-creature C): a symbol.
SCM prim_creature(SCM c) {
  require(is_controller(c), c, 1, "controller-creature", "controller");
  return guarded("controller-creature", [&] { return make_symbol(controller_of(c).creature); });
}

/// (%controller-operators C)
SCM prim_operators(SCM c) {
  require(is_controller(c), c, 1, "controller-operators", "controller");
  return guarded("controller-operators", [&] { return wrap_operator_set(controller_of(c).ops); });
}

/// (%controller=? A B): same creature, DOFs, genomes and operator set (metadata aside).
SCM prim_equal(SCM a, SCM b) {
  require(is_controller(a), a, 1, "controller=?", "controller");
  require(is_controller(b), b, 2, "controller=?", "controller");
  const ControllerBox& x = controller_of(a);
  const ControllerBox& y = controller_of(b);
  return scm_from_bool(x.controller == y.controller && x.creature == y.creature && same_operator_set(*x.ops, *y.ops));
}

/// (%controller-constants C): a vector of C's constants, in the constant order
/// (controller_constants: DOF by DOF, then as they appear in each genome's text).
SCM prim_constants(SCM c) {
  require(is_controller(c), c, 1, "controller-constants", "controller");
  return guarded("controller-constants", [&] {
    const std::vector<double> values = controller_constants(controller_of(c).controller);
    SCM out = scm_c_make_vector(values.size(), SCM_BOOL_F);
    for (size_t i = 0; i < values.size(); ++i) scm_c_vector_set_x(out, i, scm_from_double(values[i]));
    return out;
  });
}

/// (%controller-with-constants C VALUES): C with its constants replaced by VALUES (a list or
/// vector of reals, in the constant order); its metadata but a fitness (scored for the old
/// constants) kept.
SCM prim_with_constants(SCM c, SCM values) {
  const char* subr = "controller-with-constants";
  require(is_controller(c), c, 1, subr, "controller");
  require(is_real_sequence(values), values, 2, subr, "list or vector of reals");
  return guarded(subr, [&] {
    ControllerBox box = controller_of(c);
    box.controller = with_constants(box.controller, to_doubles(values));
    std::erase_if(box.meta, [](const std::pair<std::string, std::string>& e) { return e.first == "fitness"; });
    return wrap_controller(std::move(box));
  });
}

/// (%controllers-with-constants C CANDIDATES): a vector of controllers, one per entry of the
/// vector CANDIDATES (each a list or vector of reals): C's structure with those constants, no
/// metadata, all in one store (wrap_controllers), as a population. A finite value beyond
/// +-kValueLimit is clamped to it, which changes no evaluation (every value a genome computes
/// is clamped there: interp.hpp): a search's candidate never fails to become a controller.
SCM prim_many_with_constants(SCM c, SCM candidates) {
  const char* subr = "controllers-with-constants";
  require(is_controller(c), c, 1, subr, "controller");
  require(scm_is_vector(candidates), candidates, 2, subr, "vector of lists or vectors of reals");
  const size_t n = scm_c_vector_length(candidates);
  for (size_t i = 0; i < n; ++i)
    require(is_real_sequence(scm_c_vector_ref(candidates, i)), candidates, 2, subr, "vector of lists or vectors of reals");
  return guarded(subr, [&] {
    const ControllerBox& base = controller_of(c);
    std::vector<ControllerBox> boxes;
    boxes.reserve(n);
    for (size_t i = 0; i < n; ++i) {
      ControllerBox box;
      std::vector<double> values = to_doubles(scm_c_vector_ref(candidates, i));
      for (double& v : values)
        if (std::isfinite(v)) v = std::clamp(v, -kValueLimit, kValueLimit);
      box.controller = with_constants(base.controller, values);
      box.ops = base.ops;
      box.creature = base.creature;
      boxes.push_back(std::move(box));
    }
    return wrap_controllers(std::move(boxes));
  });
}

}  // namespace

bool is_controller(SCM x) { return is_instance(x, g_type); }

const ControllerBox& controller_of(SCM x) { return *static_cast<const ControllerBox*>(scm_foreign_object_ref(x, 0)); }

SCM wrap_controllers(std::vector<ControllerBox> boxes) {
  size_t bytes = sizeof(ControllerStore) + boxes.size() * sizeof(ControllerBox);
  for (const auto& b : boxes)
    for (const auto& g : b.controller.genomes) bytes += g.nodes.size() * sizeof(Node);
  const size_t n = boxes.size();
  auto* heap = new ControllerStore{std::move(boxes)};
  SCM store = scm_make_foreign_object_1(g_store_type, heap);
  scm_gc_register_allocation(bytes);
  SCM out = scm_c_make_vector(n, SCM_BOOL_F);
  for (size_t i = 0; i < n; ++i)
    scm_c_vector_set_x(out, i, scm_make_foreign_object_2(g_type, &heap->boxes[i], SCM_UNPACK_POINTER(store)));
  scm_remember_upto_here_1(store);
  return out;
}

SCM wrap_controller(ControllerBox box) {
  std::vector<ControllerBox> one;
  one.push_back(std::move(box));
  return scm_c_vector_ref(wrap_controllers(std::move(one)), 0);
}

/// (%check-expression-names DOFS INPUTS): raises a usage error of make-expression-task naming
/// the first DOF or input name (symbols or strings) outside the one name rule (is_name_text).
SCM prim_check_expression_names(SCM dofs, SCM inputs) {
  const char* subr = "make-expression-task";
  require(is_list_of(dofs, is_name), dofs, 1, subr, "list of DOF names");
  require(is_list_of(inputs, is_name), inputs, 2, subr, "list of input names");
  return guarded(subr, [&] {
    for (const auto& [what, names] : {std::pair{"the DOF", dofs}, std::pair{"the input", inputs}})
      for (const std::string& n : to_strings(names))
        if (!is_name_text(n))
          throw UsageError(std::string(what) + " " + quoted_name(n) +
                           " cannot be written to a .gp file and read back (a name must be " + kNameRule + ")");
    return SCM_UNSPECIFIED;
  });
}

void init_controller_glue() {
  define_primitive("%check-expression-names", prim_check_expression_names);
  define_foreign_type(g_type, "controller", {"box", "store"}, nullptr);
  define_foreign_type(g_store_type, "controller-store", {"boxes"}, delete_box<ControllerStore>, false);
  define_primitive("%make-controller", prim_make);
  define_primitive("%read-controller", prim_read);
  define_primitive("%write-controller", prim_write);
  define_primitive("%controller->string", prim_to_string);
  define_primitive("%controller-with-meta", prim_with_meta);
  define_primitive("%controller?", prim_p);
  define_primitive("%controller-genome", prim_genome);
  define_primitive("%controller-set-genome", prim_set_genome);
  define_primitive("%controller-dofs", prim_dofs);
  define_primitive("%controller-meta", prim_meta);
  define_primitive("%controller-hash", prim_hash);
  define_primitive("%controller-creature", prim_creature);
  define_primitive("%controller-operators", prim_operators);
  define_primitive("%controller=?", prim_equal);
  define_primitive("%controller-constants", prim_constants);
  define_primitive("%controller-with-constants", prim_with_constants);
  define_primitive("%controllers-with-constants", prim_many_with_constants);
  define_primitive("%datum->text", prim_datum_text);
}

}  // namespace evo::guile
