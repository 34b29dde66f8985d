// The creature form (sim/creature_spec.hpp, docs/sim.md "The creature form"): CreatureDef, BodyDef,
// JointDef, DofDef, ReferenceClip and BvhSkeleton as one S-expression, every field a row of
// the tables below (the reference clip's and the source skeleton's: sim/creature_spec_clip.cpp,
// over the readers and writers of sim/creature_form.hpp). Adding a field to one of those
// structs: add its row (the size static_asserts stop the build otherwise); its range goes into
// validate(CreatureDef).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <string>

#include "sim/creature_form.hpp"
#include "sim/creature_spec.hpp"

#include "sim/sim.hpp"
#include "sim/spec_values.hpp"

namespace evo::sim {
namespace {

using namespace detail;
using namespace detail::form;

#if defined(__x86_64__) && defined(__GLIBCXX__)
// A new field in one of these structs must be given a row below: these sizes are the tripwire
// (the same as sim/wire.cpp's).
static_assert(sizeof(BodyDef) == 232, "BodyDef changed: give the new field a row in sim/creature_spec.cpp");
static_assert(sizeof(JointDef) == 328, "JointDef changed: give the new field a row in sim/creature_spec.cpp");
static_assert(sizeof(DofDef) == 40, "DofDef changed: give the new field a row in sim/creature_spec.cpp");
static_assert(sizeof(ReferenceClip) == 248, "ReferenceClip changed: give the new field a row in sim/creature_spec_clip.cpp");
static_assert(sizeof(BvhJoint) == 128, "BvhJoint changed: give the new field a row in sim/creature_spec_clip.cpp");
static_assert(sizeof(BvhSkeleton) == 64, "BvhSkeleton changed: give the new field a row in sim/creature_spec_clip.cpp");
static_assert(sizeof(CreatureDef) == 544, "CreatureDef changed: give the new field a row in sim/creature_spec.cpp");
#endif

// ---------------------------------------------------------------------------
// The tables: a row per field (or per group of fields read together)
// ---------------------------------------------------------------------------

const PartRow<BodyDef> kBodyRows[] = {
    {"parent", "(parent BODY|#f): the parent in the hierarchy (#f: none)", false,
     [](BodyDef& b, const Datum& r, const Context& cx, int&) {
       arity(cx, r, 2, "(parent BODY|#f)");
       b.parent = is_false(r.items[1]) ? -1 : index_at(cx, r, 1, cx.bodies, "body", "(parent BODY|#f)");
     },
     [](const BodyDef& b, const CreatureDef& c, std::vector<Datum>& out) {
       out.push_back(row("parent", {b.parent < 0 ? Datum::boolean(false) : name_datum(c.bodies[b.parent].name)}));
     }},
    {"shape", "(shape box X Y Z | capsule DIAMETER LENGTH | sphere DIAMETER): the solid and its extents (m)", false,
     [](BodyDef& b, const Datum& r, const Context& cx, int&) {
       const char* form = "(shape box X Y Z | capsule DIAMETER LENGTH | sphere DIAMETER)";
       b.shape = enum_at(cx, r, 1, kShapeNames, form);
       if (b.shape == Shape::Box) {
         arity(cx, r, 5, "(shape box X Y Z)");
         b.size = vec3_at(cx, r, 2, form);
       } else if (b.shape == Shape::Capsule) {
         arity(cx, r, 4, "(shape capsule DIAMETER LENGTH)");
         const double d = real_at(cx, r, 2, form);
         b.size = {d, real_at(cx, r, 3, form), d};
       } else {
         arity(cx, r, 3, "(shape sphere DIAMETER)");
         const double d = real_at(cx, r, 2, form);
         b.size = {d, d, d};
       }
     },
     [](const BodyDef& b, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items{enum_datum(kShapeNames, b.shape)};
       if (b.shape == Shape::Box) push_vec3(items, b.size);
       else items.push_back(real(b.size.x));
       if (b.shape == Shape::Capsule) items.push_back(real(b.size.y));
       out.push_back(row("shape", std::move(items)));
     }},
    {"density", "(density D): mass per unit volume, used when mass is 0", false,
     [](BodyDef& b, const Datum& r, const Context& cx, int&) {
       arity(cx, r, 2, "(density D)");
       b.density = real_at(cx, r, 1, "(density D)");
     },
     [](const BodyDef& b, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("density", {real(b.density)})); }},
    {"mass", "(mass KG): the body's mass (left out: 0, density x volume)", false,
     [](BodyDef& b, const Datum& r, const Context& cx, int&) {
       arity(cx, r, 2, "(mass KG)");
       b.mass = real_at(cx, r, 1, "(mass KG)");
     },
     [](const BodyDef& b, const CreatureDef&, std::vector<Datum>& out) {
       if (b.mass != 0.0 || std::signbit(b.mass)) out.push_back(row("mass", {real(b.mass)}));
     }},
    {"position", "(position X Y Z): the initial centre (world)", false,
     [](BodyDef& b, const Datum& r, const Context& cx, int&) {
       arity(cx, r, 4, "(position X Y Z)");
       b.position = vec3_at(cx, r, 1, "(position X Y Z)");
     },
     [](const BodyDef& b, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       push_vec3(items, b.position);
       out.push_back(row("position", std::move(items)));
     }},
    {"orientation", "(orientation W X Y Z): the initial orientation (world), a unit quaternion", false,
     [](BodyDef& b, const Datum& r, const Context& cx, int&) {
       const char* form = "(orientation W X Y Z)";
       arity(cx, r, 5, form);
       b.orientation = {real_at(cx, r, 1, form), real_at(cx, r, 2, form), real_at(cx, r, 3, form), real_at(cx, r, 4, form)};
     },
     [](const BodyDef& b, const CreatureDef&, std::vector<Datum>& out) {
       const Quat& q = b.orientation;
       out.push_back(row("orientation", {real(q.w), real(q.x), real(q.y), real(q.z)}));
     }},
    {"source-name", "(source-name NAME): the name in the file the body came from (a BVH or DeepMimic joint)", false,
     [](BodyDef& b, const Datum& r, const Context& cx, int&) {
       arity(cx, r, 2, "(source-name NAME)");
       b.source_name = name_at(cx, r, 1, "(source-name NAME)");
     },
     [](const BodyDef& b, const CreatureDef&, std::vector<Datum>& out) {
       if (!b.source_name.empty()) out.push_back(row("source-name", {name_datum(b.source_name)}));
     }},
    {"source-origin", "(source-origin X Y Z): that joint's initial position, where exports pivot the body", false,
     [](BodyDef& b, const Datum& r, const Context& cx, int&) {
       arity(cx, r, 4, "(source-origin X Y Z)");
       b.source_origin = vec3_at(cx, r, 1, "(source-origin X Y Z)");
     },
     [](const BodyDef& b, const CreatureDef&, std::vector<Datum>& out) {
       if (b.source_origin == Vec3{} && !std::signbit(b.source_origin.x) && !std::signbit(b.source_origin.y) &&
           !std::signbit(b.source_origin.z))
         return;
       std::vector<Datum> items;
       push_vec3(items, b.source_origin);
       out.push_back(row("source-origin", std::move(items)));
     }},
    {"tip", "(tip X Y Z): the end of the body's bone (a BVH End Site; left out: none)", false,
     [](BodyDef& b, const Datum& r, const Context& cx, int&) {
       arity(cx, r, 4, "(tip X Y Z)");
       b.has_tip = true;
       b.tip = vec3_at(cx, r, 1, "(tip X Y Z)");
     },
     [](const BodyDef& b, const CreatureDef&, std::vector<Datum>& out) {
       if (!b.has_tip) return;
       std::vector<Datum> items;
       push_vec3(items, b.tip);
       out.push_back(row("tip", std::move(items)));
     }},
};

const PartRow<JointDef> kJointRows[] = {
    {"type", "(type hinge|universal|ball|fixed)", false,
     [](JointDef& j, const Datum& r, const Context& cx, int&) {
       arity(cx, r, 2, "(type hinge|universal|ball|fixed)");
       j.type = enum_at(cx, r, 1, kJointTypeNames, "(type hinge|universal|ball|fixed)");
     },
     [](const JointDef& j, const CreatureDef&, std::vector<Datum>& out) {
       out.push_back(row("type", {enum_datum(kJointTypeNames, j.type)}));
     }},
    {"bodies", "(bodies PARENT CHILD): the bodies it joins", false,
     [](JointDef& j, const Datum& r, const Context& cx, int&) {
       arity(cx, r, 3, "(bodies PARENT CHILD)");
       j.body1 = index_at(cx, r, 1, cx.bodies, "body", "(bodies PARENT CHILD)");
       j.body2 = index_at(cx, r, 2, cx.bodies, "body", "(bodies PARENT CHILD)");
     },
     [](const JointDef& j, const CreatureDef& c, std::vector<Datum>& out) {
       auto name = [&](int b) { return b >= 0 && b < static_cast<int>(c.bodies.size()) ? name_datum(c.bodies[b].name) : Datum::integer(b); };
       out.push_back(row("bodies", {name(j.body1), name(j.body2)}));
     }},
    {"anchor", "(anchor X Y Z): the joint's centre (world, initial pose)", false,
     [](JointDef& j, const Datum& r, const Context& cx, int&) {
       arity(cx, r, 4, "(anchor X Y Z)");
       j.anchor = vec3_at(cx, r, 1, "(anchor X Y Z)");
     },
     [](const JointDef& j, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       push_vec3(items, j.anchor);
       out.push_back(row("anchor", std::move(items)));
     }},
    {"axis",
     "(axis LABEL X Y Z LO HI FMAX): one axis, in order (at most 3): its label in sensor names, direction, stops "
     "(radians) and torque limit (negative: the creature's motor-fmax). Axes a joint type does not use are written "
     "only when not JointDef's defaults",
     true,
     [](JointDef& j, const Datum& r, const Context& cx, int& count) {
       const char* form = "(axis LABEL X Y Z LO HI FMAX)";
       if (count >= kMaxJointAxes) fail(cx, r, "a joint has at most 3 axes");
       arity(cx, r, 8, form);
       const int a = count++;
       j.axis_label[a] = name_at(cx, r, 1, form);
       j.axis[a] = vec3_at(cx, r, 2, form);
       j.lo[a] = real_at(cx, r, 5, form);
       j.hi[a] = real_at(cx, r, 6, form);
       j.fmax[a] = real_at(cx, r, 7, form);
     },
     [](const JointDef& j, const CreatureDef&, std::vector<Datum>& out) {
       const JointDef def{};
       int n = j.axes();
       for (int a = n; a < kMaxJointAxes; ++a)
         if (!(j.axis[a] == def.axis[a]) || j.axis_label[a] != def.axis_label[a] || j.lo[a] != def.lo[a] ||
             j.hi[a] != def.hi[a] || j.fmax[a] != def.fmax[a])
           n = a + 1;
       for (int a = 0; a < n; ++a) {
         std::vector<Datum> items{name_datum(j.axis_label[a])};
         push_vec3(items, j.axis[a]);
         items.push_back(real(j.lo[a])), items.push_back(real(j.hi[a])), items.push_back(real(j.fmax[a]));
         out.push_back(row("axis", std::move(items)));
       }
     }},
    {"gains", "(gains KP KD): the PD servo's stiffness and damping (0: the creature's pd-gains)", false,
     [](JointDef& j, const Datum& r, const Context& cx, int&) {
       arity(cx, r, 3, "(gains KP KD)");
       j.kp = real_at(cx, r, 1, "(gains KP KD)");
       j.kd = real_at(cx, r, 2, "(gains KP KD)");
     },
     [](const JointDef& j, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("gains", {real(j.kp), real(j.kd)})); }},
};

/// (dof NAME JOINT LABEL): LABEL one of the joint's axis labels (or the axis's index when
/// two of its axes share a label).
DofDef dof_of(const Datum& d, const Context& cx, const CreatureDef& c) {
  const char* form = "(dof NAME JOINT LABEL)";
  arity(cx, d, 4, form);
  DofDef f;
  f.name = name_at(cx, d, 1, form);
  f.joint = index_at(cx, d, 2, cx.joints, "joint", form);
  const Datum& a = d.items[3];
  if (a.kind == Datum::Kind::Number) {
    f.axis = int_at(cx, d, 3, form);
    return f;
  }
  const std::string label = name_at(cx, d, 3, form);
  const JointDef& j = c.joints[f.joint];
  for (int k = 0; k < kMaxJointAxes; ++k)
    if (j.axis_label[k] == label) {
      f.axis = k;
      return f;
    }
  fail(cx, a, std::string(form) + ": joint " + j.name + " has no axis labelled " + label);
}

Datum dof_datum(const DofDef& f, const CreatureDef& c) {
  const bool known = f.joint >= 0 && f.joint < static_cast<int>(c.joints.size()) && f.axis >= 0 && f.axis < kMaxJointAxes;
  Datum axis = Datum::integer(f.axis);
  if (known) {
    const JointDef& j = c.joints[f.joint];
    int first = -1;
    for (int k = 0; k < kMaxJointAxes && first < 0; ++k)
      if (j.axis_label[k] == j.axis_label[f.axis]) first = k;
    if (first == f.axis) axis = name_datum(j.axis_label[f.axis]);
  }
  return row("dof", {name_datum(f.name), known ? name_datum(c.joints[f.joint].name) : Datum::integer(f.joint), axis});
}

/// The creature's own rows (those of its parts, body, joint and dof, are forms of their own).
const PartRow<CreatureDef> kCreatureRows[] = {
    {"body", "(body NAME ROW ...): one body, in order (the rows of kBodyRows)", true,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       BodyDef b;
       b.name = name_at(cx, d, 1, "(body NAME ROW ...)");
       read_rows(b, kBodyRows, d, 2, cx, "(body NAME ...)");
       c.bodies.push_back(std::move(b));
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) {
       for (const BodyDef& b : c.bodies) {
         std::vector<Datum> items{name_datum(b.name)};
         write_rows(b, kBodyRows, c, items);
         out.push_back(row("body", std::move(items)));
       }
     }},
    {"joint", "(joint NAME ROW ...): one joint, in order (the rows of kJointRows)", true,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       JointDef j;
       j.name = name_at(cx, d, 1, "(joint NAME ROW ...)");
       read_rows(j, kJointRows, d, 2, cx, "(joint NAME ...)");
       c.joints.push_back(std::move(j));
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) {
       for (const JointDef& j : c.joints) {
         std::vector<Datum> items{name_datum(j.name)};
         write_rows(j, kJointRows, c, items);
         out.push_back(row("joint", std::move(items)));
       }
     }},
    {"dof", "(dof NAME JOINT LABEL): one actuated DOF, in controller order", true,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) { c.dofs.push_back(dof_of(d, cx, c)); },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) {
       for (const DofDef& f : c.dofs) out.push_back(dof_datum(f, c));
     }},
    {"root", "(root BODY): the body constraints and records follow", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(root BODY)");
       c.root = index_at(cx, d, 1, cx.bodies, "body", "(root BODY)");
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) {
       out.push_back(row("root", {c.root >= 0 && c.root < static_cast<int>(c.bodies.size()) ? name_datum(c.bodies[c.root].name)
                                                                                          : Datum::integer(c.root)}));
     }},
    {"feet", "(feet BODY ...): the bodies it stands on", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       c.feet.clear();
       for (size_t i = 1; i < d.items.size(); ++i) c.feet.push_back(index_at(cx, d, i, cx.bodies, "body", "(feet BODY ...)"));
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       for (int f : c.feet) items.push_back(f >= 0 && f < static_cast<int>(c.bodies.size()) ? name_datum(c.bodies[f].name) : Datum::integer(f));
       out.push_back(row("feet", std::move(items)));
     }},
    {"motor", "(motor velocity|pd): how targets become torques", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(motor velocity|pd)");
       c.motor = enum_at(cx, d, 1, kMotorNames, "(motor velocity|pd)");
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("motor", {enum_datum(kMotorNames, c.motor)})); }},
    {"motor-gain", "(motor-gain GAIN): the velocity motor's gain (1/s)", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(motor-gain GAIN)");
       c.motor_gain = real_at(cx, d, 1, "(motor-gain GAIN)");
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("motor-gain", {real(c.motor_gain)})); }},
    {"motor-fmax", "(motor-fmax FMAX): the torque limit (N m) of axes without their own", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(motor-fmax FMAX)");
       c.motor_fmax = real_at(cx, d, 1, "(motor-fmax FMAX)");
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("motor-fmax", {real(c.motor_fmax)})); }},
    {"pd-gains", "(pd-gains KP KD): the PD motor's gains of joints without their own", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 3, "(pd-gains KP KD)");
       c.pd_kp = real_at(cx, d, 1, "(pd-gains KP KD)");
       c.pd_kd = real_at(cx, d, 2, "(pd-gains KP KD)");
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("pd-gains", {real(c.pd_kp), real(c.pd_kd)})); }},
    {"stop-margin", "(stop-margin RADIANS): targets stay this far inside the stops", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(stop-margin RADIANS)");
       c.stop_margin = real_at(cx, d, 1, "(stop-margin RADIANS)");
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("stop-margin", {real(c.stop_margin)})); }},
    {"stop-fudge", "(stop-fudge F): dParamFudgeFactor of the joints' stops", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(stop-fudge F)");
       c.stop_fudge = real_at(cx, d, 1, "(stop-fudge F)");
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("stop-fudge", {real(c.stop_fudge)})); }},
    {"sensors", "(sensors GROUP ...): the sensor groups offered besides the joint angles: balance, gait, ref-vel (with a reference clip)", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       std::vector<std::string> names;
       for (size_t i = 1; i < d.items.size(); ++i) {
         const Datum& g = d.items[i];
         const auto groups = sensor_groups();
         if (g.kind != Datum::Kind::Symbol ||
             std::none_of(groups.begin(), groups.end(), [&](const SensorGroup& s) { return s.name == g.text; }))
           fail(cx, g, "expected (sensors GROUP ...), each GROUP balance, gait or ref-vel, found " + print_datum(g));
         names.push_back(g.text);
       }
       try {
         set_sensor_groups(c, names);
       } catch (const UsageError& e) {
         fail(cx, d, std::string("(sensors GROUP ...): ") + e.what());
       }
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       for (const std::string& n : sensor_group_names(c)) items.push_back(sym(n));
       out.push_back(row("sensors", std::move(items)));
     }},
    {"reference", "(reference ROW ...): the reference clip (a BVH figure's motion as joint angles; left out: none)", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) { read_reference(c.reference, d, 1, cx); },
     [](const CreatureDef& c, const CreatureDef& whole, std::vector<Datum>& out) {
       const ReferenceClip& r = c.reference;
       if (r.name.empty() && r.frame_time == 0.0 && r.frames == 0 && r.angles.empty() && r.root.empty() &&
           r.start_position.empty() && r.start_orientation.empty() && r.root_up.empty() && r.grounded.empty() &&
           r.root_turn.empty() && !r.wrap && r.cycle_shift == Vec3{})
         return;
       std::vector<Datum> items;
       write_reference(r, whole, items);
       out.push_back(row("reference", std::move(items)));
     }},
    {"source-skeleton", "(source-skeleton ROW ...): the BVH skeleton the figure was built from (left out: none)", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       read_source_skeleton(c.source_skeleton, d, 1, cx);
     },
     [](const CreatureDef& c, const CreatureDef& whole, std::vector<Datum>& out) {
       const BvhSkeleton& s = c.source_skeleton;
       if (s.joints.empty() && s.frames == 0 && s.frame_time == 0.0 && s.motion.empty()) return;
       std::vector<Datum> items;
       write_source_skeleton(s, whole, items);
       out.push_back(row("source-skeleton", std::move(items)));
     }},
    {"source-scale", "(source-scale S): metres per unit of the source file (left out: 0, none)", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(source-scale S)");
       c.source_scale = real_at(cx, d, 1, "(source-scale S)");
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) {
       if (c.source_scale != 0.0 || std::signbit(c.source_scale)) out.push_back(row("source-scale", {real(c.source_scale)}));
     }},
    {"folded", "(folded JOINT ...): the BVH joints folded into their parents (left out: none)", false,
     [](CreatureDef& c, const Datum& d, const Context& cx, int&) {
       c.folded_joints.clear();
       for (size_t i = 1; i < d.items.size(); ++i) c.folded_joints.push_back(name_at(cx, d, i, "(folded JOINT ...)"));
     },
     [](const CreatureDef& c, const CreatureDef&, std::vector<Datum>& out) {
       if (c.folded_joints.empty()) return;
       std::vector<Datum> items;
       for (const std::string& f : c.folded_joints) items.push_back(Datum::string(f));
       out.push_back(row("folded", std::move(items)));
     }},
};

/// Collects the names of the (KEY NAME ...) rows of `d` with key `key`.
std::vector<std::string> names_of_rows(const Datum& d, const char* key, const Context& cx) {
  std::vector<std::string> out;
  for (size_t i = 2; i < d.items.size(); ++i) {
    const Datum& r = d.items[i];
    if (r.kind == Datum::Kind::List && !r.items.empty() && r.items[0].is_symbol(key)) {
      const std::string form = std::string("(") + key + " NAME ...)";
      const std::string n = name_at(cx, r, 1, form.c_str());
      if (std::find(out.begin(), out.end(), n) != out.end()) fail(cx, r.items[1], std::string("a second ") + key + " named " + n);
      out.push_back(n);
    }
  }
  return out;
}

/// The pretty text of a datum: a list longer than a line puts each list item on a line of its
/// own, indented; everything else as print_datum.
void pretty(const Datum& d, int indent, std::string& out) {
  const std::string flat = print_datum(d);
  if (d.kind != Datum::Kind::List || static_cast<size_t>(indent) + flat.size() <= 100) {
    out += flat;
    return;
  }
  out += '(';
  bool first = true;
  for (const Datum& x : d.items) {
    if (x.kind == Datum::Kind::List && !first) {
      out += '\n';
      out.append(indent + 2, ' ');
      pretty(x, indent + 2, out);
    } else {
      if (!first) out += ' ';
      out += print_datum(x);
    }
    first = false;
  }
  out += ')';
}

}  // namespace

Datum creature_datum(const CreatureDef& c) {
  std::vector<Datum> items{name_datum(c.name)};
  write_rows(c, kCreatureRows, c, items);
  return row("creature", std::move(items));
}

CreatureDef creature_from_datum(const Datum& d, const std::string& file) {
  Context cx{file, {}, {}};
  if (d.kind != Datum::Kind::List || d.items.empty() || !d.items[0].is_symbol("creature"))
    fail(cx, d, "expected (creature NAME ROW ...), found " + print_datum(d).substr(0, 60));
  CreatureDef c;
  c.name = name_at(cx, d, 1, "(creature NAME ROW ...)");
  cx.bodies = names_of_rows(d, "body", cx);
  cx.joints = names_of_rows(d, "joint", cx);
  read_rows(c, kCreatureRows, d, 2, cx, "(creature NAME ...)");
  try {
    validate(c);
  } catch (const UsageError& e) {
    fail(cx, d, std::string("creature ") + c.name + ": " + e.what());
  }
  return c;
}

std::string creature_text(const CreatureDef& c) {
  std::string out;
  pretty(creature_datum(c), 0, out);
  return out + "\n";
}

CreatureDef read_creature(std::string_view text, const std::string& file) {
  ReadOptions opt;
  opt.file = file;
  const std::vector<Datum> data = read_data(text, opt);
  if (data.size() != 1) {
    const Context cx{file, {}, {}};
    if (data.empty()) throw ParseError(file, 1, 1, "expected (creature NAME ROW ...), found nothing");
    fail(cx, data[1], "expected one (creature NAME ROW ...) form, found more after it");
  }
  return creature_from_datum(data[0], file);
}

CreatureDef read_creature_file(const std::string& path) { return read_creature(read_file(path), path); }

void write_creature_file(const CreatureDef& c, const std::string& path) {
  validate(c);
  write_file_atomic(path, creature_text(c));
}

}  // namespace evo::sim
