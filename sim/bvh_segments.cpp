// The segment classes of a BVH figure's joints by name (trunk, clavicle, head, arm parts, leg
// parts) and de Leva's table of their mass shares and DeepMimic's torque limits (docs/bvh.md,
// "Mass" and "Motor strength"), which sim/bvh_creature.cpp applies.
#include <cctype>
#include <initializer_list>
#include <string>
#include <vector>

#include "sim/sim.hpp"

namespace evo::sim {

const SegmentClassRow kSegmentClassTable[kSegmentClasses] = {
    {SegmentClass::Trunk, 43.46, 200.0},    {SegmentClass::Clavicle, 0.0, 100.0},
    {SegmentClass::Head, 6.94, 50.0},       {SegmentClass::UpperArm, 2.71, 100.0},
    {SegmentClass::Forearm, 1.62, 60.0},    {SegmentClass::Hand, 0.61, 60.0},
    {SegmentClass::Thigh, 14.16, 200.0},    {SegmentClass::Shank, 4.33, 150.0},
    {SegmentClass::Foot, 1.37, 90.0},
};

std::string_view segment_class_name(SegmentClass c) {
  switch (c) {
    case SegmentClass::Trunk: return "trunk";
    case SegmentClass::Clavicle: return "clavicle";
    case SegmentClass::Head: return "head";
    case SegmentClass::UpperArm: return "upper-arm";
    case SegmentClass::Forearm: return "forearm";
    case SegmentClass::Hand: return "hand";
    case SegmentClass::Thigh: return "thigh";
    case SegmentClass::Shank: return "shank";
    case SegmentClass::Foot: return "foot";
  }
  return "?";
}

std::vector<SegmentClass> bvh_segment_classes(const BvhSkeleton& skel) {
  const size_t n = skel.joints.size();
  std::vector<std::string> lower(n);
  for (size_t i = 0; i < n; ++i)
    for (char ch : skel.joints[i].name) lower[i] += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const auto has = [&](size_t i, std::initializer_list<const char*> words) {
    for (const char* w : words)
      if (lower[i].find(w) != std::string::npos) return true;
    return false;
  };
  // An "arm" below joint i that is not a forearm (Mixamo's LeftShoulder -> LeftArm).
  const auto arm_below = [&](size_t i) {
    for (size_t k = i + 1; k < n; ++k) {
      int a = skel.joints[k].parent;
      while (a >= 0 && static_cast<size_t>(a) != i) a = skel.joints[static_cast<size_t>(a)].parent;
      if (a >= 0 && lower[k].find("arm") != std::string::npos && lower[k].find("forearm") == std::string::npos &&
          lower[k].find("lowerarm") == std::string::npos)
        return true;
    }
    return false;
  };
  std::vector<SegmentClass> out(n, SegmentClass::Trunk);
  for (size_t i = 1; i < n; ++i) {
    SegmentClass c;
    const bool hip = lower[i].find("hip") != std::string::npos && lower[i].find("hips") == std::string::npos;
    if (has(i, {"toe", "foot", "ankle", "heel"})) c = SegmentClass::Foot;
    else if (has(i, {"upleg", "thigh"}) || hip) c = SegmentClass::Thigh;
    else if (has(i, {"knee", "shin", "calf", "leg"})) c = SegmentClass::Shank;
    else if (has(i, {"hand", "wrist", "finger", "thumb", "index", "middle", "ring", "pinky"})) c = SegmentClass::Hand;
    else if (has(i, {"forearm", "elbow", "lowerarm"})) c = SegmentClass::Forearm;
    else if (has(i, {"collar", "clavicle"})) c = SegmentClass::Clavicle;
    else if (has(i, {"shoulder"})) c = arm_below(i) ? SegmentClass::Clavicle : SegmentClass::UpperArm;
    else if (has(i, {"arm"})) c = SegmentClass::UpperArm;
    else if (has(i, {"head", "neck", "skull", "jaw"})) c = SegmentClass::Head;
    else {
      // Unmatched: the parent's class below a limb or the head (an end part), else the trunk.
      const SegmentClass pc = out[static_cast<size_t>(skel.joints[i].parent)];
      c = pc == SegmentClass::Clavicle ? SegmentClass::Trunk : pc;
    }
    out[i] = c;
  }
  return out;
}

}  // namespace evo::sim
