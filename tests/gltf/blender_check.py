# blender -b --factory-startup -noaudio --python-exit-code 1 -P blender_check.py -- FILE STEM [FILE STEM]...
#
# For each pair, in a fresh empty scene: imports FILE (.glb or .gltf) with Blender's own glTF
# importer (import_scene.gltf); checks that it made one armature whose bones are exactly the
# joint names in STEM.joints (the skin's joints); and compares, at every frame STEM.tsv lists (gltf-fixture's output: frame, time, body, x y z, w x y z), the world
# transform Blender gives the object named as the body with the simulation's pose, within
# 1e-4 (positions in metres, rotations as the largest quaternion component difference up to
# sign); and that each body's mesh object has the vertex count STEM.meshes gives (its box,
# capsule or sphere). Blender is Z up: its (x, y, z) is glTF's (x, -z, y). Exits 1 on any mismatch, a
# missing object or an import failure (an exception: --python-exit-code 1).
import sys

import numpy

numpy.bool = bool  # Debian's Blender 3.4 importer still uses numpy.bool, gone from numpy 1.24
import bpy
from mathutils import Matrix, Quaternion

argv = sys.argv[sys.argv.index("--") + 1:]
if len(argv) == 0 or len(argv) % 2:
    raise SystemExit("usage: blender ... -P blender_check.py -- FILE STEM [FILE STEM]...")
# Blender -> glTF axes: (x, y, z) -> (x, z, -y), as a rotation matrix.
to_gltf = Matrix(((1, 0, 0), (0, 0, 1), (0, -1, 0)))
fps = 30


def check(path, stem):
    expected = stem + ".tsv"
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = fps
    scene.render.fps_base = 1.0
    bpy.ops.import_scene.gltf(filepath=path)
    with open(stem + ".joints") as f:
        joints = [line.rstrip("\n") for line in f if line.strip()]
    armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
    if len(armatures) != 1:
        raise SystemExit("blender_check: %s: %d armatures, expected 1" % (path, len(armatures)))
    bones = sorted(b.name for b in armatures[0].data.bones)
    if bones != sorted(joints):
        raise SystemExit("blender_check: %s: the armature's bones are %s, expected %s" % (path, bones, sorted(joints)))
    # Each body's solid: the mesh object named as the body has its shape_mesh's vertices (a
    # capsule or sphere is not imported as a box).
    meshes = 0
    with open(stem + ".meshes") as f:
        for line in f:
            meshes += 1
            body, shape, count = line.rstrip("\n").split("\t")
            obj = bpy.data.objects.get(body)
            if obj is None or obj.type != "MESH":
                raise SystemExit("blender_check: %s: no mesh object named %r" % (path, body))
            if len(obj.data.vertices) != int(count):
                raise SystemExit("blender_check: %s: body %s (%s) has %d vertices, expected %s" %
                                 (path, body, shape, len(obj.data.vertices), count))
    rows = []
    with open(expected) as f:
        for line in f:
            c = line.rstrip("\n").split("\t")
            rows.append((int(c[0]), c[2], [float(v) for v in c[3:6]], [float(v) for v in c[6:10]]))
    if not rows:
        raise SystemExit("blender_check: no rows in " + expected)
    worst_p = worst_q = 0.0
    frames = sorted({r[0] for r in rows})
    for frame in frames:
        scene.frame_set(frame)
        bpy.context.view_layer.update()
        for (k, body, p, q) in rows:
            if k != frame:
                continue
            obj = bpy.data.objects.get(body)
            if obj is None:
                raise SystemExit("blender_check: %s: no object named %r after import (objects: %s)" %
                                 (path, body, sorted(o.name for o in bpy.data.objects)))
            loc, rot, scale = obj.matrix_world.decompose()
            gp = to_gltf @ loc
            gr = (to_gltf @ rot.to_matrix() @ to_gltf.transposed()).to_quaternion()
            dp = max(abs(gp[i] - p[i]) for i in range(3))
            sq = Quaternion((q[0], q[1], q[2], q[3]))
            dq = min(max(abs(gr[i] - sq[i]) for i in range(4)), max(abs(gr[i] + sq[i]) for i in range(4)))
            worst_p, worst_q = max(worst_p, dp), max(worst_q, dq)
            if dp > 1e-4 or dq > 1e-4 or max(abs(s - 1) for s in scale) > 1e-4:
                raise SystemExit("blender_check: %s frame %d body %s: Blender has position %s rotation %s scale %s, "
                                 "the simulation %s %s" % (path, frame, body, tuple(gp), tuple(gr), tuple(scale), p, q))
    print("blender_check: %s: %d bones as named; %d meshes of their solids' vertex counts; %d bodies at frames %s match within 1e-4 (worst position %.2e m, quaternion %.2e)"
          % (path, len(bones), meshes, len({r[1] for r in rows}), frames, worst_p, worst_q))
    return {o.name: o.type for o in bpy.data.objects}


for i in range(0, len(argv), 2):
    check(argv[i], argv[i + 1])
