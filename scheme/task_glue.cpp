// scheme/task_glue.cpp: the <creature> and <task-def> foreign objects and their primitives.
//
// A <task-def> is sim's TaskDef (world, creature, scene, episode). It is changed only through
// (%task-def-with DEF SETTINGS), which returns a new definition; SETTINGS is an alist whose
// keys are listed in docs/scheme.md ("Task settings") and in settings_of() below.
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string_view>

namespace evo::guile {
namespace {

SCM g_creature_type = SCM_BOOL_F;
SCM g_task_type = SCM_BOOL_F;

/// Deletes the box of a collected <creature>.
void finalize_creature(SCM obj) { delete static_cast<CreatureBox*>(scm_foreign_object_ref(obj, 0)); }
/// Deletes the box of a collected <task-def>.
void finalize_task(SCM obj) { delete static_cast<TaskDefBox*>(scm_foreign_object_ref(obj, 0)); }

/// A Scheme vector #(x y z). Never raises.
SCM vec3_to_scm(const sim::Vec3& v) {
  SCM out = scm_c_make_vector(3, SCM_BOOL_F);
  scm_c_vector_set_x(out, 0, scm_from_double(v.x));
  scm_c_vector_set_x(out, 1, scm_from_double(v.y));
  scm_c_vector_set_x(out, 2, scm_from_double(v.z));
  return out;
}

/// The value of setting `key` as a finite real; throws UsageError otherwise.
double real_setting(const std::string& key, SCM v) {
  if (!scm_is_real(v)) throw UsageError("task setting " + key + " must be a real number");
  const double d = scm_to_double(v);
  if (!std::isfinite(d)) throw UsageError("task setting " + key + " must be finite");
  return d;
}

/// The value of setting `key` as an int in [lo, hi]; throws UsageError otherwise.
int int_setting(const std::string& key, SCM v, int lo, int hi) {
  if (!is_int_in(v, lo, hi))
    throw UsageError("task setting " + key + " must be an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return scm_to_int(v);
}

/// A #(x y z) vector or (x y z) list of finite reals; throws UsageError otherwise.
sim::Vec3 vec3_setting(const std::string& key, SCM v) {
  if (!is_real_sequence(v)) throw UsageError("task setting " + key + " must be #(x y z)");
  std::vector<double> d = to_doubles(v);
  if (d.size() != 3) throw UsageError("task setting " + key + " must have three numbers");
  for (double x : d)
    if (!std::isfinite(x)) throw UsageError("task setting " + key + " must be finite");
  return {d[0], d[1], d[2]};
}

/// The suffix a creature's name carries while it offers the balance sensors: a controller
/// file names the creature, and the registry must give back the same input list.
constexpr std::string_view kBalanceSuffix = "+balance";

/// Switches the balance sensors of `c` on or off, naming and registering it accordingly.
void set_balance_sensors(sim::CreatureDef& c, bool on) {
  const bool named = c.name.size() > kBalanceSuffix.size() &&
                     c.name.compare(c.name.size() - kBalanceSuffix.size(), kBalanceSuffix.size(), kBalanceSuffix) == 0;
  c.balance_sensors = on;
  if (on && !named) c.name += kBalanceSuffix;
  if (!on && named) c.name.resize(c.name.size() - kBalanceSuffix.size());
  if (on) register_creature(c);
}

/// Applies one (KEY . VALUE) setting to `t`.
void apply_setting(sim::TaskDef& t, const std::string& key, SCM v) {
  sim::EpisodeDef& e = t.episode;
  if (key == "max-steps") {
    e.max_steps = int_setting(key, v, 1, 100000000);
  } else if (key == "gravity") {
    if (scm_is_real(v)) t.world.gravity = {0.0, real_setting(key, v), 0.0};
    else t.world.gravity = vec3_setting(key, v);
  } else if (key == "step") {
    t.world.step = real_setting(key, v);
  } else if (key == "creature") {
    if (!is_creature(v)) throw UsageError("task setting creature must be a creature");
    const bool balance = t.creature.balance_sensors;
    t.creature = creature_of(v).def;
    // The task's sensor choice survives a change of figure (stand-task on a BVH humanoid).
    if (balance && !t.creature.balance_sensors) set_balance_sensors(t.creature, true);
    if (t.scene.kind == sim::SceneDef::Kind::Beam) {
      sim::SceneDef s = sim::beam_scene(t.creature);
      s.beam_width = t.scene.beam_width;
      s.beam_length = t.scene.beam_length;
      s.beam_start_z = t.scene.beam_start_z;
      s.beam_height = t.scene.beam_height;
      s.creature_offset.y = t.scene.beam_height;
      s.has_target = t.scene.has_target;
      s.target = t.scene.target;
      t.scene = s;
    }
  } else if (key == "scene") {
    const std::string kind = is_name(v) ? to_string(v) : "";
    if (kind == "ground") t.scene = sim::ground_scene();
    else if (kind == "beam") t.scene = sim::beam_scene(t.creature);
    else throw UsageError("task setting scene must be ground or beam");
  } else if (key == "beam-height") {
    t.scene.beam_height = real_setting(key, v);
    if (t.scene.kind == sim::SceneDef::Kind::Beam) t.scene.creature_offset.y = t.scene.beam_height;
  } else if (key == "beam-width") {
    t.scene.beam_width = real_setting(key, v);
  } else if (key == "target") {
    t.scene.has_target = scm_is_true(v);
    if (t.scene.has_target) t.scene.target = vec3_setting(key, v);
  } else if (key == "max-height") {
    e.max_height_on = scm_is_true(v);
    if (e.max_height_on) e.max_height_factor = real_setting(key, v);
  } else if (key == "inactivity") {
    e.inactivity_on = scm_is_true(v);
    if (e.inactivity_on) {
      const long n = scm_ilength(v);
      const bool lengths = n == 3 && is_name(SCM_CADDR(v)) && to_string(SCM_CADDR(v)) == "body-lengths";
      if (n != 2 && !lengths)
        throw UsageError("task setting inactivity must be #f, (PERIOD MIN-MOVE) in metres or "
                         "(PERIOD MIN-MOVE body-lengths)");
      e.inactivity_period = int_setting(key, SCM_CAR(v), 1, 100000000);
      const double move = real_setting(key, SCM_CADR(v));
      if (move < 0) throw UsageError("task setting inactivity: MIN-MOVE must be >= 0");
      if (lengths) {
        e.inactivity_min_move_lengths = move;
      } else {
        e.inactivity_min_move = move;
        e.inactivity_min_move_lengths = 0.0;
      }
    }
  } else if (key == "fallen") {
    // #f, FRACTION, or (FRACTION contact): the root below FRACTION of the standing height, and
    // with `contact` also a non-foot body touching the plane or the beam.
    e.fallen_on = scm_is_true(v);
    e.fallen_contact_on = false;
    if (e.fallen_on) {
      SCM frac = v;
      if (scm_is_pair(v)) {
        if (scm_ilength(v) != 2 || !is_name(SCM_CADR(v)) || to_string(SCM_CADR(v)) != "contact")
          throw UsageError("task setting fallen must be #f, a FRACTION of the standing height or (FRACTION contact)");
        frac = SCM_CAR(v);
        e.fallen_contact_on = true;
      }
      const double f = real_setting(key, frac);
      if (!(f > 0 && f <= 1)) throw UsageError("task setting fallen: FRACTION must be in (0, 1]");
      e.fallen_fraction = f;
    }
  } else if (key == "solver") {
    // step, auto, or (quickstep ITERATIONS): docs/sim.md, "Solver choice".
    if (is_name(v) && to_string(v) == "step") {
      t.world.solver = sim::WorldDef::Solver::Step;
    } else if (is_name(v) && to_string(v) == "auto") {
      t.world.solver = sim::WorldDef::Solver::Auto;
    } else if (scm_ilength(v) == 2 && is_name(SCM_CAR(v)) && to_string(SCM_CAR(v)) == "quickstep") {
      t.world.solver = sim::WorldDef::Solver::QuickStep;
      t.world.quickstep_iterations = int_setting(key, SCM_CADR(v), 1, 1000);
    } else {
      throw UsageError("task setting solver must be step, auto or (quickstep ITERATIONS)");
    }
  } else if (key == "nonfoot-contacts") {
    t.world.nonfoot_contacts_per_pair = int_setting(key, v, 0, 16);
  } else if (key == "forward") {
    e.forward_on = scm_is_true(v);
    if (e.forward_on) e.forward_min = real_setting(key, v);
  } else if (key == "horizontal") {
    e.horizontal_on = scm_is_true(v);
    if (e.horizontal_on) e.horizontal_min = real_setting(key, v);
  } else if (key == "ground-contact") {
    e.ground_contact_on = scm_is_true(v);
  } else if (key == "friction") {
    // #f is infinite friction (WorldDef::mu < 0, appendix F's dInfinity); a number must be a
    // real friction coefficient, so a negative one is refused rather than read as infinite.
    if (scm_is_false(v)) {
      t.world.mu = -1.0;
    } else {
      const double mu = real_setting(key, v);
      if (mu < 0.0) throw UsageError("task setting friction must be #f (infinite) or a number >= 0");
      t.world.mu = mu;
    }
  } else if (key == "motor-gain") {
    t.creature.motor_gain = real_setting(key, v);
  } else if (key == "motor-fmax") {
    t.creature.motor_fmax = real_setting(key, v);
  } else if (key == "constraints-fail") {
    e.constraints_fail = scm_is_true(v);
  } else if (key == "trace") {
    if (!is_list_of(v, is_name)) throw UsageError("task setting trace must be a list of channel names");
    e.trace = to_strings(v);
  } else if (key == "balance-sensors") {
    if (!scm_is_bool(v)) throw UsageError("task setting balance-sensors must be #t or #f");
    set_balance_sensors(t.creature, scm_is_true(v));
  } else if (key == "pushes") {
    // #f, or (NEWTONS INTERVAL-SECONDS [DURATION-SECONDS]): docs/sim.md, "Pushes".
    if (scm_is_false(v)) {
      e.push_force = 0.0;
    } else {
      const long n = scm_ilength(v);
      if (n != 2 && n != 3)
        throw UsageError("task setting pushes must be #f or (NEWTONS INTERVAL-SECONDS [DURATION-SECONDS])");
      const double f = real_setting(key, SCM_CAR(v)), i = real_setting(key, SCM_CADR(v));
      const double d = n == 3 ? real_setting(key, SCM_CADDR(v)) : std::min(0.2, i / 2);
      if (!(f > 0 && f <= 1e5)) throw UsageError("task setting pushes: NEWTONS must be in (0, 1e5]");
      if (!(i > 0 && i <= 1e4)) throw UsageError("task setting pushes: INTERVAL-SECONDS must be in (0, 1e4]");
      if (!(d > 0 && d < i)) throw UsageError("task setting pushes: DURATION-SECONDS must be positive and shorter than the interval");
      e.push_force = f;
      e.push_interval = i;
      e.push_duration = d;
    }
  } else if (key == "push-seed") {
    if (!is_int_in(v, 0, 2147483647)) throw UsageError("task setting push-seed must be an integer in [0, 2147483647]");
    e.push_seed = static_cast<uint64_t>(scm_to_int(v));
  } else if (key == "episode-seconds") {
    // A wall-clock budget per episode: past it the run ends failed as out-of-time.
    if (scm_is_false(v)) {
      e.wall_seconds = 0.0;
    } else {
      const double s = real_setting(key, v);
      if (!(s > 0.0)) throw UsageError("task setting episode-seconds must be #f (no budget) or a number of seconds > 0");
      e.wall_seconds = s;
    }
  } else {
    throw UsageError("unknown task setting " + key +
                     "; known: max-steps gravity step creature scene beam-height beam-width target max-height "
                     "inactivity forward horizontal ground-contact fallen friction motor-gain motor-fmax "
                     "constraints-fail trace solver nonfoot-contacts episode-seconds balance-sensors pushes push-seed");
  }
}

/// The full settings alist of `t` (every key apply_setting knows but creature). Never raises.
SCM settings_of(const sim::TaskDef& t) {
  const sim::EpisodeDef& e = t.episode;
  auto entry = [](const char* key, SCM v) { return scm_cons(scm_from_utf8_symbol(key), v); };
  SCM trace = SCM_EOL;
  for (auto it = e.trace.rbegin(); it != e.trace.rend(); ++it) trace = scm_cons(make_string(*it), trace);
  SCM items[] = {
      entry("max-steps", scm_from_int(e.max_steps)),
      entry("gravity", vec3_to_scm(t.world.gravity)),
      entry("step", scm_from_double(t.world.step)),
      entry("scene", scm_from_utf8_symbol(t.scene.kind == sim::SceneDef::Kind::Beam ? "beam" : "ground")),
      entry("beam-height", scm_from_double(t.scene.beam_height)),
      entry("beam-width", scm_from_double(t.scene.beam_width)),
      entry("target", t.scene.has_target ? vec3_to_scm(t.scene.target) : SCM_BOOL_F),
      entry("max-height", e.max_height_on ? scm_from_double(e.max_height_factor) : SCM_BOOL_F),
      entry("inactivity", !e.inactivity_on ? SCM_BOOL_F
                          : e.inactivity_min_move_lengths > 0
                              ? scm_list_3(scm_from_int(e.inactivity_period),
                                           scm_from_double(e.inactivity_min_move_lengths),
                                           scm_from_utf8_symbol("body-lengths"))
                              : scm_list_2(scm_from_int(e.inactivity_period), scm_from_double(e.inactivity_min_move))),
      entry("forward", e.forward_on ? scm_from_double(e.forward_min) : SCM_BOOL_F),
      entry("horizontal", e.horizontal_on ? scm_from_double(e.horizontal_min) : SCM_BOOL_F),
      entry("ground-contact", scm_from_bool(e.ground_contact_on)),
      entry("fallen", !e.fallen_on ? SCM_BOOL_F
                      : e.fallen_contact_on ? scm_list_2(scm_from_double(e.fallen_fraction), scm_from_utf8_symbol("contact"))
                                            : scm_from_double(e.fallen_fraction)),
      entry("friction", t.world.mu < 0 ? SCM_BOOL_F : scm_from_double(t.world.mu)),
      entry("motor-gain", scm_from_double(t.creature.motor_gain)),
      entry("motor-fmax", scm_from_double(t.creature.motor_fmax)),
      entry("constraints-fail", scm_from_bool(e.constraints_fail)),
      entry("trace", trace),
      entry("episode-seconds", e.wall_seconds > 0 ? scm_from_double(e.wall_seconds) : SCM_BOOL_F),
      entry("solver", t.world.solver == sim::WorldDef::Solver::Step   ? scm_from_utf8_symbol("step")
                      : t.world.solver == sim::WorldDef::Solver::Auto ? scm_from_utf8_symbol("auto")
                          : scm_list_2(scm_from_utf8_symbol("quickstep"), scm_from_int(t.world.quickstep_iterations))),
      entry("nonfoot-contacts", scm_from_int(t.world.nonfoot_contacts_per_pair)),
      entry("balance-sensors", scm_from_bool(t.creature.balance_sensors)),
      entry("pushes", e.push_force > 0 ? scm_list_3(scm_from_double(e.push_force), scm_from_double(e.push_interval),
                                                    scm_from_double(e.push_duration))
                                       : SCM_BOOL_F),
      entry("push-seed", scm_from_uint64(e.push_seed)),
  };
  SCM out = SCM_EOL;
  for (size_t i = sizeof items / sizeof items[0]; i-- > 0;) out = scm_cons(items[i], out);
  return out;
}

/// True for an alist of (SYMBOL . VALUE).
bool is_settings_entry(SCM x) { return scm_is_pair(x) && scm_is_symbol(SCM_CAR(x)); }

/// (%sims-creature)
SCM prim_sims_creature() { return guarded("sims-creature", [&] { return wrap_creature(sim::sims_creature()); }); }

/// (%bvh->creature FILE LIMITS-FILE-OR-#f NAME-OR-#f STRENGTH): reads a BVH hierarchy (and
/// limits) and registers the creature by name.
SCM prim_bvh_creature(SCM file, SCM limits, SCM name, SCM strength) {
  const char* subr = "bvh->creature";
  require(scm_is_string(file), file, 1, subr, "string");
  require(scm_is_false(limits) || scm_is_string(limits), limits, 2, subr, "string or #f");
  require(scm_is_false(name) || is_name(name), name, 3, subr, "name or #f");
  require(scm_is_real(strength) && std::isfinite(scm_to_double(strength)) && scm_to_double(strength) >= 0 &&
              scm_to_double(strength) <= 1e3,
          strength, 4, subr, "real number in [0, 1000]");
  return guarded(subr, [&] {
    sim::BvhCreatureOptions opt;
    opt.strength = scm_to_double(strength);
    sim::CreatureDef def;
    if (scm_is_false(name)) {
      def = sim::bvh_to_creature_file(to_string(file), scm_is_false(limits) ? "" : to_string(limits), opt);
    } else {
      opt.name = to_string(name);
      def = sim::bvh_to_creature_file(to_string(file), scm_is_false(limits) ? "" : to_string(limits), opt);
      def.name = opt.name;
    }
    sim::validate(def);
    register_creature(def);
    return wrap_creature(std::move(def));
  });
}

/// (%creature-with-clip CR FILE): CR with the BVH clip FILE as its reference clip (the "phase"
/// and "(ref L J)" sensors), named CR's name + "+" + the file's stem and registered.
SCM prim_creature_with_clip(SCM c, SCM file) {
  const char* subr = "track-task";
  require(is_creature(c), c, 1, subr, "creature");
  require(scm_is_string(file), file, 2, subr, "string");
  return guarded(subr, [&] {
    sim::CreatureDef def = creature_of(c).def;
    const std::string path = to_string(file);
    const sim::BvhSkeleton clip = sim::read_bvh_file(path);
    std::string stem = std::filesystem::path(path).stem().string();
    for (char& ch : stem)
      if (ch == ' ' || ch == '\t' || ch == '(' || ch == ')' || ch == ';' || ch == '"') ch = '_';
    def.reference = sim::reference_clip(def, clip, stem);
    def.name += "+" + stem;
    sim::validate(def);
    register_creature(def);
    return wrap_creature(std::move(def));
  });
}

/// (%creature-clip-seconds CR): the length of CR's reference clip in seconds, or #f.
SCM prim_creature_clip_seconds(SCM c) {
  require(is_creature(c), c, 1, "creature-clip-seconds", "creature");
  const sim::ReferenceClip& r = creature_of(c).def.reference;
  return r.frames > 0 ? scm_from_double(r.duration()) : SCM_BOOL_F;
}

/// (%creature-clip-lowest-root CR): the lowest height of the root body's centre over CR's
/// reference clip, or #f without a clip.
SCM prim_creature_clip_lowest_root(SCM c) {
  require(is_creature(c), c, 1, "creature-clip-lowest-root", "creature");
  const sim::ReferenceClip& r = creature_of(c).def.reference;
  if (r.frames <= 0) return SCM_BOOL_F;
  double low = r.root.front().y;
  for (const sim::Vec3& p : r.root) low = std::min(low, p.y);
  return scm_from_double(low);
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
  require(is_list_of(settings, is_settings_entry), settings, 2, subr, "alist of (SYMBOL . VALUE)");
  return guarded(subr, [&] {
    sim::TaskDef t = task_def_of(def).def;
    for (SCM s = settings; scm_is_pair(s); s = SCM_CDR(s))
      apply_setting(t, to_string(SCM_CAR(SCM_CAR(s))), SCM_CDR(SCM_CAR(s)));
    sim::validate(t.world);
    sim::validate(t.creature);
    sim::validate(t.scene);
    sim::validate(t.episode);
    if (t.episode.fallen_on && t.episode.fallen_contact_on && t.creature.feet.empty())
      throw UsageError("the fallen setting's contact clause needs a creature with feet; " + t.creature.name +
                       " has none (use a FRACTION alone)");
    return wrap_task_def(std::move(t));
  });
}

/// (%task-def-settings DEF): the full settings alist.
SCM prim_task_settings(SCM def) {
  require(is_task_def(def), def, 1, "task-settings", "task definition");
  return guarded("task-settings", [&] { return settings_of(task_def_of(def).def); });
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
  if (scm_is_false(g_creature_type)) {
    g_creature_type = scm_permanent_object(scm_make_foreign_object_type(
        scm_from_utf8_symbol("creature"), scm_list_1(scm_from_utf8_symbol("box")), finalize_creature));
    g_task_type = scm_permanent_object(scm_make_foreign_object_type(
        scm_from_utf8_symbol("task-def"), scm_list_1(scm_from_utf8_symbol("box")), finalize_task));
  }
  scm_c_define("<creature>", g_creature_type);
  scm_c_export("<creature>", nullptr);
  scm_c_define("<task-def>", g_task_type);
  scm_c_export("<task-def>", nullptr);
  define_primitive("%sims-creature", 0, 0, 0, reinterpret_cast<scm_t_subr>(prim_sims_creature));
  define_primitive("%bvh->creature", 4, 0, 0, reinterpret_cast<scm_t_subr>(prim_bvh_creature));
  define_primitive("%creature-with-clip", 2, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_with_clip));
  define_primitive("%creature-clip-seconds", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_clip_seconds));
  define_primitive("%creature-clip-lowest-root", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_clip_lowest_root));
  define_primitive("%creature?", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_p));
  define_primitive("%creature-name", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_name));
  define_primitive("%creature-dofs", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_dofs));
  define_primitive("%creature-bodies", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_bodies));
  define_primitive("%creature-mass", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_mass));
  define_primitive("%creature-height", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_height));
  define_primitive("%creature-length", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_length));
  define_primitive("%creature-feet", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_feet));
  define_primitive("%creature-stance-problem", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_creature_stance));
  define_primitive("%walk-task-def", 0, 0, 0, reinterpret_cast<scm_t_subr>(prim_walk_task));
  define_primitive("%beam-task-def", 0, 0, 0, reinterpret_cast<scm_t_subr>(prim_beam_task));
  define_primitive("%task-def?", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_task_p));
  define_primitive("%task-def-with", 2, 0, 0, reinterpret_cast<scm_t_subr>(prim_task_with));
  define_primitive("%task-def-settings", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_task_settings));
  define_primitive("%task-def-creature", 1, 0, 0, reinterpret_cast<scm_t_subr>(prim_task_creature));
}

}  // namespace evo::guile
