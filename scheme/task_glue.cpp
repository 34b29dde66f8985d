// scheme/task_glue.cpp: the <creature> and <task-def> foreign objects and their primitives.
//
// A <task-def> is sim's TaskDef (world, creature, scene, episode). It is changed only through
// (%task-def-with DEF SETTINGS), which returns a new definition; SETTINGS is an alist whose
// keys are the rows of sim's settings table (sim/spec.hpp; docs/scheme.md, "Task settings"),
// each value converted to a Datum by the one converter (to_datum, scheme/arguments.hpp).
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"
#include "sim/creature_spec.hpp"
#include "sim/spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <string_view>

namespace evo::guile {
namespace {

SCM g_creature_type = SCM_BOOL_F;
SCM g_task_type = SCM_BOOL_F;


/// (%task-setting-table): ((KEY DOC REPORTED?) ...) in the order of sim's settings table.
SCM prim_task_setting_table() {
  return guarded("task-setting-table", [&] {
    SCM out = SCM_EOL;
    const auto rows = sim::task_settings();
    for (size_t i = rows.size(); i-- > 0;)
      out = scm_cons(scm_list_3(scm_from_utf8_symbol(rows[i].key), scm_from_utf8_string(rows[i].doc),
                                scm_from_bool(rows[i].write != nullptr)),
                     out);
    return out;
  });
}

/// (%sims-creature)
SCM prim_sims_creature() { return guarded("sims-creature", [&] { return wrap_creature(sim::sims_creature()); }); }

/// (%bvh->creature FILE LIMITS-FILE-OR-#f NAME-OR-#f STRENGTH BALL-JOINTS? MASS BODY-MASS
/// TORQUE FOLD GAIT?): reads a BVH hierarchy (and limits) and registers the creature by name. MASS is
/// volume or de-leva, TORQUE load or per-kg (docs/bvh.md, "Mass and strength rules"), FOLD a
/// list of glob patterns of joints to fold into their parents ("Folding joints"), GAIT? the
/// gait sensors (docs/sim.md, "Gait sensors").
SCM prim_bvh_creature(SCM file, SCM limits, SCM name, SCM strength, SCM ball, SCM mass, SCM body_mass, SCM torque,
                      SCM fold, SCM gait) {
  const char* subr = "bvh->creature";
  require(scm_is_string(file), file, 1, subr, "string");
  require(scm_is_false(limits) || scm_is_string(limits), limits, 2, subr, "string or #f");
  require(scm_is_false(name) || is_name(name), name, 3, subr, "name or #f");
  require(scm_is_real(strength) && std::isfinite(scm_to_double(strength)) && scm_to_double(strength) >= 0 &&
              scm_to_double(strength) <= 1e3,
          strength, 4, subr, "real number in [0, 1000]");
  require(scm_is_bool(ball), ball, 5, subr, "boolean (#:ball-joints)");
  const bool de_leva = scm_is_eq(mass, scm_from_utf8_symbol("de-leva"));
  require(de_leva || scm_is_eq(mass, scm_from_utf8_symbol("volume")), mass, 6, subr, "volume or de-leva (#:mass)");
  require(scm_is_real(body_mass) && std::isfinite(scm_to_double(body_mass)) && scm_to_double(body_mass) >= 0 &&
              scm_to_double(body_mass) <= 1e6 && (de_leva || scm_to_double(body_mass) == 0),
          body_mass, 7, subr, "real number in [0, 1e6] kg, and 0 unless #:mass is de-leva (#:body-mass)");
  const bool per_kg = scm_is_eq(torque, scm_from_utf8_symbol("per-kg"));
  require(per_kg || scm_is_eq(torque, scm_from_utf8_symbol("load")), torque, 8, subr, "load or per-kg (#:torque)");
  bool fold_ok = scm_is_true(scm_list_p(fold));
  for (SCM p = fold; fold_ok && scm_is_pair(p); p = scm_cdr(p)) fold_ok = scm_is_string(scm_car(p));
  require(fold_ok, fold, 9, subr, "list of joint name patterns (strings) (#:fold)");
  require(scm_is_bool(gait), gait, 10, subr, "boolean (#:gait-sensors)");
  return guarded(subr, [&] {
    sim::BvhCreatureOptions opt;
    opt.strength = scm_to_double(strength);
    opt.ball_joints = scm_is_true(ball);
    opt.mass_rule = de_leva ? sim::BvhMassRule::DeLeva : sim::BvhMassRule::Volume;
    opt.body_mass = scm_to_double(body_mass);
    opt.torque_rule = per_kg ? sim::BvhTorqueRule::PerKg : sim::BvhTorqueRule::Load;
    for (SCM p = fold; scm_is_pair(p); p = scm_cdr(p)) opt.fold.push_back(to_string(scm_car(p)));
    sim::CreatureDef def;
    if (scm_is_false(name)) {
      def = sim::bvh_to_creature_file(to_string(file), scm_is_false(limits) ? "" : to_string(limits), opt);
    } else {
      opt.name = to_string(name);
      def = sim::bvh_to_creature_file(to_string(file), scm_is_false(limits) ? "" : to_string(limits), opt);
      def.name = opt.name;
    }
    def.gait_sensors = scm_is_true(gait);
    sim::validate(def);
    register_creature(def);
    return wrap_creature(std::move(def));
  });
}

/// (%deepmimic->creature FILE GAINS-FILE-OR-#f NAME-OR-#f GAIT?): reads a DeepMimic character
/// file (and a controller file's PD gains), with the gait sensors if GAIT?, and registers the
/// creature by name.
SCM prim_deepmimic_creature(SCM file, SCM gains, SCM name, SCM gait) {
  const char* subr = "deepmimic->creature";
  require(scm_is_string(file), file, 1, subr, "string");
  require(scm_is_false(gains) || scm_is_string(gains), gains, 2, subr, "string or #f");
  require(scm_is_false(name) || is_name(name), name, 3, subr, "name or #f");
  require(scm_is_bool(gait), gait, 4, subr, "#t or #f");
  return guarded(subr, [&] {
    sim::DeepMimicOptions opt;
    if (!scm_is_false(gains)) opt.gains = sim::read_deepmimic_gains_file(to_string(gains));
    if (!scm_is_false(name)) opt.name = to_string(name);
    sim::CreatureDef def = sim::read_deepmimic_character_file(to_string(file), opt);
    def.gait_sensors = scm_is_true(gait);
    sim::validate(def);
    register_creature(def);
    return wrap_creature(std::move(def));
  });
}

/// (%write-creature CREATURE FILE): writes the creature form (sim::creature_text) atomically.
SCM prim_write_creature(SCM creature, SCM file) {
  const char* subr = "write-creature";
  require(is_creature(creature), creature, 1, subr, "creature");
  require(scm_is_string(file), file, 2, subr, "string");
  return guarded(subr, [&] {
    sim::write_creature_file(creature_of(creature).def, to_string(file));
    return SCM_UNSPECIFIED;
  });
}

/// (%read-creature FILE): the creature of a creature-form file, registered by name.
SCM prim_read_creature(SCM file) {
  const char* subr = "read-creature";
  require(scm_is_string(file), file, 1, subr, "string");
  return guarded(subr, [&] {
    sim::CreatureDef def = figure_of(sim::read_creature_file(to_string(file)));
    register_creature(def);
    return wrap_creature(std::move(def));
  });
}

/// (%creature->string CREATURE): the creature form's text.
SCM prim_creature_string(SCM creature) {
  const char* subr = "creature->string";
  require(is_creature(creature), creature, 1, subr, "creature");
  return guarded(subr, [&] { return scm_from_utf8_string(sim::creature_text(creature_of(creature).def).c_str()); });
}

/// (%string->creature TEXT): the creature of a creature form's text, registered by name.
SCM prim_string_creature(SCM text) {
  const char* subr = "string->creature";
  require(scm_is_string(text), text, 1, subr, "string");
  return guarded(subr, [&] {
    sim::CreatureDef def = figure_of(sim::read_creature(to_string(text)));
    register_creature(def);
    return wrap_creature(std::move(def));
  });
}

/// (%creature? X)
SCM prim_creature_p(SCM x) { return scm_from_bool(is_creature(x)); }

/// (%creature-name CR): a symbol.
SCM prim_creature_name(SCM c) {
  require(is_creature(c), c, 1, "creature-name", "creature");
  return guarded("creature-name", [&] { return make_symbol(creature_of(c).def.name); });
}

/// (%creature-dofs CR): DOF names as symbols.
SCM prim_creature_dofs(SCM c) {
  require(is_creature(c), c, 1, "creature-dofs", "creature");
  return guarded("creature-dofs", [&] { return make_symbol_list(creature_of(c).def.dof_names()); });
}

/// (%creature-bodies CR): body names as symbols.
SCM prim_creature_bodies(SCM c) {
  require(is_creature(c), c, 1, "creature-bodies", "creature");
  return guarded("creature-bodies", [&] {
    std::vector<std::string> names;
    for (const auto& b : creature_of(c).def.bodies) names.push_back(b.name);
    return make_symbol_list(names);
  });
}

/// (%creature-mass CR)
SCM prim_creature_mass(SCM c) {
  require(is_creature(c), c, 1, "creature-mass", "creature");
  return scm_from_double(creature_of(c).def.total_mass());
}

/// (%creature-height CR): the standing height of the rest pose.
SCM prim_creature_height(SCM c) {
  require(is_creature(c), c, 1, "creature-height", "creature");
  return scm_from_double(creature_of(c).def.standing_height());
}

/// (%creature-length CR): the body length of the rest pose.
SCM prim_creature_length(SCM c) {
  require(is_creature(c), c, 1, "creature-length", "creature");
  return scm_from_double(creature_of(c).def.body_length());
}

/// (%creature-stance-problem CR): #f if the rest pose can stand, else why not (a string).
SCM prim_creature_stance(SCM c) {
  require(is_creature(c), c, 1, "creature-stance-problem", "creature");
  return guarded("creature-stance-problem", [&] {
    const std::string why = sim::stance_problem(creature_of(c).def);
    return why.empty() ? SCM_BOOL_F : make_string(why);
  });
}

/// (%creature-feet CR): the names of the foot bodies, as symbols.
SCM prim_creature_feet(SCM c) {
  require(is_creature(c), c, 1, "creature-feet", "creature");
  return guarded("creature-feet", [&] {
    const sim::CreatureDef& d = creature_of(c).def;
    std::vector<std::string> names;
    for (int f : d.feet) names.push_back(d.bodies[static_cast<size_t>(f)].name);
    return make_symbol_list(names);
  });
}

/// (%walk-task-def) and (%beam-task-def)
SCM prim_walk_task() { return guarded("walk-task", [&] { return wrap_task_def(sim::walk_task()); }); }
SCM prim_beam_task() { return guarded("balance-task", [&] { return wrap_task_def(sim::beam_task()); }); }

/// (%task-def? X)
SCM prim_task_p(SCM x) { return scm_from_bool(is_task_def(x)); }

/// (%task-def-with DEF SETTINGS): a new definition with SETTINGS applied in order, validated.
SCM prim_task_with(SCM def, SCM settings) {
  const char* subr = "task-with";
  require(is_task_def(def), def, 1, subr, "task definition");
  require(is_list_of(settings, is_symbol_entry), settings, 2, subr, "alist of (SYMBOL . VALUE)");
  return guarded(subr, [&] {
    sim::TaskDef t = task_def_of(def).def;
    std::vector<sim::SettingValue> values;
    for (SCM s = settings; scm_is_pair(s); s = SCM_CDR(s)) {
      const std::string key = to_string(SCM_CAR(SCM_CAR(s)));
      SCM v = SCM_CDR(SCM_CAR(s));
      if (key == "creature") {
        // The one setting whose value is a foreign object rather than a datum.
        if (!is_creature(v)) throw UsageError("task setting creature must be a creature");
        values.push_back({key, {}, &creature_of(v).def});
      } else {
        values.push_back({key, to_datum("task setting " + key, v), nullptr});
      }
    }
    sim::apply_settings(t, values);
    return wrap_task_def(std::move(t));
  });
}

/// (%task-def-settings DEF): the full settings alist.
SCM prim_task_settings(SCM def) {
  require(is_task_def(def), def, 1, "task-settings", "task definition");
  return guarded("task-settings", [&] {
    SCM out = SCM_EOL;
    const auto settings = sim::settings_of(task_def_of(def).def);
    for (size_t i = settings.size(); i-- > 0;)
      out = scm_cons(scm_cons(make_symbol(settings[i].first), datum_to_scm(settings[i].second)), out);
    return out;
  });
}

/// (%task-def-creature DEF)
SCM prim_task_creature(SCM def) {
  require(is_task_def(def), def, 1, "task-creature", "task definition");
  return guarded("task-creature", [&] { return wrap_creature(task_def_of(def).def.creature); });
}

}  // namespace

bool is_creature(SCM x) { return is_instance(x, g_creature_type); }
const CreatureBox& creature_of(SCM x) { return *static_cast<CreatureBox*>(scm_foreign_object_ref(x, 0)); }
SCM wrap_creature(sim::CreatureDef def) {
  auto* box = new CreatureBox{std::move(def)};
  return scm_make_foreign_object_1(g_creature_type, box);
}

bool is_task_def(SCM x) { return is_instance(x, g_task_type); }
const TaskDefBox& task_def_of(SCM x) { return *static_cast<TaskDefBox*>(scm_foreign_object_ref(x, 0)); }
SCM wrap_task_def(sim::TaskDef def) {
  auto* box = new TaskDefBox{std::move(def)};
  return scm_make_foreign_object_1(g_task_type, box);
}

void init_task_glue() {
  define_foreign_type(g_creature_type, "creature", {"box"}, delete_box<CreatureBox>);
  define_foreign_type(g_task_type, "task-def", {"box"}, delete_box<TaskDefBox>);
  define_primitive("%sims-creature", prim_sims_creature);
  define_primitive("%bvh->creature", prim_bvh_creature);
  define_primitive("%deepmimic->creature", prim_deepmimic_creature);
  define_primitive("%write-creature", prim_write_creature);
  define_primitive("%read-creature", prim_read_creature);
  define_primitive("%creature->string", prim_creature_string);
  define_primitive("%string->creature", prim_string_creature);
  define_primitive("%creature?", prim_creature_p);
  define_primitive("%creature-name", prim_creature_name);
  define_primitive("%creature-dofs", prim_creature_dofs);
  define_primitive("%creature-bodies", prim_creature_bodies);
  define_primitive("%creature-mass", prim_creature_mass);
  define_primitive("%creature-height", prim_creature_height);
  define_primitive("%creature-length", prim_creature_length);
  define_primitive("%creature-feet", prim_creature_feet);
  define_primitive("%creature-stance-problem", prim_creature_stance);
  define_primitive("%walk-task-def", prim_walk_task);
  define_primitive("%beam-task-def", prim_beam_task);
  define_primitive("%task-def?", prim_task_p);
  define_primitive("%task-def-with", prim_task_with);
  define_primitive("%task-def-settings", prim_task_settings);
  define_primitive("%task-def-creature", prim_task_creature);
  define_primitive("%task-setting-table", prim_task_setting_table);
}

}  // namespace evo::guile
