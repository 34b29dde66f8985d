// scheme/gltf_glue.cpp: glTF export and the run report's C++ helpers: %export-gltf,
// %gltf-base64, %base64-file and %three-js-dir.
//
// Boundary (boundary.hpp): arguments are type-checked before any C++ object exists; bodies run
// under guarded(), so a C++ exception becomes a Scheme error naming the public procedure.
#include "gltf/gltf.hpp"
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"

#include <algorithm>
#include <cstdlib>

#ifndef EVO_THREE_DIR
#define EVO_THREE_DIR "/usr/share/javascript/three"
#endif

namespace evo::guile {
namespace {

/// True for a real in [1, 1000]: a frame rate.
bool is_fps(SCM x) { return is_real(x) && to_double(x) >= 1 && to_double(x) <= 1000; }

/// (%export-gltf C DEF FILE FPS): replays C and writes FILE (.glb or .gltf); returns the run record.
SCM prim_export_gltf(SCM c, SCM def, SCM file, SCM fps) {
  require(is_controller(c), c, 1, "export-gltf", "controller");
  require(is_task_def(def), def, 2, "export-gltf", "task definition");
  require(scm_is_string(file), file, 3, "export-gltf", "file name ending in .glb or .gltf");
  require(is_fps(fps), fps, 4, "export-gltf", "frame rate in [1, 1000]");
  return guarded("export-gltf", [&] {
    const sim::TaskDef& task = task_def_of(def).def;
    const std::string path = to_string(file);
    gltf::gltf_binary_for_path(path, "export-gltf");
    check_fits(task, controller_of(c));
    gltf::GltfWriteOptions o;
    o.fps = to_double(fps);
    return wrap_run(run_box(task, gltf::export_gltf(task, controller_of(c).controller, path, o)));
  });
}

/// (%export-clip-gltf DEF FILE FPS): DEF's reference clip played as it is (sim::play_clip) and
/// written to FILE (.glb or .gltf) as %export-gltf writes a run; returns the record.
SCM prim_export_clip_gltf(SCM def, SCM file, SCM fps) {
  require(is_task_def(def), def, 1, "export-gltf", "task definition");
  require(scm_is_string(file), file, 2, "export-gltf", "file name ending in .glb or .gltf");
  require(is_fps(fps), fps, 3, "export-gltf", "frame rate in [1, 1000]");
  return guarded("export-gltf", [&] {
    const sim::TaskDef& task = task_def_of(def).def;
    const std::string path = to_string(file);
    gltf::GltfWriteOptions o;
    o.fps = to_double(fps);
    o.binary = gltf::gltf_binary_for_path(path, "export-gltf");
    gltf::GltfWriter w(path, o);
    return wrap_run(run_box(task, sim::play_clip(task, &w)));
  });
}

/// True for a real in [gltf::kMinGltfFps, 1000]: a frame rate the run report may sample at.
bool is_report_fps(SCM x) { return is_real(x) && to_double(x) >= gltf::kMinGltfFps && to_double(x) <= 1000; }

/// (%gltf-base64 C DEF FPS): (BASE64 . RUN): the GLB of a replay of C, base64-encoded, and
/// the run record. Nothing is written.
SCM prim_gltf_base64(SCM c, SCM def, SCM fps) {
  require(is_controller(c), c, 1, "gltf-base64", "controller");
  require(is_task_def(def), def, 2, "gltf-base64", "task definition");
  require(is_report_fps(fps), fps, 3, "gltf-base64", "frame rate in [0.001, 1000]");
  return guarded("gltf-base64", [&] {
    const sim::TaskDef& task = task_def_of(def).def;
    check_fits(task, controller_of(c));
    gltf::GltfWriteOptions o;
    o.fps = to_double(fps);
    sim::RunRecord record;
    const std::string b64 = gltf::base64(gltf::gltf_bytes(task, controller_of(c).controller, o, &record));
    SCM text = make_string(b64);
    return scm_cons(text, wrap_run(run_box(task, std::move(record))));
  });
}

/// (%base64-file FILE): the bytes of FILE, base64-encoded (for data: URIs).
SCM prim_base64_file(SCM file) {
  require(scm_is_string(file), file, 1, "base64-file", "file name");
  return guarded("base64-file", [&] { return make_string(gltf::base64(read_file(to_string(file)))); });
}

/// (%three-js-dir): where three.js is read from: $EVOMOTION_THREE_DIR, else the directory
/// found when evomotion was built (Debian's libjs-three: /usr/share/javascript/three).
SCM prim_three_js_dir() {
  const char* env = std::getenv("EVOMOTION_THREE_DIR");
  return make_string(env && *env ? env : EVO_THREE_DIR);
}

}  // namespace

void init_gltf_glue() {
  define_primitive("%export-gltf", prim_export_gltf);
  define_primitive("%export-clip-gltf", prim_export_clip_gltf);
  define_primitive("%gltf-base64", prim_gltf_base64);
  define_primitive("%base64-file", prim_base64_file);
  define_primitive("%three-js-dir", prim_three_js_dir);
}

}  // namespace evo::guile
