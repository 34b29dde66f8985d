// libFuzzer target: the BVH reader (read_bvh), then bvh_to_creature on every file that
// reads. Only ParseError may escape read_bvh; bvh_to_creature may also refuse a figure that
// does not make a valid creature (UsageError, as documented). A skeleton that reads must
// hold frames * channel_count() motion values and a creature built from it must validate.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sim/sim.hpp"

namespace {

/// Stops the run with a crash report when an oracle fails.
void require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

/// libFuzzer entry point: one input is one BVH file's text.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  evo::sim::BvhSkeleton s;
  try {
    s = evo::sim::read_bvh(text, "fuzz.bvh");
  } catch (const evo::ParseError&) {
    return 0;
  }
  require(!s.joints.empty());
  require(s.motion.size() == static_cast<size_t>(s.frames) * static_cast<size_t>(s.channel_count()));
  try {
    const evo::sim::CreatureDef c = evo::sim::bvh_to_creature(s, evo::sim::JointLimits{});
    evo::sim::validate(c);
  } catch (const evo::ParseError&) {
  } catch (const evo::UsageError&) {
  }
  return 0;
}
