// The creature form's rows of a reference clip and of the BVH skeleton a figure was built from
// (sim/creature_spec.cpp has the others; docs/sim.md "The creature form").
#include <string>
#include <vector>

#include "sim/creature_form.hpp"
#include "sim/sim.hpp"

namespace evo::sim::detail::form {

namespace {

const PartRow<ReferenceClip> kReferenceRows[] = {
    {"name", "(name NAME): where the clip came from", false,
     [](ReferenceClip& r, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(name NAME)");
       r.name = name_at(cx, d, 1, "(name NAME)");
     },
     [](const ReferenceClip& r, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("name", {Datum::string(r.name)})); }},
    {"frame-time", "(frame-time SECONDS)", false,
     [](ReferenceClip& r, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(frame-time SECONDS)");
       r.frame_time = real_at(cx, d, 1, "(frame-time SECONDS)");
     },
     [](const ReferenceClip& r, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("frame-time", {real(r.frame_time)})); }},
    {"frames", "(frames N)", false,
     [](ReferenceClip& r, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(frames N)");
       r.frames = int_at(cx, d, 1, "(frames N)");
     },
     [](const ReferenceClip& r, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("frames", {Datum::integer(r.frames)})); }},
    {"angles", "(angles A ...): frames x DOFs joint angles (radians), frame by frame", false,
     [](ReferenceClip& r, const Datum& d, const Context& cx, int&) { r.angles = reals_after_key(cx, d, "(angles A ...)"); },
     [](const ReferenceClip& r, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       for (double a : r.angles) items.push_back(real(a));
       out.push_back(row("angles", std::move(items)));
     }},
    {"root", "(root X Y Z ...): per frame, the root body's centre", false,
     [](ReferenceClip& r, const Datum& d, const Context& cx, int&) { r.root = vec3s_after_key(cx, d, "(root X Y Z ...)"); },
     [](const ReferenceClip& r, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       for (const Vec3& v : r.root) push_vec3(items, v);
       out.push_back(row("root", std::move(items)));
     }},
    {"start-position", "(start-position X Y Z ...): per body, its centre in the clip's first frame", false,
     [](ReferenceClip& r, const Datum& d, const Context& cx, int&) {
       r.start_position = vec3s_after_key(cx, d, "(start-position X Y Z ...)");
     },
     [](const ReferenceClip& r, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       for (const Vec3& v : r.start_position) push_vec3(items, v);
       out.push_back(row("start-position", std::move(items)));
     }},
    {"start-orientation", "(start-orientation W X Y Z ...): per body, its orientation in the first frame", false,
     [](ReferenceClip& r, const Datum& d, const Context& cx, int&) {
       const std::vector<double> q = reals_after_key(cx, d, "(start-orientation W X Y Z ...)");
       if (q.size() % 4 != 0) fail(cx, d, "expected (start-orientation W X Y Z ...): a multiple of 4 numbers");
       r.start_orientation.clear();
       for (size_t i = 0; i < q.size(); i += 4) r.start_orientation.push_back({q[i], q[i + 1], q[i + 2], q[i + 3]});
     },
     [](const ReferenceClip& r, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       for (const Quat& q : r.start_orientation)
         items.push_back(real(q.w)), items.push_back(real(q.x)), items.push_back(real(q.y)), items.push_back(real(q.z));
       out.push_back(row("start-orientation", std::move(items)));
     }},
    {"root-up", "(root-up X Y Z ...): per frame, the root's up vector", false,
     [](ReferenceClip& r, const Datum& d, const Context& cx, int&) { r.root_up = vec3s_after_key(cx, d, "(root-up X Y Z ...)"); },
     [](const ReferenceClip& r, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       for (const Vec3& v : r.root_up) push_vec3(items, v);
       out.push_back(row("root-up", std::move(items)));
     }},
    {"root-turn", "(root-turn W X Y Z ...): per frame, the root body's rotation from its initial orientation", false,
     [](ReferenceClip& r, const Datum& d, const Context& cx, int&) {
       const std::vector<double> q = reals_after_key(cx, d, "(root-turn W X Y Z ...)");
       if (q.size() % 4 != 0) fail(cx, d, "expected (root-turn W X Y Z ...): a multiple of 4 numbers");
       r.root_turn.clear();
       for (size_t i = 0; i < q.size(); i += 4) r.root_turn.push_back({q[i], q[i + 1], q[i + 2], q[i + 3]});
     },
     [](const ReferenceClip& r, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       for (const Quat& q : r.root_turn)
         items.push_back(real(q.w)), items.push_back(real(q.x)), items.push_back(real(q.y)), items.push_back(real(q.z));
       out.push_back(row("root-turn", std::move(items)));
     }},
    {"wrap", "(wrap #t|#f): the last frame is the first one cycle on (DeepMimic's Loop wrap)", false,
     [](ReferenceClip& r, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(wrap #t|#f)");
       r.wrap = at(cx, d.items[1], "(wrap #t|#f)", bool_of);
     },
     [](const ReferenceClip& r, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("wrap", {Datum::boolean(r.wrap)})); }},
    {"cycle-shift", "(cycle-shift X Y Z): with wrap, how far the root moves per cycle (m)", false,
     [](ReferenceClip& r, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 4, "(cycle-shift X Y Z)");
       r.cycle_shift = vec3_at(cx, d, 1, "(cycle-shift X Y Z)");
     },
     [](const ReferenceClip& r, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       push_vec3(items, r.cycle_shift);
       out.push_back(row("cycle-shift", std::move(items)));
     }},
    {"grounded", "(grounded N ...): per body and frame, whether it is on the ground (0 or 1)", false,
     [](ReferenceClip& r, const Datum& d, const Context& cx, int&) {
       r.grounded.clear();
       for (size_t i = 1; i < d.items.size(); ++i) r.grounded.push_back(int_at(cx, d, i, "(grounded N ...)"));
     },
     [](const ReferenceClip& r, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       for (int g : r.grounded) items.push_back(Datum::integer(g));
       out.push_back(row("grounded", std::move(items)));
     }},
};

/// A BVH joint: (joint NAME PARENT-INDEX (offset X Y Z) (channels C ...) [(end-site X Y Z)] (line N)).
BvhJoint bvh_joint_of(const Datum& d, const Context& cx) {
  const char* form = "(joint NAME PARENT-INDEX (offset X Y Z) (channels C ...) [(end-site X Y Z)] (line N))";
  BvhJoint j;
  j.name = name_at(cx, d, 1, form);
  j.parent = int_at(cx, d, 2, form);
  for (size_t i = 3; i < d.items.size(); ++i) {
    const Datum& r = d.items[i];
    const std::string key = r.kind == Datum::Kind::List && !r.items.empty() ? r.items[0].text : "";
    if (key == "offset") arity(cx, r, 4, "(offset X Y Z)"), j.offset = vec3_at(cx, r, 1, "(offset X Y Z)");
    else if (key == "end-site") arity(cx, r, 4, "(end-site X Y Z)"), j.has_end_site = true, j.end_site = vec3_at(cx, r, 1, "(end-site X Y Z)");
    else if (key == "line") arity(cx, r, 2, "(line N)"), j.line = int_at(cx, r, 1, "(line N)");
    else if (key == "channels") {
      for (size_t k = 1; k < r.items.size(); ++k) j.channels.push_back(enum_at(cx, r, k, kChannelNames, "(channels C ...)"));
    } else fail(cx, r, std::string("expected ") + form + ", found " + print_datum(r));
  }
  return j;
}

Datum bvh_joint_datum(const BvhJoint& j) {
  std::vector<Datum> off, ch, items{name_datum(j.name), Datum::integer(j.parent)};
  push_vec3(off, j.offset);
  items.push_back(row("offset", std::move(off)));
  for (BvhChannel c : j.channels) ch.push_back(enum_datum(kChannelNames, c));
  items.push_back(row("channels", std::move(ch)));
  if (j.has_end_site) {
    std::vector<Datum> e;
    push_vec3(e, j.end_site);
    items.push_back(row("end-site", std::move(e)));
  }
  items.push_back(row("line", {Datum::integer(j.line)}));
  return row("joint", std::move(items));
}

const PartRow<BvhSkeleton> kSkeletonRows[] = {
    {"frames", "(frames N)", false,
     [](BvhSkeleton& s, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(frames N)");
       s.frames = int_at(cx, d, 1, "(frames N)");
     },
     [](const BvhSkeleton& s, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("frames", {Datum::integer(s.frames)})); }},
    {"frame-time", "(frame-time SECONDS)", false,
     [](BvhSkeleton& s, const Datum& d, const Context& cx, int&) {
       arity(cx, d, 2, "(frame-time SECONDS)");
       s.frame_time = real_at(cx, d, 1, "(frame-time SECONDS)");
     },
     [](const BvhSkeleton& s, const CreatureDef&, std::vector<Datum>& out) { out.push_back(row("frame-time", {real(s.frame_time)})); }},
    {"joint", "(joint NAME PARENT-INDEX (offset X Y Z) (channels C ...) [(end-site X Y Z)] (line N)), in file order", true,
     [](BvhSkeleton& s, const Datum& d, const Context& cx, int&) { s.joints.push_back(bvh_joint_of(d, cx)); },
     [](const BvhSkeleton& s, const CreatureDef&, std::vector<Datum>& out) {
       for (const BvhJoint& j : s.joints) out.push_back(bvh_joint_datum(j));
     }},
    {"motion", "(motion V ...): frames x channels values, row-major", false,
     [](BvhSkeleton& s, const Datum& d, const Context& cx, int&) { s.motion = reals_after_key(cx, d, "(motion V ...)"); },
     [](const BvhSkeleton& s, const CreatureDef&, std::vector<Datum>& out) {
       std::vector<Datum> items;
       for (double v : s.motion) items.push_back(real(v));
       out.push_back(row("motion", std::move(items)));
     }},
};

}  // namespace

void read_reference(ReferenceClip& r, const Datum& d, size_t first, const Context& cx) {
  read_rows(r, kReferenceRows, d, first, cx, "(reference ...)");
}

void write_reference(const ReferenceClip& r, const CreatureDef& c, std::vector<Datum>& out) {
  write_rows(r, kReferenceRows, c, out);
}

void read_source_skeleton(BvhSkeleton& s, const Datum& d, size_t first, const Context& cx) {
  read_rows(s, kSkeletonRows, d, first, cx, "(source-skeleton ...)");
}

void write_source_skeleton(const BvhSkeleton& s, const CreatureDef& c, std::vector<Datum>& out) {
  write_rows(s, kSkeletonRows, c, out);
}

}  // namespace evo::sim::detail::form
