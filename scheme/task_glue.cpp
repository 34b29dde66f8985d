// scheme/task_glue.cpp: the <creature> and <task-def> foreign objects and their primitives.
//
// A <task-def> is sim's TaskDef (world, creature, scene, episode). It is changed only through
// (%task-def-with DEF SETTINGS), which returns a new definition; SETTINGS is an alist whose
// keys are the rows of kTaskSettings below (docs/scheme.md, "Task settings").
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <string_view>

namespace evo::guile {
namespace {

SCM g_creature_type = SCM_BOOL_F;
SCM g_task_type = SCM_BOOL_F;


/// The value of setting `key` as a finite real; throws UsageError otherwise.
double real_setting(const std::string& key, SCM v) { return finite_real("task setting " + key, v); }

/// The value of setting `key` as an int in [lo, hi]; throws UsageError otherwise.
int int_setting(const std::string& key, SCM v, int lo, int hi) { return int_in("task setting " + key, v, lo, hi); }

/// A #(x y z) vector or (x y z) list of finite reals; throws UsageError otherwise.
sim::Vec3 vec3_setting(const std::string& key, SCM v) { return finite_vec3("task setting " + key, v); }

/// The symbols of WorldDef::Friction.
const SymbolName<sim::WorldDef::Friction> kFrictionNames[] = {
    {sim::WorldDef::Friction::ForceLimit, "force-limit"},
    {sim::WorldDef::Friction::Coulomb, "coulomb"},
};

/// The symbols of WorldDef::Solver (quickstep takes an iteration count: (quickstep N)).
const SymbolName<sim::WorldDef::Solver> kSolverNames[] = {
    {sim::WorldDef::Solver::Step, "step"},
    {sim::WorldDef::Solver::QuickStep, "quickstep"},
    {sim::WorldDef::Solver::Auto, "auto"},
};

/// The symbols of SceneEnding::Kind, as scene descriptions spell their clauses.
const SymbolName<sim::SceneEnding::Kind> kEndingNames[] = {
    {sim::SceneEnding::Kind::Touch, "touch"},
    {sim::SceneEnding::Kind::Pass, "pass"},
};

/// A #(w x y z) unit quaternion; throws UsageError otherwise.
sim::Quat quat_setting(const std::string& what, SCM v) {
  if (!is_real_sequence(v)) throw UsageError(what + " must be #(w x y z)");
  std::vector<double> d = to_doubles(v);
  if (d.size() != 4) throw UsageError(what + " must have four numbers #(w x y z)");
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
  if (!std::isfinite(n) || n == 0) throw UsageError(what + " must be a finite, non-zero quaternion");
  return {d[0] / n, d[1] / n, d[2] / n, d[3] / n};
}

/// A #(w x y z) vector. Never raises.
SCM quat_to_scm(const sim::Quat& q) {
  SCM out = scm_c_make_vector(4, SCM_BOOL_F);
  scm_c_vector_set_x(out, 0, scm_from_double(q.w));
  scm_c_vector_set_x(out, 1, scm_from_double(q.x));
  scm_c_vector_set_x(out, 2, scm_from_double(q.y));
  scm_c_vector_set_x(out, 3, scm_from_double(q.z));
  return out;
}

/// The scene of a description (NAME CLAUSE ...), each CLAUSE (floor HEIGHT),
/// (box TAG #(SX SY SZ) #(X Y Z) [#(W X Y Z)]), (touch TAG EXIT) or (pass #(X Y Z) #(NX NY NZ)
/// EXIT) (docs/scheme.md, "Scenes"), placed for `c`; throws UsageError on a malformed one.
sim::SceneDef scene_from_description(SCM v, const sim::CreatureDef& c) {
  const std::string form = "task setting scene: ";
  if (scm_ilength(v) < 1 || !is_name(SCM_CAR(v)))
    throw UsageError(form + "a scene description must be a list (NAME CLAUSE ...)");
  sim::SceneDef s;
  s.name = to_string(SCM_CAR(v));
  if (s.name == "ground" || s.name == "beam")
    throw UsageError(form + "ground and beam are the built-in scenes; name a described scene otherwise");
  for (SCM r = SCM_CDR(v); scm_is_pair(r); r = SCM_CDR(r)) {
    SCM cl = SCM_CAR(r);
    const long n = scm_ilength(cl);
    const std::string head = n >= 1 && is_name(SCM_CAR(cl)) ? to_string(SCM_CAR(cl)) : "";
    auto arg = [&](int i) { return scm_list_ref(cl, scm_from_int(i)); };
    auto exit_of = [&](SCM e) {
      sim::ExitReason r{};
      if (!is_name(e) || !sim::find_exit_reason(to_string(e), &r) || r == sim::ExitReason::Completed)
        throw UsageError(form + "an ending's exit must be an exit reason's name other than completed");
      return r;
    };
    if (head == "floor" && n == 2) {
      s.floor_height = real_setting("scene (floor HEIGHT)", arg(1));
      s.rest_on_floor = true;
    } else if (head == "box" && (n == 4 || n == 5) && is_name(arg(1))) {
      sim::SceneBox b;
      b.tag = to_string(arg(1));
      b.size = vec3_setting("scene (box TAG SIZE ...)", arg(2));
      b.position = vec3_setting("scene (box TAG SIZE POSITION)", arg(3));
      if (n == 5) b.orientation = quat_setting("task setting scene (box ... ORIENTATION)", arg(4));
      s.boxes.push_back(b);
    } else if (head == "touch" && n == 3 && is_name(arg(1))) {
      sim::SceneEnding e;
      e.kind = sim::SceneEnding::Kind::Touch;
      e.tag = to_string(arg(1));
      e.exit = exit_of(arg(2));
      s.endings.push_back(e);
    } else if (head == "pass" && n == 4) {
      sim::SceneEnding e;
      e.kind = sim::SceneEnding::Kind::Pass;
      e.tag.clear();
      e.point = vec3_setting("scene (pass POINT ...)", arg(1));
      e.normal = vec3_setting("scene (pass POINT NORMAL EXIT)", arg(2));
      e.exit = exit_of(arg(3));
      s.endings.push_back(e);
    } else {
      throw UsageError(form + "each clause must be (floor HEIGHT), (box TAG #(SX SY SZ) #(X Y Z) [#(W X Y Z)]), "
                       "(touch TAG EXIT) or (pass #(X Y Z) #(NX NY NZ) EXIT)");
    }
  }
  sim::place_creature(s, c);
  sim::validate(s);
  return s;
}

/// The description of a described scene (the inverse of scene_from_description). Never raises.
SCM scene_description(const sim::SceneDef& s) {
  SCM out = SCM_EOL;
  auto add = [&](SCM clause) { out = scm_cons(clause, out); };
  add(make_symbol(s.name));
  if (s.rest_on_floor) add(scm_list_2(scm_from_utf8_symbol("floor"), scm_from_double(s.floor_height)));
  for (const sim::SceneBox& b : s.boxes) {
    SCM box = scm_list_4(scm_from_utf8_symbol("box"), make_symbol(b.tag), vec3_to_scm(b.size), vec3_to_scm(b.position));
    if (b.orientation != sim::Quat{}) box = scm_append(scm_list_2(box, scm_list_1(quat_to_scm(b.orientation))));
    add(box);
  }
  for (const sim::SceneEnding& e : s.endings) {
    SCM kind = scm_from_utf8_symbol(symbol_of(kEndingNames, e.kind));
    SCM exit = make_symbol(sim::exit_reason_name(e.exit));
    add(e.kind == sim::SceneEnding::Kind::Touch ? scm_list_3(kind, make_symbol(e.tag), exit)
                                                 : scm_list_4(kind, vec3_to_scm(e.point), vec3_to_scm(e.normal), exit));
  }
  return scm_reverse(out);
}

/// The height and width of the scene's beam (the first box tagged "beam"); without one, the
/// beam scene's defaults (what task-settings has always reported for a ground scene).
double beam_height_of(const sim::SceneDef& s) {
  const sim::SceneBox* b = sim::find_box(s, "beam");
  return b ? b->size.y : sim::kBeamHeight;
}
double beam_width_of(const sim::SceneDef& s) {
  const sim::SceneBox* b = sim::find_box(s, "beam");
  return b ? b->size.x : sim::kBeamWidth;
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

/// One task setting: its key, what it accepts (docs/scheme.md, "Task settings", lists the
/// same), how it changes a TaskDef and how it reads back. The table below is the one place a
/// setting is defined: %task-def-with, %task-def-settings, the unknown-key error,
/// (task-setting-names) and make-task's and task-with's keywords all come from it.
struct TaskSetting {
  const char* key;   ///< the symbol in a settings alist and the keyword of make-task and task-with
  const char* doc;   ///< the values it accepts and what they do
  void (*apply)(sim::TaskDef& t, const std::string& key, SCM v);  ///< throws UsageError on a bad value
  SCM (*read)(const sim::TaskDef& t);  ///< its value in %task-def-settings; nullptr: not reported
};

using sim::TaskDef;

/// A setting that is #f (the constraint is off) or a real (it is on, with that value): the
/// episode's flag `On` and its value `Value`.
template <bool sim::EpisodeDef::*On, double sim::EpisodeDef::*Value>
struct OptionalReal {
  static void apply(TaskDef& t, const std::string& key, SCM v) {
    t.episode.*On = scm_is_true(v);
    if (t.episode.*On) t.episode.*Value = real_setting(key, v);
  }
  static SCM read(const TaskDef& t) { return t.episode.*On ? scm_from_double(t.episode.*Value) : SCM_BOOL_F; }
};
using MaxHeightSetting = OptionalReal<&sim::EpisodeDef::max_height_on, &sim::EpisodeDef::max_height_factor>;
using ForwardSetting = OptionalReal<&sim::EpisodeDef::forward_on, &sim::EpisodeDef::forward_min>;
using HorizontalSetting = OptionalReal<&sim::EpisodeDef::horizontal_on, &sim::EpisodeDef::horizontal_min>;

const TaskSetting kTaskSettings[] = {
    {"max-steps", "an integer in [1, 1e8]: the episode length in steps",
     [](TaskDef& t, const std::string& k, SCM v) { t.episode.max_steps = int_setting(k, v, 1, 100000000); },
     [](const TaskDef& t) { return scm_from_int(t.episode.max_steps); }},
    {"gravity", "a real (Y acceleration) or #(X Y Z), m/s^2",
     [](TaskDef& t, const std::string& k, SCM v) {
       t.world.gravity = scm_is_real(v) ? sim::Vec3{0.0, real_setting(k, v), 0.0} : vec3_setting(k, v);
     },
     [](const TaskDef& t) { return vec3_to_scm(t.world.gravity); }},
    {"step", "a real: the simulation step in seconds",
     [](TaskDef& t, const std::string& k, SCM v) { t.world.step = real_setting(k, v); },
     [](const TaskDef& t) { return scm_from_double(t.world.step); }},
    {"creature", "a creature; the scene places it again (sim::place_creature)",
     [](TaskDef& t, const std::string&, SCM v) {
       if (!is_creature(v)) throw UsageError("task setting creature must be a creature");
       const bool balance = t.creature.balance_sensors;
       t.creature = creature_of(v).def;
       // The task's sensor choice survives a change of figure (stand-task on a BVH humanoid).
       if (balance && !t.creature.balance_sensors) set_balance_sensors(t.creature, true);
       sim::place_creature(t.scene, t.creature);
     },
     nullptr},
    {"scene", "ground, beam, or a scene description (NAME CLAUSE ...)",
     [](TaskDef& t, const std::string&, SCM v) {
       const std::string kind = is_name(v) ? to_string(v) : "";
       const sim::SceneDef before = t.scene;  // the start outlives a change of scene
       if (kind == "ground") t.scene = sim::ground_scene();
       else if (kind == "beam") t.scene = sim::beam_scene(t.creature);
       else if (scm_is_pair(v)) t.scene = scene_from_description(v, t.creature);
       else throw UsageError("task setting scene must be ground, beam or a scene description (NAME CLAUSE ...)");
       t.scene.has_start_height = before.has_start_height;
       t.scene.start_height = before.start_height;
       t.scene.has_start_z = before.has_start_z;
       t.scene.start_z = before.start_z;
       t.scene.has_start_rotation = before.has_start_rotation;
       t.scene.start_rotation = before.start_rotation;
     },
     [](const TaskDef& t) {
       const std::string& n = t.scene.name;
       return n == "ground" || n == "beam" ? make_symbol(n) : scene_description(t.scene);
     }},
    {"beam-height", "a real: the height of the boxes tagged beam (their top; the creature stands on it)",
     [](TaskDef& t, const std::string& k, SCM v) {
       const double h = real_setting(k, v);
       if (h != beam_height_of(t.scene)) sim::set_beam_height(t.scene, h, t.creature);
     },
     [](const TaskDef& t) { return scm_from_double(beam_height_of(t.scene)); }},
    {"beam-width", "a real: the X extent of the boxes tagged beam",
     [](TaskDef& t, const std::string& k, SCM v) {
       const double w = real_setting(k, v);
       if (w != beam_width_of(t.scene)) sim::set_beam_width(t.scene, w);
     },
     [](const TaskDef& t) { return scm_from_double(beam_width_of(t.scene)); }},
    {"target", "#f or #(X Y Z): a point records track the root's distance to",
     [](TaskDef& t, const std::string& k, SCM v) {
       t.scene.has_target = scm_is_true(v);
       if (t.scene.has_target) t.scene.target = vec3_setting(k, v);
     },
     [](const TaskDef& t) { return t.scene.has_target ? vec3_to_scm(t.scene.target) : SCM_BOOL_F; }},
    {"start-height", "#f (the figure starts resting) or H in [0, 1e4]: the root's centre starts H m above the floor (a drop)",
     [](TaskDef& t, const std::string& k, SCM v) {
       t.scene.has_start_height = scm_is_true(v);
       if (!t.scene.has_start_height) return;
       const double h = real_setting(k, v);
       if (!(h >= 0.0 && h <= 1e4)) throw UsageError("task setting start-height must be #f or a height in [0, 1e4] m");
       t.scene.start_height = h;
     },
     [](const TaskDef& t) { return t.scene.has_start_height ? scm_from_double(t.scene.start_height) : SCM_BOOL_F; }},
    {"start-z", "#f (the figure starts where it is defined) or Z in [-1e4, 1e4]: the root's centre starts at Z (appendix C: 1)",
     [](TaskDef& t, const std::string& k, SCM v) {
       t.scene.has_start_z = scm_is_true(v);
       if (!t.scene.has_start_z) return;
       const double z = real_setting(k, v);
       if (!(z >= -1e4 && z <= 1e4)) throw UsageError("task setting start-z must be #f or a Z in [-1e4, 1e4] m");
       t.scene.start_z = z;
     },
     [](const TaskDef& t) { return t.scene.has_start_z ? scm_from_double(t.scene.start_z) : SCM_BOOL_F; }},
    {"start-rotation",
     "#f, a unit quaternion #(W X Y Z), or (ORDER A B C): BVH Euler angles in degrees, ORDER the axes in channel "
     "order (appendix C's root: (yzx 90 0 90)); the figure starts rigidly rotated about the root's centre",
     [](TaskDef& t, const std::string& k, SCM v) {
       t.scene.has_start_rotation = scm_is_true(v);
       if (!t.scene.has_start_rotation) return;
       const std::string what = "task setting " + k + " must be #f, a unit quaternion #(W X Y Z) or (ORDER A B C)";
       if (scm_is_vector(v) && scm_c_vector_length(v) == 4) {
         double q[4];
         for (size_t i = 0; i < 4; ++i) q[i] = real_setting(k, scm_c_vector_ref(v, i));
         const double n = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
         if (!(std::fabs(n - 1.0) <= 1e-9)) throw UsageError(what + ": #(W X Y Z) is not of unit length");
         t.scene.start_rotation = {q[0], q[1], q[2], q[3]};
       } else if (scm_is_true(scm_list_p(v)) && scm_ilength(v) == 4 && is_name(SCM_CAR(v))) {
         double deg[3];
         SCM a = SCM_CDR(v);
         for (int i = 0; i < 3; ++i, a = SCM_CDR(a)) deg[i] = real_setting(k, SCM_CAR(a));
         t.scene.start_rotation = sim::bvh_euler_to_quat(to_string(SCM_CAR(v)), deg);
       } else {
         throw UsageError(what);
       }
     },
     [](const TaskDef& t) {
       if (!t.scene.has_start_rotation) return SCM_BOOL_F;
       const sim::Quat& q = t.scene.start_rotation;
       SCM out = scm_c_make_vector(4, SCM_BOOL_F);
       scm_c_vector_set_x(out, 0, scm_from_double(q.w));
       scm_c_vector_set_x(out, 1, scm_from_double(q.x));
       scm_c_vector_set_x(out, 2, scm_from_double(q.y));
       scm_c_vector_set_x(out, 3, scm_from_double(q.z));
       return out;
     }},
    {"score-by", "final-z (appendix A: the root's final Z) or target (5.4: its final distance to the task's target; "
                 "needs a target): what thesis-base-fitness scores",
     [](TaskDef& t, const std::string& k, SCM v) {
       const std::string s = is_name(v) ? to_string(v) : "";
       if (s != "final-z" && s != "target") throw UsageError("task setting " + k + " must be final-z or target");
       t.scene.score_by_target = s == "target";
     },
     [](const TaskDef& t) { return make_symbol(t.scene.score_by_target ? "target" : "final-z"); }},
    {"max-height", "#f or a FACTOR of the standing height the root must stay under",
     MaxHeightSetting::apply, MaxHeightSetting::read},
    {"inactivity", "#f, (PERIOD MIN-MOVE) in metres or (PERIOD MIN-MOVE body-lengths)",
     [](TaskDef& t, const std::string& key, SCM v) {
       sim::EpisodeDef& e = t.episode;
       e.inactivity_on = scm_is_true(v);
       if (!e.inactivity_on) return;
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
     },
     [](const TaskDef& t) {
       const sim::EpisodeDef& e = t.episode;
       return !e.inactivity_on ? SCM_BOOL_F
              : e.inactivity_min_move_lengths > 0
                  ? scm_list_3(scm_from_int(e.inactivity_period), scm_from_double(e.inactivity_min_move_lengths),
                               scm_from_utf8_symbol("body-lengths"))
                  : scm_list_2(scm_from_int(e.inactivity_period), scm_from_double(e.inactivity_min_move));
     }},
    {"forward", "#f or the least (body Z . world Z) allowed",
     ForwardSetting::apply, ForwardSetting::read},
    {"horizontal", "#f or the least (body Y . world Y) allowed",
     HorizontalSetting::apply, HorizontalSetting::read},
    {"ground-contact", "#t or #f: the scene's touch endings are in force (the beam scene's: touching the plane)",
     [](TaskDef& t, const std::string&, SCM v) { t.episode.ground_contact_on = scm_is_true(v); },
     [](const TaskDef& t) { return scm_from_bool(t.episode.ground_contact_on); }},
    {"fallen", "#f, a FRACTION of the standing height in (0, 1], or (FRACTION contact)",
     [](TaskDef& t, const std::string& key, SCM v) {
       // The root below FRACTION of the standing height, and with `contact` also a non-foot
       // body touching the plane or a scene box.
       sim::EpisodeDef& e = t.episode;
       e.fallen_on = scm_is_true(v);
       e.fallen_contact_on = false;
       if (!e.fallen_on) return;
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
     },
     [](const TaskDef& t) {
       const sim::EpisodeDef& e = t.episode;
       return !e.fallen_on ? SCM_BOOL_F
              : e.fallen_contact_on ? scm_list_2(scm_from_double(e.fallen_fraction), scm_from_utf8_symbol("contact"))
                                    : scm_from_double(e.fallen_fraction);
     }},
    {"off-clip", "#f or the largest distance in metres, in (0, 1e4], of the root from the reference clip's root",
     [](TaskDef& t, const std::string& key, SCM v) {
       sim::EpisodeDef& e = t.episode;
       e.off_clip_on = scm_is_true(v);
       if (!e.off_clip_on) return;
       const double d = real_setting(key, v);
       if (!(d > 0 && d <= 1e4)) throw UsageError("task setting off-clip must be #f or a distance in (0, 1e4] metres");
       e.off_clip_distance = d;
     },
     [](const TaskDef& t) {
       return t.episode.off_clip_on ? scm_from_double(t.episode.off_clip_distance) : SCM_BOOL_F;
     }},
    {"clip-start", "the reference clip's time at the start, seconds in [0, 1e6]: the figure starts in the clip's pose there (reference state initialisation)",
     [](TaskDef& t, const std::string& key, SCM v) {
       const double s = real_setting(key, v);
       if (!(s >= 0 && s <= 1e6)) throw UsageError("task setting clip-start must be a time in [0, 1e6] seconds");
       t.episode.clip_start = s;
     },
     [](const TaskDef& t) { return scm_from_double(t.episode.clip_start); }},
    {"clip-velocities", "#t or #f: start with the reference clip's velocities at clip-start, not at rest",
     [](TaskDef& t, const std::string&, SCM v) {
       if (!scm_is_bool(v)) throw UsageError("task setting clip-velocities must be #t or #f");
       t.episode.clip_velocities = scm_is_true(v);
     },
     [](const TaskDef& t) { return scm_from_bool(t.episode.clip_velocities); }},
    {"friction", "#f (infinite, appendix F's dInfinity) or a number >= 0",
     [](TaskDef& t, const std::string& k, SCM v) {
       // A number must be a real friction bound, so a negative one is refused rather
       // than read as infinite (WorldDef::mu < 0).
       if (scm_is_false(v)) {
         t.world.mu = -1.0;
         return;
       }
       const double mu = real_setting(k, v);
       if (mu < 0.0) throw UsageError("task setting friction must be #f (infinite) or a number >= 0");
       t.world.mu = mu;
     },
     [](const TaskDef& t) { return t.world.mu < 0 ? SCM_BOOL_F : scm_from_double(t.world.mu); }},
    {"friction-model", "force-limit (ODE's default: a finite friction bounds each contact by that many newtons) or coulomb (by friction times the contact's normal force) (docs/sim.md, \"Friction\")",
     [](TaskDef& t, const std::string&, SCM v) {
       sim::WorldDef::Friction f{};
       if (!is_name(v) || !value_of(kFrictionNames, to_string(v), &f))
         throw UsageError("task setting friction-model must be force-limit or coulomb");
       t.world.friction = f;
     },
     [](const TaskDef& t) { return scm_from_utf8_symbol(symbol_of(kFrictionNames, t.world.friction)); }},
    {"motor-gain", "a real: the joint motors' gain",
     [](TaskDef& t, const std::string& k, SCM v) { t.creature.motor_gain = real_setting(k, v); },
     [](const TaskDef& t) { return scm_from_double(t.creature.motor_gain); }},
    {"motor-fmax", "a real: the joint motors' force limit",
     [](TaskDef& t, const std::string& k, SCM v) { t.creature.motor_fmax = real_setting(k, v); },
     [](const TaskDef& t) { return scm_from_double(t.creature.motor_fmax); }},
    {"constraints-fail", "#t or #f: a constraint exit also fails the run (thesis 5.2's first variant)",
     [](TaskDef& t, const std::string&, SCM v) { t.episode.constraints_fail = scm_is_true(v); },
     [](const TaskDef& t) { return scm_from_bool(t.episode.constraints_fail); }},
    {"trace", "a list of channel names to record each step",
     [](TaskDef& t, const std::string&, SCM v) {
       if (!is_list_of(v, is_name)) throw UsageError("task setting trace must be a list of channel names");
       t.episode.trace = to_strings(v);
     },
     [](const TaskDef& t) { return make_string_list(t.episode.trace); }},
    {"episode-seconds", "#f (no budget) or seconds > 0 of wall clock per episode (past it: out-of-time)",
     [](TaskDef& t, const std::string& k, SCM v) {
       if (scm_is_false(v)) {
         t.episode.wall_seconds = 0.0;
         return;
       }
       const double s = real_setting(k, v);
       if (!(s > 0.0)) throw UsageError("task setting episode-seconds must be #f (no budget) or a number of seconds > 0");
       t.episode.wall_seconds = s;
     },
     [](const TaskDef& t) { return t.episode.wall_seconds > 0 ? scm_from_double(t.episode.wall_seconds) : SCM_BOOL_F; }},
    {"solver", "step, auto or (quickstep ITERATIONS) (docs/sim.md, \"Solver choice\")",
     [](TaskDef& t, const std::string& k, SCM v) {
       sim::WorldDef::Solver s{};
       if (is_name(v) && value_of(kSolverNames, to_string(v), &s) && s != sim::WorldDef::Solver::QuickStep) {
         t.world.solver = s;
       } else if (scm_ilength(v) == 2 && is_name(SCM_CAR(v)) && value_of(kSolverNames, to_string(SCM_CAR(v)), &s) &&
                  s == sim::WorldDef::Solver::QuickStep) {
         t.world.solver = s;
         t.world.quickstep_iterations = int_setting(k, SCM_CADR(v), 1, 1000);
       } else {
         throw UsageError("task setting solver must be step, auto or (quickstep ITERATIONS)");
       }
     },
     [](const TaskDef& t) {
       SCM name = scm_from_utf8_symbol(symbol_of(kSolverNames, t.world.solver));
       return t.world.solver == sim::WorldDef::Solver::QuickStep
                  ? scm_list_2(name, scm_from_int(t.world.quickstep_iterations))
                  : name;
     }},
    {"nonfoot-contacts", "an integer in [0, 16]: contact points per pair for non-foot bodies (0: as feet)",
     [](TaskDef& t, const std::string& k, SCM v) { t.world.nonfoot_contacts_per_pair = int_setting(k, v, 0, 16); },
     [](const TaskDef& t) { return scm_from_int(t.world.nonfoot_contacts_per_pair); }},
    {"balance-sensors", "#t or #f: the creature offers the balance inputs (foot contacts, root pitch and roll, velocities, centre of mass)",
     [](TaskDef& t, const std::string&, SCM v) {
       if (!scm_is_bool(v)) throw UsageError("task setting balance-sensors must be #t or #f");
       set_balance_sensors(t.creature, scm_is_true(v));
     },
     [](const TaskDef& t) { return scm_from_bool(t.creature.balance_sensors); }},
    {"pushes", "#f or (NEWTONS INTERVAL-SECONDS [DURATION-SECONDS]): seeded pushes on the root (docs/sim.md, \"Pushes\")",
     [](TaskDef& t, const std::string& key, SCM v) {
       sim::EpisodeDef& e = t.episode;
       if (scm_is_false(v)) {
         e.push_force = 0.0;
         return;
       }
       const long n = scm_ilength(v);
       if (n != 2 && n != 3)
         throw UsageError("task setting pushes must be #f or (NEWTONS INTERVAL-SECONDS [DURATION-SECONDS])");
       const double f = real_setting(key, SCM_CAR(v)), i = real_setting(key, SCM_CADR(v));
       const double d = n == 3 ? real_setting(key, SCM_CADDR(v)) : std::min(0.2, i / 2);
       if (!(f > 0 && f <= 1e5)) throw UsageError("task setting pushes: NEWTONS must be in (0, 1e5]");
       if (!(i > 0 && i <= 1e4)) throw UsageError("task setting pushes: INTERVAL-SECONDS must be in (0, 1e4]");
       if (!(d > 0 && d < i))
         throw UsageError("task setting pushes: DURATION-SECONDS must be positive and shorter than the interval");
       e.push_force = f;
       e.push_interval = i;
       e.push_duration = d;
     },
     [](const TaskDef& t) {
       const sim::EpisodeDef& e = t.episode;
       return e.push_force > 0 ? scm_list_3(scm_from_double(e.push_force), scm_from_double(e.push_interval),
                                            scm_from_double(e.push_duration))
                               : SCM_BOOL_F;
     }},
    {"push-seed", "an integer in [0, 2147483647]: the seed of the pushes' directions and times",
     [](TaskDef& t, const std::string&, SCM v) {
       if (!is_int_in(v, 0, 2147483647)) throw UsageError("task setting push-seed must be an integer in [0, 2147483647]");
       t.episode.push_seed = static_cast<uint64_t>(scm_to_int(v));
     },
     [](const TaskDef& t) { return scm_from_uint64(t.episode.push_seed); }},
    {"gait", "(DWELL TIMEOUT FIRST): the gait latch's dwell and timeout in seconds and the first stance foot, left or right (docs/sim.md, \"Gait sensors\")",
     [](TaskDef& t, const std::string& k, SCM v) {
       if (scm_ilength(v) != 3 || !is_name(SCM_CADDR(v)))
         throw UsageError("task setting gait must be (DWELL TIMEOUT FIRST), FIRST left or right");
       const std::string first = to_string(SCM_CADDR(v));
       if (first != "left" && first != "right") throw UsageError("task setting gait: FIRST must be left or right, not " + first);
       t.episode.gait_dwell = real_setting(k, SCM_CAR(v));
       t.episode.gait_timeout = real_setting(k, SCM_CADR(v));
       t.episode.gait_first_stance = first == "left" ? -1 : 1;
     },
     [](const TaskDef& t) {
       return scm_list_3(scm_from_double(t.episode.gait_dwell), scm_from_double(t.episode.gait_timeout),
                         scm_from_utf8_symbol(t.episode.gait_first_stance < 0 ? "left" : "right"));
     }},
    {"control", "joint, simbicon or residual: how the genomes drive the figure (docs/sim.md, \"Control modes\")",
     [](TaskDef& t, const std::string&, SCM v) {
       using C = sim::EpisodeDef::Control;
       const std::string c = is_name(v) ? to_string(v) : "";
       if (c != "joint" && c != "simbicon" && c != "residual")
         throw UsageError("task setting control must be joint, simbicon or residual");
       t.episode.control = c == "joint" ? C::Joint : c == "simbicon" ? C::Simbicon : C::Residual;
     },
     [](const TaskDef& t) {
       using C = sim::EpisodeDef::Control;
       const C c = t.episode.control;
       return scm_from_utf8_symbol(c == C::Joint ? "joint" : c == C::Simbicon ? "simbicon" : "residual");
     }},
    {"simbicon-torso-gains", "(KP KD): the SIMBICON mode's torso gains, N m/rad and N m s/rad (docs/sim.md, \"Control modes\")",
     [](TaskDef& t, const std::string& k, SCM v) {
       if (scm_ilength(v) != 2) throw UsageError("task setting simbicon-torso-gains must be (KP KD)");
       t.episode.simbicon_torso_kp = real_setting(k, SCM_CAR(v));
       t.episode.simbicon_torso_kd = real_setting(k, SCM_CADR(v));
     },
     [](const TaskDef& t) {
       return scm_list_2(scm_from_double(t.episode.simbicon_torso_kp), scm_from_double(t.episode.simbicon_torso_kd));
     }},
};

/// The keys of kTaskSettings, space-separated, for error messages.
std::string task_setting_keys() {
  std::string out;
  for (const TaskSetting& s : kTaskSettings) out += (out.empty() ? "" : " ") + std::string(s.key);
  return out;
}

/// Applies one (KEY . VALUE) setting to `t`.
void apply_setting(sim::TaskDef& t, const std::string& key, SCM v) {
  for (const TaskSetting& s : kTaskSettings)
    if (key == s.key) return s.apply(t, key, v);
  throw UsageError("unknown task setting " + key + "; known: " + task_setting_keys());
}

/// The full settings alist of `t`: every setting of kTaskSettings that reads back, in table
/// order. Never raises.
SCM settings_of(const sim::TaskDef& t) {
  SCM out = SCM_EOL;
  for (size_t i = std::size(kTaskSettings); i-- > 0;)
    if (kTaskSettings[i].read) out = scm_cons(scm_cons(scm_from_utf8_symbol(kTaskSettings[i].key), kTaskSettings[i].read(t)), out);
  return out;
}

/// (%task-setting-table): ((KEY DOC REPORTED?) ...) in table order.
SCM prim_task_setting_table() {
  return guarded("task-setting-table", [&] {
    SCM out = SCM_EOL;
    for (size_t i = std::size(kTaskSettings); i-- > 0;)
      out = scm_cons(scm_list_3(scm_from_utf8_symbol(kTaskSettings[i].key), scm_from_utf8_string(kTaskSettings[i].doc),
                                scm_from_bool(kTaskSettings[i].read != nullptr)),
                     out);
    return out;
  });
}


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
    for (SCM s = settings; scm_is_pair(s); s = SCM_CDR(s))
      apply_setting(t, to_string(SCM_CAR(SCM_CAR(s))), SCM_CDR(SCM_CAR(s)));
    sim::validate(t);
    if (t.episode.fallen_on && t.episode.fallen_contact_on && t.creature.feet.empty())
      throw UsageError("the fallen setting's contact clause needs a creature with feet; " + t.creature.name +
                       " has none (use a FRACTION alone)");
    if ((t.episode.clip_start != 0.0 || t.episode.clip_velocities) && t.creature.reference.frames == 0)
      throw UsageError("the clip-start and clip-velocities settings need a creature with a reference clip (a track-task's); " +
                       t.creature.name + " has none");
    if (t.episode.control == sim::EpisodeDef::Control::Residual && t.creature.reference.frames == 0)
      throw UsageError("the residual control mode needs a creature with a reference clip (a track-task's); " +
                       t.creature.name + " has none");
    if (t.episode.off_clip_on && t.creature.reference.frames == 0)
      throw UsageError("the off-clip setting needs a creature with a reference clip (a track-task's); " +
                       t.creature.name + " has none");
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
  define_foreign_type(g_creature_type, "creature", {"box"}, delete_box<CreatureBox>);
  define_foreign_type(g_task_type, "task-def", {"box"}, delete_box<TaskDefBox>);
  define_primitive("%sims-creature", prim_sims_creature);
  define_primitive("%bvh->creature", prim_bvh_creature);
  define_primitive("%deepmimic->creature", prim_deepmimic_creature);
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
