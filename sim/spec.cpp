// The definitions as data (sim/spec.hpp): the tables of WorldDef, SceneDef and EpisodeDef,
// every field a row, and the task settings. Adding a field to one of those structs: add its
// row to the struct's table below (the size static_asserts stop the build otherwise), and if
// hosts set it by name, a task setting (often the same row, through `setting`); its range
// goes into the struct's validate().
#include "sim/spec.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>

#include "sim/sim.hpp"
#include "sim/spec_values.hpp"

namespace evo::sim {
namespace {

using namespace detail;

#if defined(__x86_64__) && defined(__GLIBCXX__)
// A new field in one of these structs must be given a row in its table below: these sizes are
// the tripwire.
static_assert(sizeof(WorldDef) == 168, "WorldDef changed: give the new field a row in sim/spec.cpp");
static_assert(sizeof(SceneBox) == 112, "SceneBox changed: give the new field a place in sim/spec.cpp's box datum");
static_assert(sizeof(SceneEnding) == 96, "SceneEnding changed: give the new field a place in sim/spec.cpp's ending datum");
static_assert(sizeof(SceneDef) == 224, "SceneDef changed: give the new field a row in sim/spec.cpp");
static_assert(sizeof(EpisodeDef) == 280, "EpisodeDef changed: give the new field a row in sim/spec.cpp");
#endif

// ---------------------------------------------------------------------------
// The definition tables
// ---------------------------------------------------------------------------

const FieldRow<WorldDef> kWorldRows[] = {
    field<&WorldDef::gravity>("gravity", "gravity (m/s^2), #(X Y Z)"),
    field<&WorldDef::step>("step", "simulation step (s)"),
    field<&WorldDef::linear_damping>("linear-damping", "dWorldSetLinearDamping"),
    field<&WorldDef::angular_damping>("angular-damping", "dWorldSetAngularDamping"),
    field<&WorldDef::max_angular_speed>("max-angular-speed", "dWorldSetMaxAngularSpeed (rad/s)"),
    field<&WorldDef::contact_max_correcting_vel>("contact-max-correcting-vel", "dWorldSetContactMaxCorrectingVel (m/s)"),
    field<&WorldDef::contact_surface_layer>("contact-surface-layer", "dWorldSetContactSurfaceLayer (m)"),
    field<&WorldDef::cfm>("cfm", "dWorldSetCFM"),
    field<&WorldDef::erp>("erp", "dWorldSetERP"),
    field<&WorldDef::mu>("mu", "the friction bound; negative: infinite"),
    field<&WorldDef::mu2>("mu2", "second friction (dContactMu2, never set)"),
    field<&WorldDef::bounce>("bounce", "restitution"),
    field<&WorldDef::bounce_vel>("bounce-vel", "minimum incoming speed for a bounce (m/s)"),
    field<&WorldDef::soft_cfm>("soft-cfm", "contact CFM (with soft-cfm-on)"),
    field<&WorldDef::soft_erp>("soft-erp", "contact ERP (with soft-erp-on)"),
    field<&WorldDef::soft_cfm_on>("soft-cfm-on", "dContactSoftCFM in the contact mode"),
    field<&WorldDef::soft_erp_on>("soft-erp-on", "dContactSoftERP in the contact mode"),
    field<&WorldDef::max_contacts_per_pair>("max-contacts-per-pair", "contact points per geom pair"),
    field<&WorldDef::self_collision>("self-collision", "collide creature bodies not joined by a joint"),
    field<&WorldDef::friction>("friction", "the model of a finite mu: force-limit or coulomb"),
    field<&WorldDef::solver>("solver", "the stepper: step, quickstep or auto"),
    field<&WorldDef::quickstep_iterations>("quickstep-iterations", "dWorldSetQuickStepNumIterations"),
    field<&WorldDef::quickstep_w>("quickstep-w", "dWorldSetQuickStepW"),
    field<&WorldDef::nonfoot_contacts_per_pair>("nonfoot-contacts-per-pair", "contact points per pair of non-foot bodies (0: as feet)"),
};

const FieldRow<SceneDef> kSceneRows[] = {
    field<&SceneDef::name>("name", "what settings call the scene"),
    field<&SceneDef::creature_offset>("creature-offset", "added to every body's initial position"),
    field<&SceneDef::floor_height>("floor-height", "the height of the surface the creature starts on"),
    field<&SceneDef::rest_on_floor>("rest-on-floor", "place_creature lifts the creature onto the floor"),
    {"boxes", "the static boxes, (box TAG SIZE POSITION ORIENTATION) each",
     [](SceneDef& s, const Datum& v) {
       if (v.kind != Datum::Kind::List) expected("a list of boxes");
       s.boxes.clear();
       for (const Datum& b : v.items) s.boxes.push_back(box_of(b, false));
     },
     [](const SceneDef& s) {
       std::vector<Datum> items;
       for (const SceneBox& b : s.boxes) items.push_back(box_datum(b, false));
       return Datum::list(std::move(items));
     }},
    {"endings", "the rules that end a run, (KIND TAG POINT NORMAL EXIT) each",
     [](SceneDef& s, const Datum& v) {
       if (v.kind != Datum::Kind::List) expected("a list of endings");
       s.endings.clear();
       for (const Datum& e : v.items) s.endings.push_back(ending_of(e));
     },
     [](const SceneDef& s) {
       std::vector<Datum> items;
       for (const SceneEnding& e : s.endings) items.push_back(ending_datum(e));
       return Datum::list(std::move(items));
     }},
    field<&SceneDef::has_target>("has-target", "whether target is used"),
    field<&SceneDef::target>("target", "a point records track the root's distance to"),
    field<&SceneDef::has_start_height>("has-start-height", "whether start-height is used"),
    field<&SceneDef::start_height>("start-height", "the root's centre starts this high above the floor"),
    field<&SceneDef::has_start_z>("has-start-z", "whether start-z is used"),
    field<&SceneDef::start_z>("start-z", "the root's centre starts at this Z"),
    field<&SceneDef::has_start_rotation>("has-start-rotation", "whether start-rotation is used"),
    field<&SceneDef::start_rotation>("start-rotation", "the figure starts rotated so about its root's centre"),
    field<&SceneDef::score_by_target>("score-by-target", "the thesis's base fitness scores the distance to the target"),
};

const FieldRow<EpisodeDef> kEpisodeRows[] = {
    field<&EpisodeDef::max_steps>("max-steps", "the episode length in steps"),
    field<&EpisodeDef::max_height_on>("max-height-on", "the max-height constraint is on"),
    field<&EpisodeDef::max_height_factor>("max-height-factor", "the root stays under this factor of the standing height"),
    field<&EpisodeDef::inactivity_on>("inactivity-on", "the inactivity constraint is on"),
    field<&EpisodeDef::inactivity_period>("inactivity-period", "steps between inactivity checks"),
    field<&EpisodeDef::inactivity_min_move>("inactivity-min-move", "metres the root must move per period"),
    field<&EpisodeDef::inactivity_min_move_lengths>("inactivity-min-move-lengths", "> 0: the threshold in body lengths"),
    field<&EpisodeDef::fallen_on>("fallen-on", "the fallen constraint is on"),
    field<&EpisodeDef::fallen_fraction>("fallen-fraction", "fraction of the standing height"),
    field<&EpisodeDef::fallen_contact_on>("fallen-contact-on", "a non-foot body touching down is a fall too"),
    field<&EpisodeDef::off_clip_on>("off-clip-on", "the off-clip constraint is on"),
    field<&EpisodeDef::off_clip_distance>("off-clip-distance", "metres from the reference clip's root"),
    field<&EpisodeDef::clip_start>("clip-start", "the reference clip's time at step 0 (s)"),
    field<&EpisodeDef::clip_velocities>("clip-velocities", "start with the clip's velocities at clip-start"),
    field<&EpisodeDef::starts>("starts", "starts per evaluation, evenly spaced over the clip"),
    field<&EpisodeDef::forward_on>("forward-on", "the forward constraint is on"),
    field<&EpisodeDef::forward_min>("forward-min", "the least (body Z . world Z)"),
    field<&EpisodeDef::horizontal_on>("horizontal-on", "the horizontal constraint is on"),
    field<&EpisodeDef::horizontal_min>("horizontal-min", "the least (body Y . world Y)"),
    field<&EpisodeDef::ground_contact_on>("ground-contact-on", "the scene's touch endings are in force"),
    field<&EpisodeDef::constraints_fail>("constraints-fail", "a constraint exit also fails the run"),
    field<&EpisodeDef::push_force>("push-force", "N; 0: no pushes"),
    field<&EpisodeDef::push_interval>("push-interval", "seconds to the first push and between pushes"),
    field<&EpisodeDef::push_duration>("push-duration", "seconds each push lasts"),
    field<&EpisodeDef::push_seed>("push-seed", "the pushes' seed"),
    field<&EpisodeDef::wall_seconds>("wall-seconds", "wall-clock budget per episode (0: none)"),
    field<&EpisodeDef::max_abs_position>("max-abs-position", "health guard: largest body coordinate (m)"),
    field<&EpisodeDef::max_linear_speed>("max-linear-speed", "health guard: largest body speed (m/s)"),
    field<&EpisodeDef::max_angular_speed>("max-angular-speed", "health guard: largest angular speed (rad/s)"),
    field<&EpisodeDef::fail_on_saturated_output>("fail-on-saturated-output", "a saturated genome value fails the run"),
    field<&EpisodeDef::output_limit>("output-limit", "the saturation bound of genome values"),
    field<&EpisodeDef::trace>("trace", "channels recorded each step"),
    field<&EpisodeDef::gait_first_stance>("gait-first-stance", "the stance foot at the start: -1 left, +1 right"),
    field<&EpisodeDef::gait_dwell>("gait-dwell", "seconds before a touchdown of the swing foot flips the stance"),
    field<&EpisodeDef::gait_timeout>("gait-timeout", "seconds after which the stance flips anyway"),
    field<&EpisodeDef::control>("control", "how the genomes' outputs drive the figure: joint, simbicon or residual"),
    field<&EpisodeDef::simbicon_torso_kp>("simbicon-torso-kp", "simbicon: the root's world-frame stiffness (N m / rad)"),
    field<&EpisodeDef::simbicon_torso_kd>("simbicon-torso-kd", "simbicon: the root's world-frame damping (N m s / rad)"),
};

/// (NAME (KEY VALUE) ...) of `def` over `rows`.
template <class T, size_t N>
Datum definition_datum(const char* name, const FieldRow<T> (&rows)[N], const T& def) {
  std::vector<Datum> items{Datum::symbol(name)};
  for (const FieldRow<T>& r : rows) items.push_back(Datum::list({Datum::symbol(r.key), r.write(def)}));
  return Datum::list(std::move(items));
}

template <class T, size_t N>
T definition_of(const char* name, const FieldRow<T> (&rows)[N], const Datum& d) {
  const std::string form = std::string("the (") + name + " (KEY VALUE) ...) form";
  if (d.kind != Datum::Kind::List || d.items.empty() || !d.items[0].is_symbol(name))
    throw UsageError("expected " + form + ", found " + describe_datum(d));
  T def{};
  for (size_t i = 1; i < d.items.size(); ++i) {
    const Datum& e = d.items[i];
    if (e.kind != Datum::Kind::List || e.items.size() != 2 || e.items[0].kind != Datum::Kind::Symbol)
      throw UsageError(form + ": expected (KEY VALUE), found " + print_datum(e));
    const FieldRow<T>* row = nullptr;
    for (const FieldRow<T>& r : rows)
      if (e.items[0].text == r.key) row = &r;
    if (!row) throw UsageError(form + ": unknown key " + e.items[0].text);
    try {
      row->read(def, e.items[1]);
    } catch (const UsageError& err) {
      throw UsageError(std::string(name) + " " + row->key + " " + err.what());
    }
  }
  return def;
}

// ---------------------------------------------------------------------------
// Task settings
// ---------------------------------------------------------------------------

/// The setting that is a plain field: TaskDef::*Part's field M.
template <auto Part, auto M>
constexpr TaskSetting setting(const char* key, const char* doc) {
  using F = typename MemberOf<decltype(M)>::Type;
  return {key, doc, [](TaskDef& t, const Datum& v) { (t.*Part).*M = value_of<F>(v); },
          [](const TaskDef& t) { return datum_of((t.*Part).*M); }};
}

/// A setting that is #f (the constraint is off) or a real (on, with that value).
template <bool EpisodeDef::*On, double EpisodeDef::*Value>
constexpr TaskSetting optional_real(const char* key, const char* doc) {
  return {key, doc,
          [](TaskDef& t, const Datum& v) {
            t.episode.*On = !is_false(v);
            if (t.episode.*On) t.episode.*Value = real_of(v);
          },
          [](const TaskDef& t) { return t.episode.*On ? Datum::real(t.episode.*Value) : Datum::boolean(false); }};
}

/// The height and width of the scene's beam (the first box tagged "beam"); without one, the
/// beam scene's defaults (what the settings have always reported for a ground scene).
double beam_height_of(const SceneDef& s) {
  const SceneBox* b = find_box(s, "beam");
  return b ? b->size.y : kBeamHeight;
}
double beam_width_of(const SceneDef& s) {
  const SceneBox* b = find_box(s, "beam");
  return b ? b->size.x : kBeamWidth;
}

const TaskSetting kTaskSettings[] = {
    setting<&TaskDef::episode, &EpisodeDef::max_steps>("max-steps", "an integer in [1, 1e8]: the episode length in steps"),
    {"gravity", "a real (Y acceleration) or #(X Y Z), m/s^2",
     [](TaskDef& t, const Datum& v) {
       t.world.gravity = v.kind == Datum::Kind::Number ? Vec3{0.0, v.number, 0.0} : vec3_of(v);
     },
     [](const TaskDef& t) { return vec3_datum(t.world.gravity); }},
    setting<&TaskDef::world, &WorldDef::step>("step", "a real: the simulation step in seconds"),
    {"creature", "a creature; the scene places it again (sim::place_creature)", nullptr, nullptr},
    {"scene", "ground, beam, or a scene description (NAME CLAUSE ...)",
     [](TaskDef& t, const Datum& v) {
       const SceneDef before = t.scene;  // the start outlives a change of scene
       if (v.is_symbol("ground")) t.scene = ground_scene();
       else if (v.is_symbol("beam")) t.scene = beam_scene(t.creature);
       else t.scene = scene_from_description(v, t.creature);
       t.scene.has_start_height = before.has_start_height;
       t.scene.start_height = before.start_height;
       t.scene.has_start_z = before.has_start_z;
       t.scene.start_z = before.start_z;
       t.scene.has_start_rotation = before.has_start_rotation;
       t.scene.start_rotation = before.start_rotation;
     },
     [](const TaskDef& t) {
       const std::string& n = t.scene.name;
       return n == "ground" || n == "beam" ? Datum::symbol(n) : scene_description(t.scene);
     }},
    {"beam-height", "a real: the height of the boxes tagged beam (their top; the creature stands on it)",
     [](TaskDef& t, const Datum& v) {
       const double h = real_of(v);
       if (h != beam_height_of(t.scene)) set_beam_height(t.scene, h, t.creature);
     },
     [](const TaskDef& t) { return Datum::real(beam_height_of(t.scene)); }},
    {"beam-width", "a real: the X extent of the boxes tagged beam",
     [](TaskDef& t, const Datum& v) {
       const double w = real_of(v);
       if (w != beam_width_of(t.scene)) set_beam_width(t.scene, w);
     },
     [](const TaskDef& t) { return Datum::real(beam_width_of(t.scene)); }},
    {"target", "#f or #(X Y Z): a point records track the root's distance to",
     [](TaskDef& t, const Datum& v) {
       t.scene.has_target = !is_false(v);
       if (t.scene.has_target) t.scene.target = vec3_of(v);
     },
     [](const TaskDef& t) { return t.scene.has_target ? vec3_datum(t.scene.target) : Datum::boolean(false); }},
    {"start-height",
     "#f (the figure starts resting) or H in [0, 1e4]: the root's centre starts H m above the floor (a drop)",
     [](TaskDef& t, const Datum& v) {
       t.scene.has_start_height = !is_false(v);
       if (t.scene.has_start_height) t.scene.start_height = real_of(v);
     },
     [](const TaskDef& t) {
       return t.scene.has_start_height ? Datum::real(t.scene.start_height) : Datum::boolean(false);
     }},
    {"start-z", "#f (the figure starts where it is defined) or Z in [-1e4, 1e4]: the root's centre starts at Z (appendix C: 1)",
     [](TaskDef& t, const Datum& v) {
       t.scene.has_start_z = !is_false(v);
       if (t.scene.has_start_z) t.scene.start_z = real_of(v);
     },
     [](const TaskDef& t) { return t.scene.has_start_z ? Datum::real(t.scene.start_z) : Datum::boolean(false); }},
    {"start-rotation",
     "#f, a unit quaternion #(W X Y Z), or (ORDER A B C): BVH Euler angles in degrees, ORDER the axes in channel "
     "order (appendix C's root: (yzx 90 0 90)); the figure starts rigidly rotated about the root's centre",
     [](TaskDef& t, const Datum& v) {
       t.scene.has_start_rotation = !is_false(v);
       if (!t.scene.has_start_rotation) return;
       if (v.kind == Datum::Kind::Vector) {
         t.scene.start_rotation = quat_of(v);
       } else if (v.kind == Datum::Kind::List && v.items.size() == 4 && v.items[0].kind != Datum::Kind::Number) {
         const double deg[3] = {real_of(v.items[1]), real_of(v.items[2]), real_of(v.items[3])};
         t.scene.start_rotation = bvh_euler_to_quat(name_of(v.items[0]), deg);
       } else {
         expected("#f, a unit quaternion #(W X Y Z) or (ORDER A B C)");
       }
     },
     [](const TaskDef& t) {
       return t.scene.has_start_rotation ? quat_datum(t.scene.start_rotation) : Datum::boolean(false);
     }},
    {"score-by", "final-z (appendix A: the root's final Z) or target (5.4: its final distance to the task's target; "
                 "needs a target): what thesis-base-fitness scores",
     [](TaskDef& t, const Datum& v) {
       if (!v.is_symbol("final-z") && !v.is_symbol("target")) expected("final-z or target");
       t.scene.score_by_target = v.is_symbol("target");
     },
     [](const TaskDef& t) { return Datum::symbol(t.scene.score_by_target ? "target" : "final-z"); }},
    optional_real<&EpisodeDef::max_height_on, &EpisodeDef::max_height_factor>(
        "max-height", "#f or a FACTOR of the standing height the root must stay under"),
    {"inactivity", "#f, (PERIOD MIN-MOVE) in metres or (PERIOD MIN-MOVE body-lengths)",
     [](TaskDef& t, const Datum& v) {
       EpisodeDef& e = t.episode;
       e.inactivity_on = !is_false(v);
       if (!e.inactivity_on) return;
       const size_t n = v.kind == Datum::Kind::List ? v.items.size() : 0;
       const bool lengths = n == 3 && v.items[2].is_symbol("body-lengths");
       if (n != 2 && !lengths) expected("#f, (PERIOD MIN-MOVE) in metres or (PERIOD MIN-MOVE body-lengths)");
       e.inactivity_period = int_of(v.items[0]);
       const double move = real_of(v.items[1]);
       if (lengths) {
         e.inactivity_min_move_lengths = move;
       } else {
         e.inactivity_min_move = move;
         e.inactivity_min_move_lengths = 0.0;
       }
     },
     [](const TaskDef& t) {
       const EpisodeDef& e = t.episode;
       if (!e.inactivity_on) return Datum::boolean(false);
       if (e.inactivity_min_move_lengths > 0)
         return Datum::list({Datum::integer(e.inactivity_period), Datum::real(e.inactivity_min_move_lengths),
                             Datum::symbol("body-lengths")});
       return Datum::list({Datum::integer(e.inactivity_period), Datum::real(e.inactivity_min_move)});
     }},
    optional_real<&EpisodeDef::forward_on, &EpisodeDef::forward_min>("forward", "#f or the least (body Z . world Z) allowed"),
    optional_real<&EpisodeDef::horizontal_on, &EpisodeDef::horizontal_min>("horizontal",
                                                                            "#f or the least (body Y . world Y) allowed"),
    {"ground-contact", "#t or #f: the scene's touch endings are in force (the beam scene's: touching the plane)",
     [](TaskDef& t, const Datum& v) { t.episode.ground_contact_on = !is_false(v); },
     [](const TaskDef& t) { return Datum::boolean(t.episode.ground_contact_on); }},
    {"fallen", "#f, a FRACTION of the standing height in (0, 1], or (FRACTION contact)",
     [](TaskDef& t, const Datum& v) {
       // The root below FRACTION of the standing height, and with `contact` also a non-foot
       // body touching the plane or a scene box.
       EpisodeDef& e = t.episode;
       e.fallen_on = !is_false(v);
       e.fallen_contact_on = false;
       if (!e.fallen_on) return;
       const Datum* frac = &v;
       if (v.kind == Datum::Kind::List) {
         if (v.items.size() != 2 || !v.items[1].is_symbol("contact"))
           expected("#f, a FRACTION of the standing height or (FRACTION contact)");
         frac = &v.items[0];
         e.fallen_contact_on = true;
       }
       e.fallen_fraction = real_of(*frac);
     },
     [](const TaskDef& t) {
       const EpisodeDef& e = t.episode;
       if (!e.fallen_on) return Datum::boolean(false);
       return e.fallen_contact_on ? Datum::list({Datum::real(e.fallen_fraction), Datum::symbol("contact")})
                                  : Datum::real(e.fallen_fraction);
     }},
    optional_real<&EpisodeDef::off_clip_on, &EpisodeDef::off_clip_distance>(
        "off-clip", "#f or the largest distance in metres, in (0, 1e4], of the root from the reference clip's root"),
    setting<&TaskDef::episode, &EpisodeDef::clip_start>(
        "clip-start",
        "the reference clip's time at the start, seconds in [0, 1e6]: the figure starts in the clip's pose there "
        "(reference state initialisation)"),
    setting<&TaskDef::episode, &EpisodeDef::clip_velocities>(
        "clip-velocities", "#t or #f: start with the reference clip's velocities at clip-start, not at rest"),
    setting<&TaskDef::episode, &EpisodeDef::starts>(
        "starts",
        "an integer in [1, 1000]: each evaluation runs this many starts, clip-start plus k/starts of the clip's "
        "length (k = 0 .. starts-1), and fitness is their mean"),
    {"friction", "#f (infinite, appendix F's dInfinity) or a number >= 0",
     [](TaskDef& t, const Datum& v) {
       // A number is a real friction bound, so a negative one is refused rather than read as
       // infinite (WorldDef::mu < 0 is how the infinite bound is held).
       if (is_false(v)) {
         t.world.mu = -1.0;
         return;
       }
       const double mu = real_of(v);
       if (mu < 0.0) expected("#f (infinite) or a number >= 0");
       t.world.mu = mu;
     },
     [](const TaskDef& t) { return t.world.mu < 0 ? Datum::boolean(false) : Datum::real(t.world.mu); }},
    setting<&TaskDef::world, &WorldDef::friction>(
        "friction-model",
        "force-limit (ODE's default: a finite friction bounds each contact by that many newtons) or coulomb (by "
        "friction times the contact's normal force) (docs/sim.md, \"Friction\")"),
    {"motor-gain", "a real: the joint motors' gain",
     [](TaskDef& t, const Datum& v) { t.creature.motor_gain = real_of(v); },
     [](const TaskDef& t) { return Datum::real(t.creature.motor_gain); }},
    {"motor-fmax", "a real: the joint motors' force limit",
     [](TaskDef& t, const Datum& v) { t.creature.motor_fmax = real_of(v); },
     [](const TaskDef& t) { return Datum::real(t.creature.motor_fmax); }},
    {"constraints-fail", "#t or #f: a constraint exit also fails the run (thesis 5.2's first variant)",
     [](TaskDef& t, const Datum& v) { t.episode.constraints_fail = !is_false(v); },
     [](const TaskDef& t) { return Datum::boolean(t.episode.constraints_fail); }},
    {"trace", "a list of channel names to record each step",
     [](TaskDef& t, const Datum& v) {
       if (v.kind != Datum::Kind::List) expected("a list of channel names");
       std::vector<std::string> names;
       for (const Datum& x : v.items) {
         if (x.kind == Datum::Kind::List || x.kind == Datum::Kind::Vector || x.kind == Datum::Kind::Number)
           expected("a list of channel names");
         names.push_back(x.text);
       }
       t.episode.trace = std::move(names);
     },
     [](const TaskDef& t) { return datum_of(t.episode.trace); }},
    {"episode-seconds", "#f (no budget) or seconds > 0 of wall clock per episode (past it: out-of-time)",
     [](TaskDef& t, const Datum& v) {
       // 0 is how "no budget" is held, so it is refused as a budget.
       if (is_false(v)) {
         t.episode.wall_seconds = 0.0;
         return;
       }
       const double s = real_of(v);
       if (!(s > 0.0)) expected("#f (no budget) or a number of seconds > 0");
       t.episode.wall_seconds = s;
     },
     [](const TaskDef& t) {
       return t.episode.wall_seconds > 0 ? Datum::real(t.episode.wall_seconds) : Datum::boolean(false);
     }},
    {"solver", "step, auto or (quickstep ITERATIONS) (docs/sim.md, \"Solver choice\")",
     [](TaskDef& t, const Datum& v) {
       WorldDef::Solver s{};
       if (v.kind == Datum::Kind::Symbol && find_in(kSolverNames, v.text, &s) && s != WorldDef::Solver::QuickStep) {
         t.world.solver = s;
       } else if (v.kind == Datum::Kind::List && v.items.size() == 2 && v.items[0].kind == Datum::Kind::Symbol &&
                  find_in(kSolverNames, v.items[0].text, &s) && s == WorldDef::Solver::QuickStep) {
         t.world.solver = s;
         t.world.quickstep_iterations = int_of(v.items[1]);
       } else {
         expected("step, auto or (quickstep ITERATIONS)");
       }
     },
     [](const TaskDef& t) {
       Datum name = datum_of(t.world.solver);
       return t.world.solver == WorldDef::Solver::QuickStep
                  ? Datum::list({name, Datum::integer(t.world.quickstep_iterations)})
                  : name;
     }},
    setting<&TaskDef::world, &WorldDef::nonfoot_contacts_per_pair>(
        "nonfoot-contacts", "an integer in [0, 16]: contact points per pair for non-foot bodies (0: as feet)"),
    {"balance-sensors",
     "#t or #f: the creature offers the balance inputs (foot contacts, root pitch and roll, velocities, centre of mass); "
     "it keeps its name",
     [](TaskDef& t, const Datum& v) { t.creature.balance_sensors = bool_of(v); },
     [](const TaskDef& t) { return Datum::boolean(t.creature.balance_sensors); }},
    {"ref-velocities",
     "#t or #f: a creature with a reference clip also offers (ref-vel AXIS JOINT), the clip's joint velocities",
     [](TaskDef& t, const Datum& v) { t.creature.reference_velocities = bool_of(v); },
     [](const TaskDef& t) { return Datum::boolean(t.creature.reference_velocities); }},
    {"pushes", "#f or (NEWTONS INTERVAL-SECONDS [DURATION-SECONDS]): seeded pushes on the root (docs/sim.md, \"Pushes\")",
     [](TaskDef& t, const Datum& v) {
       EpisodeDef& e = t.episode;
       if (is_false(v)) {
         e.push_force = 0.0;
         return;
       }
       const size_t n = v.kind == Datum::Kind::List ? v.items.size() : 0;
       if (n != 2 && n != 3) expected("#f or (NEWTONS INTERVAL-SECONDS [DURATION-SECONDS])");
       const double f = real_of(v.items[0]), i = real_of(v.items[1]);
       // 0 newtons is how "no pushes" is held, so a push of 0 N is refused.
       if (!(f > 0)) expected("#f or (NEWTONS INTERVAL-SECONDS [DURATION-SECONDS]) with NEWTONS > 0");
       e.push_force = f;
       e.push_interval = i;
       e.push_duration = n == 3 ? real_of(v.items[2]) : std::min(0.2, i / 2);
     },
     [](const TaskDef& t) {
       const EpisodeDef& e = t.episode;
       return e.push_force > 0 ? Datum::list({Datum::real(e.push_force), Datum::real(e.push_interval),
                                              Datum::real(e.push_duration)})
                               : Datum::boolean(false);
     }},
    setting<&TaskDef::episode, &EpisodeDef::push_seed>(
        "push-seed", "an integer in [0, 2147483647]: the seed of the pushes' directions and times"),
    {"gait",
     "(DWELL TIMEOUT FIRST): the gait latch's dwell and timeout in seconds and the first stance foot, left or right "
     "(docs/sim.md, \"Gait sensors\")",
     [](TaskDef& t, const Datum& v) {
       if (v.kind != Datum::Kind::List || v.items.size() != 3 || v.items[2].kind != Datum::Kind::Symbol ||
           v.items[2].is_boolean())
         expected("(DWELL TIMEOUT FIRST), FIRST left or right");
       const std::string& first = v.items[2].text;
       if (first != "left" && first != "right") expected("(DWELL TIMEOUT FIRST), FIRST left or right, not " + first);
       t.episode.gait_dwell = real_of(v.items[0]);
       t.episode.gait_timeout = real_of(v.items[1]);
       t.episode.gait_first_stance = first == "left" ? -1 : 1;
     },
     [](const TaskDef& t) {
       return Datum::list({Datum::real(t.episode.gait_dwell), Datum::real(t.episode.gait_timeout),
                           Datum::symbol(t.episode.gait_first_stance < 0 ? "left" : "right")});
     }},
    setting<&TaskDef::episode, &EpisodeDef::control>(
        "control", "joint, simbicon or residual: how the genomes drive the figure (docs/sim.md, \"Control modes\")"),
    {"simbicon-torso-gains",
     "(KP KD): the SIMBICON mode's torso gains, N m/rad and N m s/rad (docs/sim.md, \"Control modes\")",
     [](TaskDef& t, const Datum& v) {
       if (v.kind != Datum::Kind::List || v.items.size() != 2) expected("(KP KD)");
       t.episode.simbicon_torso_kp = real_of(v.items[0]);
       t.episode.simbicon_torso_kd = real_of(v.items[1]);
     },
     [](const TaskDef& t) {
       return Datum::list({Datum::real(t.episode.simbicon_torso_kp), Datum::real(t.episode.simbicon_torso_kd)});
     }},
};

}  // namespace

std::span<const FieldRow<WorldDef>> world_rows() { return kWorldRows; }
std::span<const FieldRow<SceneDef>> scene_rows() { return kSceneRows; }
std::span<const FieldRow<EpisodeDef>> episode_rows() { return kEpisodeRows; }

Datum world_datum(const WorldDef& w) { return definition_datum("world", kWorldRows, w); }
Datum scene_datum(const SceneDef& s) { return definition_datum("scene", kSceneRows, s); }
Datum episode_datum(const EpisodeDef& e) { return definition_datum("episode", kEpisodeRows, e); }
WorldDef world_from_datum(const Datum& d) { return definition_of("world", kWorldRows, d); }
SceneDef scene_from_datum(const Datum& d) { return definition_of("scene", kSceneRows, d); }
EpisodeDef episode_from_datum(const Datum& d) { return definition_of("episode", kEpisodeRows, d); }

std::span<const TaskSetting> task_settings() { return kTaskSettings; }

const TaskSetting* find_task_setting(std::string_view key) {
  for (const TaskSetting& s : kTaskSettings)
    if (key == s.key) return &s;
  return nullptr;
}

std::string task_setting_keys() {
  std::string out;
  for (const TaskSetting& s : kTaskSettings) out += (out.empty() ? "" : " ") + std::string(s.key);
  return out;
}

namespace {

/// Applies one setting without validating the task; throws UsageError "task setting KEY ...".
void read_setting(TaskDef& t, const SettingValue& s) {
  const TaskSetting* row = find_task_setting(s.key);
  if (!row) throw UsageError("unknown task setting " + s.key + "; known: " + task_setting_keys());
  if (s.key == "creature") {
    if (!s.creature) throw UsageError("task setting creature takes a creature, not a datum");
    set_creature(t, *s.creature);
    return;
  }
  try {
    row->read(t, s.value);
  } catch (const UsageError& e) {
    throw UsageError("task setting " + s.key + " " + e.what());
  }
}

/// The error validate() raises for `t`, or "".
std::string invalid(const TaskDef& t) {
  try {
    validate(t);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

void apply_settings(TaskDef& t, std::span<const SettingValue> settings) {
  TaskDef changed = t;
  for (const SettingValue& s : settings) read_setting(changed, s);
  const std::string why = invalid(changed);
  if (why.empty()) {
    t = std::move(changed);
    return;
  }
  // Name the first setting after which the task fails as the whole does.
  TaskDef probe = t;
  for (const SettingValue& s : settings) {
    read_setting(probe, s);
    if (invalid(probe) == why)
      throw UsageError("task setting " + s.key + (s.creature ? "" : " " + print_datum(s.value)) + ": " + why);
  }
  throw UsageError("task settings: " + why);
}

void apply_setting(TaskDef& t, std::string_view key, const Datum& value) {
  const SettingValue one{std::string(key), value, nullptr};
  apply_settings(t, std::span<const SettingValue>(&one, 1));
}

std::vector<std::pair<std::string, Datum>> settings_of(const TaskDef& t) {
  std::vector<std::pair<std::string, Datum>> out;
  for (const TaskSetting& s : kTaskSettings)
    if (s.write) out.emplace_back(s.key, s.write(t));
  return out;
}

void set_creature(TaskDef& t, CreatureDef c) {
  const bool balance = t.creature.balance_sensors, velocities = t.creature.reference_velocities;
  t.creature = std::move(c);
  t.creature.balance_sensors = t.creature.balance_sensors || balance;
  t.creature.reference_velocities = t.creature.reference_velocities || velocities;
  place_creature(t.scene, t.creature);
}

std::string_view friction_name(WorldDef::Friction f) { return name_in(kFrictionNames, f); }
bool find_friction(std::string_view name, WorldDef::Friction* out) { return find_in(kFrictionNames, name, out); }
std::string_view solver_name(WorldDef::Solver s) { return name_in(kSolverNames, s); }
bool find_solver(std::string_view name, WorldDef::Solver* out) { return find_in(kSolverNames, name, out); }
std::string_view ending_kind_name(SceneEnding::Kind k) { return name_in(kEndingNames, k); }
bool find_ending_kind(std::string_view name, SceneEnding::Kind* out) { return find_in(kEndingNames, name, out); }

}  // namespace evo::sim
