#!/usr/bin/env bash
# tests/scheme/blender-bvh.sh EVOMOTION: docs/bvh.md's Blender recipe, run. export-bvh's default
# 30 fps and #:fps 24 files import into Debian's Blender (with the documented 'rU' work-around)
# with the scene rate taken from the file, one keyframe per BVH frame and no zero-length
# bone warning.
set -euo pipefail
evomotion=$1
tmp=$(mktemp -d "${TMPDIR:-/tmp}/evomotion-blender.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
export GUILE_AUTO_COMPILE=0
"$evomotion" -c "(define t (task-with walk-task #:max-steps 300))
  (define c (random-controller t #:seed 4))
  (export-bvh c t \"$tmp/walk.bvh\")
  (export-bvh c t \"$tmp/walk24.bvh\" #:fps 24)"
for f in walk walk24; do
  frames=$(sed -n 's/^Frames: *//p' "$tmp/$f.bvh")
  out=$(blender -b --factory-startup --python-expr "
import builtins, bpy
open_ = builtins.open
builtins.open = lambda f, mode='r', *a, **k: open_(f, mode.replace('U', ''), *a, **k)
bpy.ops.import_anim.bvh(filepath='$tmp/$f.bvh', update_scene_fps=True, update_scene_duration=True)
s = bpy.context.scene
arm = [o for o in s.objects if o.type == 'ARMATURE'][0]
start, end = arm.animation_data.action.frame_range
print('RESULT', s.render.fps, s.render.fps_base, int(end - start) + 1, len(arm.data.bones))" 2>&1) || fail "blender failed: $out"
  read -r _ fps base end bones < <(grep '^RESULT' <<<"$out") || fail "no result from blender: $out"
  want=$([ "$f" = walk ] && echo 30 || echo 24)
  [ "$fps" = "$want" ] && [ "$base" = 1.0 ] || fail "$f.bvh: the scene rate is $fps/$base, not $want"
  [ "$end" = "$frames" ] || fail "$f.bvh: the animation has $end frames, the file $frames"
  [ "$bones" = 5 ] || fail "$f.bvh: $bones bones, expected the Sims creature's 5"
  ! grep -q "zero length" <<<"$out" || fail "$f.bvh: Blender warns of a zero-length bone: $(grep "zero length" <<<"$out")"
done
echo "blender test: passed"
