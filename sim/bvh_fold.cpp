// Folding a BVH figure's joints into their parents (docs/bvh.md, "Folding joints"): of the
// skeleton (fold_bvh_skeleton, for a clip of the folded figure) and of a creature's bodies
// (detail::fold_bodies, bvh_to_creature's #:fold), and the glob patterns that name the joints
// (bvh_glob_match).
#include <string>
#include <vector>

#include "sim/bvh_geometry.hpp"
#include "sim/sim.hpp"

namespace evo::sim {

namespace detail {

using namespace bvh_geometry;

void fold_bodies(CreatureDef& c, const std::vector<unsigned char>& folded, std::vector<unsigned char>& foot) {
  const size_t n = c.bodies.size();
  std::vector<int> owner(n);
  for (size_t i = 0; i < n; ++i)
    owner[i] = folded[i] ? owner[static_cast<size_t>(c.bodies[i].parent)] : static_cast<int>(i);
  // Every body's box corners in its owner's frame.
  std::vector<Vec3> lo(n, Vec3{INFINITY, INFINITY, INFINITY}), hi(n, Vec3{-INFINITY, -INFINITY, -INFINITY});
  std::vector<double> mass(n, 0.0);
  std::vector<unsigned char> took(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const BodyDef& b = c.bodies[i];
    const size_t o = static_cast<size_t>(owner[i]);
    const BodyDef& ob = c.bodies[o];
    for (int k = 0; k < 8; ++k) {
      const Vec3 corner{(k & 1 ? 0.5 : -0.5) * b.size.x, (k & 2 ? 0.5 : -0.5) * b.size.y, (k & 4 ? 0.5 : -0.5) * b.size.z};
      const Vec3 p = qrot_inv(ob.orientation, sub(add(b.position, qrot(b.orientation, corner)), ob.position));
      lo[o] = {std::min(lo[o].x, p.x), std::min(lo[o].y, p.y), std::min(lo[o].z, p.z)};
      hi[o] = {std::max(hi[o].x, p.x), std::max(hi[o].y, p.y), std::max(hi[o].z, p.z)};
    }
    mass[o] += b.body_mass();
    if (foot[i]) foot[o] = 1;
    if (folded[i]) took[o] = 1;
  }
  std::vector<int> index(n, -1);
  std::vector<BodyDef> bodies;
  std::vector<unsigned char> kept_foot;
  for (size_t i = 0; i < n; ++i) {
    if (folded[i]) continue;
    index[i] = static_cast<int>(bodies.size());
    BodyDef b = c.bodies[i];
    if (b.parent >= 0) b.parent = index[static_cast<size_t>(owner[static_cast<size_t>(b.parent)])];
    if (took[i]) {  // the box around its own box and its folded parts'
      b.size = sub(hi[i], lo[i]);
      b.position = add(b.position, qrot(b.orientation, mul(add(lo[i], hi[i]), 0.5)));
      b.mass = mass[i];
    }
    bodies.push_back(std::move(b));
    kept_foot.push_back(foot[i]);
  }
  std::vector<int> joint_index(c.joints.size(), -1);
  std::vector<JointDef> joints;
  for (size_t k = 0; k < c.joints.size(); ++k) {
    JointDef j = c.joints[k];
    if (folded[static_cast<size_t>(j.body2)]) continue;
    joint_index[k] = static_cast<int>(joints.size());
    j.body1 = index[static_cast<size_t>(owner[static_cast<size_t>(j.body1)])];
    j.body2 = index[static_cast<size_t>(j.body2)];
    joints.push_back(std::move(j));
  }
  std::vector<DofDef> dofs;
  for (DofDef d : c.dofs) {
    if (joint_index[static_cast<size_t>(d.joint)] < 0) continue;
    d.joint = joint_index[static_cast<size_t>(d.joint)];
    dofs.push_back(std::move(d));
  }
  c.bodies = std::move(bodies);
  c.joints = std::move(joints);
  c.dofs = std::move(dofs);
  foot = std::move(kept_foot);
}

}  // namespace detail

namespace {

using namespace detail::bvh_geometry;

/// A bad glob pattern (bvh_glob_match reports it as a UsageError).
struct GlobError {
  std::string what;
};

// Whether the set starting at pattern[p] == '[' matches ch; sets `end` past its ']'.
bool glob_set(std::string_view pat, size_t p, char ch, size_t& end) {
  size_t i = p + 1;
  bool negate = false;
  if (i < pat.size() && (pat[i] == '!' || pat[i] == '^')) negate = true, ++i;
  bool match = false, any = false;
  while (i < pat.size() && (pat[i] != ']' || !any)) {
    char a = pat[i];
    if (a == '\\') {
      if (++i >= pat.size()) throw GlobError{"a '\\' at the end"};
      a = pat[i];
    }
    char b = a;
    if (i + 2 < pat.size() && pat[i + 1] == '-' && pat[i + 2] != ']') {
      b = pat[i + 2];
      i += 2;
      if (b == '\\') {
        if (++i >= pat.size()) throw GlobError{"a '\\' at the end"};
        b = pat[i];
      }
      if (b < a) throw GlobError{std::string("the range ") + a + "-" + b + " is reversed"};
    }
    match = match || (ch >= a && ch <= b);
    any = true;
    ++i;
  }
  if (i >= pat.size()) throw GlobError{"a '[' without its ']'"};
  end = i + 1;
  return match != negate;
}

// Checks the whole pattern's syntax (so an error does not depend on the name tried).
void glob_check(std::string_view pat) {
  if (pat.empty()) throw GlobError{"an empty pattern"};
  for (size_t p = 0; p < pat.size();) {
    if (pat[p] == '[') {
      size_t end = p;
      glob_set(pat, p, 'a', end);
      p = end;
    } else if (pat[p] == '\\') {
      if (p + 1 >= pat.size()) throw GlobError{"a '\\' at the end"};
      p += 2;
    } else {
      ++p;
    }
  }
}

// Iterative glob match with one backtrack point per '*' (the classic two-pointer scheme).
bool glob_run(std::string_view pat, std::string_view s) {
  size_t p = 0, i = 0, star_p = std::string_view::npos, star_i = 0;
  while (i < s.size()) {
    if (p < pat.size() && pat[p] == '*') {
      star_p = ++p;
      star_i = i;
      continue;
    }
    if (p < pat.size()) {
      bool ok = false;
      size_t next = p + 1;
      if (pat[p] == '?') ok = true;
      else if (pat[p] == '[') ok = glob_set(pat, p, s[i], next);
      else if (pat[p] == '\\') ok = pat[p + 1] == s[i], next = p + 2;
      else ok = pat[p] == s[i];
      if (ok) {
        p = next;
        ++i;
        continue;
      }
    }
    if (star_p == std::string_view::npos) return false;
    p = star_p;
    i = ++star_i;
  }
  while (p < pat.size() && pat[p] == '*') ++p;
  return p == pat.size();
}

}  // namespace

bool bvh_glob_match(std::string_view pattern, std::string_view name, std::string_view who) {
  try {
    glob_check(pattern);
    return glob_run(pattern, name);
  } catch (const GlobError& e) {
    throw evo::UsageError(std::string(who) + ": bad joint name pattern \"" + std::string(pattern) + "\" (" + e.what +
                          "; a glob: * any characters, ? one, [abc] [a-z] [!a] a set, \\ quotes)");
  }
}

std::vector<std::string> bvh_fold_matches(const BvhSkeleton& skel, const std::vector<std::string>& patterns,
                                          std::string_view who) {
  std::vector<unsigned char> hit(skel.joints.size(), 0);
  for (const std::string& pat : patterns) {
    bool any = false;
    for (size_t i = 0; i < skel.joints.size(); ++i) {
      if (!bvh_glob_match(pat, skel.joints[i].name, who)) continue;
      if (i == 0)
        throw evo::UsageError(std::string(who) + ": fold pattern \"" + pat + "\" matches the ROOT '" + skel.joints[0].name +
                              "', which cannot be folded (it has no parent)");
      hit[i] = 1;
      any = true;
    }
    if (!any)
      throw evo::UsageError(std::string(who) + ": fold pattern \"" + pat + "\" matches no joint of the BVH (" +
                            std::to_string(skel.joints.size()) + " joints, names are case-sensitive)");
  }
  std::vector<std::string> out;
  for (size_t i = 0; i < skel.joints.size(); ++i)
    if (hit[i]) out.push_back(skel.joints[i].name);
  return out;
}

BvhSkeleton fold_bvh_skeleton(const BvhSkeleton& skel, const std::vector<std::string>& folded, std::string_view who) {
  const size_t n = skel.joints.size();
  std::vector<unsigned char> gone(n, 0);
  for (const std::string& f : folded) {
    const int k = skel.joint_index(f);
    if (k < 0) throw evo::UsageError(std::string(who) + ": no joint '" + f + "' to fold in the BVH skeleton");
    if (k == 0) throw evo::UsageError(std::string(who) + ": '" + f + "' is the ROOT, which cannot be folded");
    gone[static_cast<size_t>(k)] = 1;
  }
  for (size_t i = 1; i < n; ++i)
    if (skel.joints[i].parent < 0 || static_cast<size_t>(skel.joints[i].parent) >= i)
      throw evo::UsageError(std::string(who) + ": joints must be in file order with parents first");
  std::vector<int> index(n, -1);
  std::vector<Vec3> to_owner(n);  // each joint's offset from its nearest kept ancestor-or-self
  std::vector<int> owner(n);
  BvhSkeleton out;
  out.frame_time = skel.frame_time;
  out.frames = skel.frames;
  for (size_t i = 0; i < n; ++i) {
    const BvhJoint& j = skel.joints[i];
    Vec3 off = j.offset;
    int p = j.parent;
    if (p >= 0 && gone[static_cast<size_t>(p)]) {
      off = add(to_owner[static_cast<size_t>(p)], off);
      p = owner[static_cast<size_t>(p)];
    }
    if (gone[i]) {
      to_owner[i] = off;
      owner[i] = p;
      continue;
    }
    owner[i] = static_cast<int>(i);
    index[i] = static_cast<int>(out.joints.size());
    BvhJoint k = j;
    k.offset = off;
    k.parent = p < 0 ? -1 : index[static_cast<size_t>(p)];
    out.joints.push_back(std::move(k));
  }
  // A kept joint whose children were all folded: an End Site at its one folded child.
  for (size_t i = 0; i < n; ++i) {
    if (gone[i]) continue;
    BvhJoint& k = out.joints[static_cast<size_t>(index[i])];
    if (k.has_end_site) continue;
    const std::vector<int> kids = skel.children(static_cast<int>(i));
    bool kept_child = false;
    for (int c : kids) kept_child = kept_child || !gone[static_cast<size_t>(c)];
    if (!kept_child && kids.size() == 1) {
      k.has_end_site = true;
      k.end_site = skel.joints[static_cast<size_t>(kids[0])].offset;
    }
  }
  if (!skel.motion.empty()) {
    size_t width = 0;
    std::vector<unsigned char> keep;
    for (size_t i = 0; i < n; ++i)
      for (size_t ch = 0; ch < skel.joints[i].channels.size(); ++ch) keep.push_back(!gone[i]), ++width;
    const size_t rows = skel.motion.size() / std::max<size_t>(width, 1);
    for (size_t r = 0; r < rows; ++r)
      for (size_t v = 0; v < width; ++v)
        if (keep[v]) out.motion.push_back(skel.motion[r * width + v]);
  }
  return out;
}

}  // namespace evo::sim
