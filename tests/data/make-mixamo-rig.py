#!/usr/bin/env python3
"""Writes tests/data/mixamo-rig.bvh: a SYNTHETIC Mixamo-style rig, made by this script for
evomotion's tests (issue 31, "Rigs as animators export them"). It is not a Mixamo export and
holds no Adobe data: the joint names and hierarchy follow the ones Mixamo's FBX/BVH exports
use (Hips, Spine, Spine1, Spine2, Neck, Head, HeadTop_End, LeftShoulder, LeftArm, LeftForeArm,
LeftHand, LeftHandThumb1-4, LeftHandIndex1-4, Middle, Ring, Pinky, the right side mirrored,
LeftUpLeg, LeftLeg, LeftFoot, LeftToeBase, LeftToe_End, ...), the offsets are round numbers in
centimetres of an adult about 1.8 m tall in a T-pose (facing +Z, Y up, its left at +X), and
the motion is 10 frames of a small sway made from sines.

Deterministic: the output depends on nothing but this file. Run from the checkout:
    python3 tests/data/make-mixamo-rig.py > tests/data/mixamo-rig.bvh
"""
import math

ROT = "Zrotation Xrotation Yrotation"

# (name, parent, offset cm, end site or None); parents come first.
joints = []


def joint(name, parent, offset, end=None):
    joints.append((name, parent, offset, end))


joint("Hips", None, (0.0, 100.0, 0.0))
joint("Spine", "Hips", (0.0, 9.9, -1.2))
joint("Spine1", "Spine", (0.0, 11.6, 0.0))
joint("Spine2", "Spine1", (0.0, 13.3, 0.0))
joint("Neck", "Spine2", (0.0, 15.0, 0.4))
joint("Head", "Neck", (0.0, 10.3, 3.1))
joint("HeadTop_End", "Head", (0.0, 18.5, 5.6), (0.0, 2.0, 0.0))

# (finger, offset of joint 1 from the hand, the three phalanx lengths) for the left hand; the
# right hand mirrors X.
fingers = [
    ("Thumb", (3.0, -1.4, 2.6), (3.0, 2.5, 2.2)),
    ("Index", (9.5, 0.3, 2.4), (3.8, 2.8, 2.3)),
    ("Middle", (9.7, 0.2, 0.4), (4.1, 3.0, 2.5)),
    ("Ring", (9.1, 0.0, -1.6), (3.7, 2.8, 2.2)),
    ("Pinky", (8.3, -0.3, -3.4), (2.9, 2.1, 1.9)),
]

for side, sx in (("Left", 1.0), ("Right", -1.0)):
    joint(side + "Shoulder", "Spine2", (6.1 * sx, 9.2, 0.8))
    joint(side + "Arm", side + "Shoulder", (12.9 * sx, 0.0, 0.0))
    joint(side + "ForeArm", side + "Arm", (27.4 * sx, 0.0, 0.0))
    joint(side + "Hand", side + "ForeArm", (27.7 * sx, 0.0, 0.0))
    for f, first, lengths in fingers:
        base = side + "Hand" + f
        joint(base + "1", side + "Hand", (first[0] * sx, first[1], first[2]))
        # The thumb points forward and out, the fingers along the arm.
        d = (0.6 * sx, -0.1, 0.8) if f == "Thumb" else (sx, 0.0, 0.0)
        n = math.sqrt(sum(c * c for c in d))
        d = tuple(c / n for c in d)
        for k, length in enumerate(lengths):
            end = tuple(round(c * 1.5, 3) for c in d) if k == 2 else None
            joint(base + str(k + 2), base + str(k + 1), tuple(round(c * length, 3) for c in d), end)

for side, sx in (("Left", 1.0), ("Right", -1.0)):
    joint(side + "UpLeg", "Hips", (9.1 * sx, -6.6, -0.6))
    joint(side + "Leg", side + "UpLeg", (0.0, -42.3, -0.3))
    joint(side + "Foot", side + "Leg", (0.0, -40.9, -2.5))
    joint(side + "ToeBase", side + "Foot", (0.0, -8.0, 10.6))
    joint(side + "Toe_End", side + "ToeBase", (0.0, 0.0, 8.2), (0.0, 0.0, 2.0))

names = [j[0] for j in joints]
assert len(set(names)) == len(names)


def children(name):
    return [j for j in joints if j[1] == name]


def num(x):
    s = "%.4f" % x
    return "0.0000" if s == "-0.0000" else s


out = ["HIERARCHY"]


def write(j, depth):
    name, parent, off, end = j
    pad = "\t" * depth
    out.append(pad + ("ROOT " if parent is None else "JOINT ") + name)
    out.append(pad + "{")
    out.append(pad + "\tOFFSET " + " ".join(num(c) for c in off))
    if parent is None:
        out.append(pad + "\tCHANNELS 6 Xposition Yposition Zposition " + ROT)
    else:
        out.append(pad + "\tCHANNELS 3 " + ROT)
    for c in children(name):
        write(c, depth + 1)
    if end is not None:
        out.append(pad + "\tEnd Site")
        out.append(pad + "\t{")
        out.append(pad + "\t\tOFFSET " + " ".join(num(c) for c in end))
        out.append(pad + "\t}")
    out.append(pad + "}")


write(joints[0], 0)
# The file's joint order (depth-first, as written) for the motion rows.
order = []


def visit(name):
    order.append(name)
    for c in children(name):
        visit(c[0])


visit("Hips")

FRAMES = 10
out.append("MOTION")
out.append("Frames: %d" % FRAMES)
out.append("Frame Time: 0.0333333")
for f in range(FRAMES):
    t = f / (FRAMES - 1)
    s = math.sin(2 * math.pi * t)
    row = []
    for name in order:
        z = x = y = 0.0
        if name == "Hips":
            row += [0.0, 100.0 - 0.5 * (1 - math.cos(2 * math.pi * t)), 0.0]
            y = 3.0 * s
        elif name.endswith("UpLeg"):
            x = -6.0 * s if name.startswith("Left") else 6.0 * s
        elif name.endswith("Leg"):
            x = 4.0 * (1 - math.cos(2 * math.pi * t))
        elif name.endswith("Arm") and "Fore" not in name:
            z = (-60.0 if name.startswith("Left") else 60.0) + 4.0 * s
        elif name.endswith("ForeArm"):
            y = 10.0 * s
        elif name.startswith("Spine"):
            x = 1.5 * s
        elif name in ("Neck", "Head"):
            y = 2.0 * s
        elif "Hand" in name and name[-1].isdigit():
            z = (12.0 if name.startswith("Left") else -12.0) * (1 - math.cos(2 * math.pi * t))
        row += [z, x, y]
    out.append(" ".join(num(v) for v in row))

print("\n".join(out))
