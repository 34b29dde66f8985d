// Reference-clip primitives: a creature with a BVH clip as its reference (track-task), and
// what the clip holds (its length, lowest root, lowest up axis, the DOFs it takes past the
// stops, the bodies it puts on the floor). docs/scheme.md, "Creatures"; docs/sim.md,
// "Reference clips".
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"

namespace evo::guile {
namespace {

/// A DeepMimic motion file is JSON: its first character other than white space is "{"; a BVH
/// file starts with HIERARCHY.
bool is_deepmimic_motion(const std::string& text) {
  const size_t at = text.find_first_not_of(" \t\r\n");
  return at != std::string::npos && text[at] == '{';
}

/// (%clip-format FILE): 'deepmimic for a DeepMimic motion file, else 'bvh.
SCM prim_clip_format(SCM file) {
  require(scm_is_string(file), file, 1, "track-task", "string");
  return guarded("track-task", [&] { return make_symbol(is_deepmimic_motion(read_file(to_string(file))) ? "deepmimic" : "bvh"); });
}

/// (%creature-with-clip CR FILE START?): CR with the BVH clip or DeepMimic motion FILE as its reference clip (the
/// "phase" and "(ref L J)" sensors), named CR's name + "+" + the file's stem and registered;
/// its episodes start in the clip's first frame if START? is true, else in the initial pose.
SCM prim_creature_with_clip(SCM c, SCM file, SCM start) {
  const char* subr = "track-task";
  require(is_creature(c), c, 1, subr, "creature");
  require(scm_is_string(file), file, 2, subr, "string");
  require(scm_is_bool(start), start, 3, subr, "boolean");
  const bool from_clip = scm_is_true(start);
  return guarded(subr, [&] {
    sim::CreatureDef def = creature_of(c).def;
    const std::string path = to_string(file);
    std::string stem = std::filesystem::path(path).stem().string();
    for (char& ch : stem)
      if (ch == ' ' || ch == '\t' || ch == '(' || ch == ')' || ch == ';' || ch == '"') ch = '_';
    const std::string text = read_file(path);
    if (is_deepmimic_motion(text)) {
      def.reference = sim::read_deepmimic_motion(text, def, path, stem);
    } else {
      def.reference = sim::reference_clip(def, sim::read_bvh(text, path), stem);
    }
    if (!from_clip) {
      def.reference.start_position.clear();
      def.reference.start_orientation.clear();
    }
    def.name += "+" + stem + (from_clip ? "" : "@rest");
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

/// (%creature-clip-lowest-up CR): the smallest Y component of the root body's up axis over CR's
/// reference clip (what the horizontal constraint reads), or #f without a clip.
SCM prim_creature_clip_lowest_up(SCM c) {
  require(is_creature(c), c, 1, "creature-clip-lowest-up", "creature");
  const sim::ReferenceClip& r = creature_of(c).def.reference;
  if (r.frames <= 0) return SCM_BOOL_F;
  double low = 1.0;
  for (const sim::Vec3& u : r.root_up) low = std::min(low, u.y);
  return scm_from_double(low);
}

/// (%creature-clip-outside-stops CR): for each DOF whose reference-clip angle leaves its
/// joint's stops in some frame, (DOF SHARE MIN MAX LO HI): the share of frames outside, the
/// clip's extremes and the stops (radians), in DOF order; '() without a clip.
SCM prim_creature_clip_outside_stops(SCM c) {
  require(is_creature(c), c, 1, "creature-clip-outside-stops", "creature");
  return guarded("creature-clip-outside-stops", [&] {
    const sim::CreatureDef& d = creature_of(c).def;
    const sim::ReferenceClip& r = d.reference;
    SCM out = SCM_EOL;
    const size_t n = d.dofs.size();
    for (size_t k = n; k-- > 0;) {
      const sim::DofDef& dof = d.dofs[k];
      const sim::JointDef& j = d.joints[static_cast<size_t>(dof.joint)];
      const double lo = j.lo[dof.axis], hi = j.hi[dof.axis];
      int outside = 0;
      double mn = INFINITY, mx = -INFINITY;
      for (int f = 0; f < r.frames; ++f) {
        const double a = r.angles[static_cast<size_t>(f) * n + k];
        mn = std::min(mn, a);
        mx = std::max(mx, a);
        if (a < lo || a > hi) ++outside;
      }
      if (outside > 0)
        out = scm_cons(scm_list_n(make_symbol(dof.name), scm_from_double(static_cast<double>(outside) / r.frames),
                                  scm_from_double(mn), scm_from_double(mx), scm_from_double(lo), scm_from_double(hi),
                                  SCM_UNDEFINED),
                       out);
    }
    return out;
  });
}

/// (%creature-clip-grounded CR): the names of the bodies other than feet that CR's reference
/// clip puts on the floor (ReferenceClip::grounded), as symbols; '() without a clip.
SCM prim_creature_clip_grounded(SCM c) {
  require(is_creature(c), c, 1, "creature-clip-grounded", "creature");
  return guarded("creature-clip-grounded", [&] {
    const sim::CreatureDef& d = creature_of(c).def;
    std::vector<std::string> names;
    for (int b : d.reference.grounded) names.push_back(d.bodies[static_cast<size_t>(b)].name);
    return make_symbol_list(names);
  });
}

}  // namespace

void init_clip_glue() {
  define_primitive("%creature-with-clip", prim_creature_with_clip);
  define_primitive("%clip-format", prim_clip_format);
  define_primitive("%creature-clip-seconds", prim_creature_clip_seconds);
  define_primitive("%creature-clip-grounded", prim_creature_clip_grounded);
  define_primitive("%creature-clip-outside-stops", prim_creature_clip_outside_stops);
  define_primitive("%creature-clip-lowest-up", prim_creature_clip_lowest_up);
  define_primitive("%creature-clip-lowest-root", prim_creature_clip_lowest_root);
}

}  // namespace evo::guile
