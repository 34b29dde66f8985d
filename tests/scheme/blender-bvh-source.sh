#!/usr/bin/env bash
# tests/scheme/blender-bvh-source.sh EVOMOTION MOCAP-DATA TEST-DATA: docs/bvh.md's recipe for
# laying an export next to its source clip, run. export-bvh of the mocap walk's creature and of
# the toe rig's (all-zero controllers) import into Debian's Blender (with the documented 'rU'
# work-around) in one scene with their source clips: each export's armature has the source's
# bones, in the same order, with the same rest heads and tails (the same OFFSETs and units).
set -euo pipefail
evomotion=$1 shared=$2 data=$3
tmp=$(mktemp -d "${TMPDIR:-/tmp}/evomotion-blender-source.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
export GUILE_AUTO_COMPILE=0
"$evomotion" -c "(define (export file limits out)
    (let* ((figure (bvh->creature file #:limits limits))
           (t (task-with walk-task #:creature figure #:max-steps 60))
           (still (make-controller (map (lambda (d) (cons d (string->genome \"0\" (task-operators t))))
                                        (creature-dofs figure)))))
      (export-bvh still t out)))
  (export \"$shared/mocapbank-walk.bvh\" \"$shared/mocapbank-walk.limits\" \"$tmp/walk-export.bvh\")
  (export \"$data/toe-rig.bvh\" \"$data/toe-rig.limits\" \"$tmp/toe-export.bvh\")"
out=$(blender -b --factory-startup -noaudio --python-expr "
import builtins, bpy
open_ = builtins.open
builtins.open = lambda f, mode='r', *a, **k: open_(f, mode.replace('U', ''), *a, **k)
def armature(path):
    before = set(bpy.context.scene.objects)
    bpy.ops.import_anim.bvh(filepath=path, update_scene_fps=True, update_scene_duration=True)
    return [o for o in bpy.context.scene.objects if o not in before and o.type == 'ARMATURE'][0]
for source, export in (('$shared/mocapbank-walk.bvh', '$tmp/walk-export.bvh'), ('$data/toe-rig.bvh', '$tmp/toe-export.bvh')):
    a, b = armature(source), armature(export)
    na, nb = [x.name for x in a.data.bones], [x.name for x in b.data.bones]
    same = na == nb
    worst = max(max((x.head_local - y.head_local).length, (x.tail_local - y.tail_local).length)
                for x, y in zip(a.data.bones, b.data.bones)) if same else -1
    print('RESULT', export, same, len(na), len(nb), worst)
print('OBJECTS', len([o for o in bpy.context.scene.objects if o.type == 'ARMATURE']))" 2>&1) || fail "blender failed: $out"
grep -q '^OBJECTS 4$' <<<"$out" || fail "the scene does not hold the four armatures: $out"
while read -r _ file same na nb worst; do
  [ "$same" = True ] || fail "$file: bones differ from the source's ($nb against $na)"
  [ "$na" -gt 1 ] || fail "$file: only $na bones"
  python3 -c "import sys; sys.exit(0 if 0 <= float('$worst') < 1e-4 else 1)" ||
    fail "$file: rest heads or tails differ from the source's by $worst"
  echo "$file: $na bones as in the source, rest pose within $worst"
done < <(grep '^RESULT' <<<"$out")
[ "$(grep -c '^RESULT' <<<"$out")" = 2 ] || fail "not both files checked: $out"
echo "blender source test: passed"
