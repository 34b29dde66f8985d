// evomotion gltf: glTF 2.0 export of runs (target evo_gltf).
//
// The contract of the gltf layer. It links sim and Debian's TinyGLTF only (no Guile, no GL):
// a GltfWriter is a sim::FrameSink, like sim's BvhWriter, that samples a run at a chosen
// frame rate and writes the figure and its motion as glTF 2.0 (.glb or .gltf). Layout of the
// file, units and the sampling rule: docs/gltf.md.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "sim/sim.hpp"

namespace evo::gltf {

/// glTF export settings.
/// The lowest frame rate the writer takes (a frame every 1000 s): the run report samples a very
/// long run this sparsely to bound what it embeds (export-gltf itself takes [1, 1000]).
inline constexpr double kMinGltfFps = 0.001;

struct GltfWriteOptions {
  double fps = 30.0;          ///< animation frames per second, in [kMinGltfFps, 1000]; frame k is at time k / fps
  bool binary = true;         ///< .glb (true) or .gltf text with its buffer embedded as a data: URI
  bool scene_geometry = true; ///< also write the beam of a beam scene and the target as static boxes
  std::string animation;      ///< the animation's name (empty: "motion")
};

/// True for a path ending in ".glb", false for ".gltf" (either case); throws evo::UsageError
/// naming `who` for any other extension.
bool gltf_binary_for_path(const std::string& path, const std::string& who = "export-gltf");

/// One sampled frame: every body's world pose at time `time`.
struct GltfFrame {
  double time = 0.0;                       ///< seconds since the start (k / fps)
  std::vector<sim::BodyTransform> bodies;  ///< one per CreatureDef body, in body order
};

/// A FrameSink that samples a run at `options.fps` and writes it as glTF 2.0 at end():
/// - per body, a joint node at the body's pivot (the anchor of the joint attaching it to its
///   parent; the root's centre), its rotation the identity in the initial pose, parented as
///   the bodies are, named as the body's source (the BVH joint name, "LeftKnee") or else the
///   attaching joint's name ("left-shoulder"; the root: the creature's name); together they
///   form skin 0 (inverse bind matrices of the initial pose), ready to bind a mesh to;
/// - per body, a child node of its joint node named as the body, holding the mesh of its
///   solid (sim::shape_mesh of its shape and size: a box, a capsule or a sphere; the viewer's
///   colour: the root blue, other bodies yellow), so its world transform is the body's;
/// - one animation ("motion") with a translation and a rotation channel (LINEAR) per joint
///   node, keyed at k / fps for every k with k / fps within the run.
/// Metres, Y up, right-handed, as glTF requires (the simulator's own frame). A pose between
/// two simulation steps is interpolated (positions linearly, orientations by the shorter
/// slerp); a keyframe that falls on a step is that step's pose. Non-finite poses throw
/// std::runtime_error at frame() and nothing is written. The file is written with
/// evo::write_file_atomic (never partial).
class GltfWriter : public sim::FrameSink {
 public:
  /// Writes to `path` at end(); an empty path keeps the bytes in memory only. UsageError for
  /// fps outside [kMinGltfFps, 1000].
  explicit GltfWriter(std::string path, GltfWriteOptions options = {});
  /// Builds the node hierarchy from the creature (UsageError unless its bodies form a tree).
  void begin(const sim::CreatureDef& creature, const sim::SceneDef& scene) override;
  /// Samples every keyframe time up to `time` (steps must increase).
  void frame(int step, double time, std::span<const sim::BodyTransform> bodies) override;
  /// Builds the glTF model and writes the file.
  void end(const sim::RunRecord& record) override;
  /// The sampled frames so far (all of them after end()).
  const std::vector<GltfFrame>& frames() const { return frames_; }
  /// The file's bytes, set by end().
  const std::string& bytes() const { return bytes_; }

 private:
  std::string path_;                     ///< output file ("" for memory only)
  GltfWriteOptions opt_;                 ///< frame rate, format, scene geometry
  sim::CreatureDef creature_;            ///< the figure, from begin()
  sim::SceneDef scene_;                  ///< the scene, from begin()
  std::vector<GltfFrame> frames_;        ///< sampled frames, frame k at k / fps
  std::vector<sim::BodyTransform> last_; ///< the previous simulation frame
  double last_time_ = 0.0;               ///< its time
  int last_step_ = -1;                   ///< its step (-1: none yet)
  std::string bytes_;                    ///< the file, set by end()
  bool begun_ = false;                   ///< begin() has run
};

/// Replays `controller` on `task` with run_episode and writes the run to `path` (.glb or
/// .gltf by its extension, which overrides options.binary) through a GltfWriter; returns
/// the run's record.
sim::RunRecord export_gltf(const sim::TaskDef& task, const evo::Controller& controller, const std::string& path,
                           const GltfWriteOptions& options = {});

/// The GLB bytes of a replay of `controller` on `task`, written nowhere (for embedding, e.g.
/// in the run report); `record`, if given, receives the run's record.
std::string gltf_bytes(const sim::TaskDef& task, const evo::Controller& controller,
                       const GltfWriteOptions& options = {}, sim::RunRecord* record = nullptr);

/// Standard base64 (RFC 4648, with padding) of `bytes`, for data: URIs.
std::string base64(std::string_view bytes);

}  // namespace evo::gltf
