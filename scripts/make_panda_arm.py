#!/usr/bin/env python3
"""Writes the shipped `panda` arm: arm/models/panda/panda.urdf and its meshes.

The kinematics are the Franka Emika Panda's published modified Denavit-Hartenberg parameters
(Craig's convention), joint ranges and joint rate limits, as given in Franka's robot and
interface specifications. The geometry is not Franka's: each link is made here of a few capsules
and cylinders that follow the arm's published outline (link radii of 4-8 cm around the joint
axes), written as binary STL meshes, one closed convex mesh per collision element (coarse, for
the convex hull the contact world uses) and one finer mesh per link for drawing.

Run from the repository root; the output is deterministic, and a test regenerates it and
compares it byte for byte with the shipped files:

    python3 scripts/make_panda_arm.py [OUTPUT_FOLDER]      # default arm/models/panda
"""

import math
import os
import struct
import sys

# Modified DH, one row per joint i = 1..7 and the flange: a_{i-1} (m), d_i (m), alpha_{i-1} (rad).
# The transform from frame i-1 to frame i is RotX(alpha) TransX(a) TransZ(d) RotZ(q_i).
DH = [
    (0.0, 0.333, 0.0),
    (0.0, 0.0, -math.pi / 2),
    (0.0, 0.316, math.pi / 2),
    (0.0825, 0.0, math.pi / 2),
    (-0.0825, 0.384, -math.pi / 2),
    (0.0, 0.0, math.pi / 2),
    (0.088, 0.0, math.pi / 2),
]
FLANGE_D_M = 0.107  # flange: a 0, d 0.107, alpha 0, fixed
# Joint ranges (rad) and rate limits (rad/s), joints 1..7.
Q_MIN = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
Q_MAX = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
DQ_MAX = [2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100]
EFFORT_NM = [87, 87, 87, 87, 12, 12, 12]

# Geometry at the zero pose, in the base frame: per link, a list of (kind, end a, end b, radius).
# "capsule" has hemispherical ends; "cylinder" flat ones. At q = 0 the shoulder (joints 1, 2) is at
# z 0.333, joint 3 at 0.649, the elbow (joint 4) 0.0825 out along x, the wrist (joints 5, 6) at
# 1.033, joint 7 0.088 out along x, and the flange 0.107 below it, facing down.
GEOMETRY = {
    "panda_link0": [("cylinder", (0, 0, 0.0), (0, 0, 0.15), 0.075)],
    "panda_link1": [("cylinder", (0, 0, 0.15), (0, 0, 0.28), 0.06),
                    ("capsule", (0, -0.05, 0.333), (0, 0.05, 0.333), 0.06)],
    "panda_link2": [("capsule", (0, 0, 0.333), (0, 0, 0.47), 0.06)],
    "panda_link3": [("cylinder", (0, 0, 0.49), (0, 0, 0.62), 0.06),
                    ("capsule", (0.0825, -0.045, 0.649), (0.0825, 0.045, 0.649), 0.055)],
    "panda_link4": [("capsule", (0.0825, 0, 0.649), (0.03, 0, 0.75), 0.055)],
    "panda_link5": [("cylinder", (0, 0, 0.78), (0, 0, 0.97), 0.045),
                    ("capsule", (0, -0.04, 1.033), (0, 0.04, 1.033), 0.045)],
    "panda_link6": [("capsule", (0.0, 0, 1.033), (0.088, 0, 1.033), 0.04)],
    "panda_link7": [("cylinder", (0.088, 0, 1.03), (0.088, 0, 0.926), 0.035)],
}

COLLISION_SIDES, COLLISION_RINGS = 12, 2  # a coarse hull: tens of vertices per element
VISUAL_SIDES, VISUAL_RINGS = 32, 6


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]]


def trans(x, y, z):
    return [[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]


def link_frames_at_zero():
    """Base-frame transforms of panda_link0..7 at q = 0."""
    frames = [trans(0, 0, 0)]
    for a, d, alpha in DH:
        frames.append(matmul(frames[-1], matmul(rot_x(alpha), matmul(trans(a, 0, 0), trans(0, 0, d)))))
    return frames


def to_frame(frame, p):
    """p (base frame) in the coordinates of `frame` (a rigid transform)."""
    d = [p[i] - frame[i][3] for i in range(3)]
    return tuple(sum(frame[k][i] * d[k] for k in range(3)) for i in range(3))


def basis(axis):
    """Two unit vectors perpendicular to the unit vector `axis` and to each other."""
    helper = (1.0, 0.0, 0.0) if abs(axis[0]) < 0.9 else (0.0, 1.0, 0.0)
    u = cross(axis, helper)
    n = math.sqrt(dot(u, u))
    u = tuple(c / n for c in u)
    return u, cross(axis, u)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def solid(kind, a, b, r, sides, rings):
    """Triangles of a closed convex capsule or cylinder from a to b, outward-facing."""
    axis = tuple(b[i] - a[i] for i in range(3))
    length = math.sqrt(dot(axis, axis))
    axis = tuple(c / length for c in axis)
    u, v = basis(axis)

    def point(s, radial, angle):
        return tuple(a[i] + axis[i] * s + radial * (math.cos(angle) * u[i] + math.sin(angle) * v[i])
                     for i in range(3))

    # Rings of (s along the axis, radius) from end a to end b; poles as single points.
    profile = []
    if kind == "capsule":
        profile.append(("pole", -r))
        for k in range(1, rings + 1):
            phi = math.pi / 2 * (1 - k / (rings + 1))
            profile.append((-r * math.sin(phi), r * math.cos(phi)))
        profile.append((0.0, r))
        profile.append((length, r))
        for k in range(1, rings + 1):
            phi = math.pi / 2 * k / (rings + 1)
            profile.append((length + r * math.sin(phi), r * math.cos(phi)))
        profile.append(("pole", length + r))
    else:
        profile = [("pole", 0.0), (0.0, r), (length, r), ("pole", length)]

    angles = [2 * math.pi * j / sides for j in range(sides)]
    tris = []
    for (s0, r0), (s1, r1) in zip(profile, profile[1:]):
        for j in range(sides):
            a0, a1 = angles[j], angles[(j + 1) % sides]
            if s0 == "pole":
                p = point(r0, 0.0, 0.0)
                tris.append((p, point(s1, r1, a1), point(s1, r1, a0)))
            elif s1 == "pole":
                p = point(r1, 0.0, 0.0)
                tris.append((point(s0, r0, a0), point(s0, r0, a1), p))
            else:
                q00, q01 = point(s0, r0, a0), point(s0, r0, a1)
                q10, q11 = point(s1, r1, a0), point(s1, r1, a1)
                tris.append((q00, q01, q11))
                tris.append((q00, q11, q10))
    return tris


def write_stl(path, tris):
    with open(path, "wb") as f:
        f.write(b"zerog panda link mesh (scripts/make_panda_arm.py)".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for p0, p1, p2 in tris:
            e1 = [p1[i] - p0[i] for i in range(3)]
            e2 = [p2[i] - p0[i] for i in range(3)]
            n = cross(e1, e2)
            norm = math.sqrt(dot(n, n)) or 1.0
            f.write(struct.pack("<3f", *(c / norm for c in n)))
            for p in (p0, p1, p2):
                f.write(struct.pack("<3f", *p))
            f.write(struct.pack("<H", 0))


def fmt(x):
    x = 0.0 if abs(x) < 1e-12 else x
    return repr(float(x))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("arm", "models", "panda")
    os.makedirs(os.path.join(out, "meshes"), exist_ok=True)
    frames = link_frames_at_zero()
    links, joints = [], []
    for i, (name, parts) in enumerate(GEOMETRY.items()):
        local = [(kind, to_frame(frames[i], a), to_frame(frames[i], b), r) for kind, a, b, r in parts]
        collisions, visual = [], []
        for k, (kind, a, b, r) in enumerate(local):
            file = f"{name}_collision{k}.stl"
            write_stl(os.path.join(out, "meshes", file), solid(kind, a, b, r, COLLISION_SIDES, COLLISION_RINGS))
            collisions.append(f'    <collision><geometry><mesh filename="meshes/{file}"/></geometry></collision>')
            visual += solid(kind, a, b, r, VISUAL_SIDES, VISUAL_RINGS)
        write_stl(os.path.join(out, "meshes", f"{name}_visual.stl"), visual)
        links.append("\n".join([f'  <link name="{name}">',
                                f'    <visual><geometry><mesh filename="meshes/{name}_visual.stl"/></geometry></visual>',
                                *collisions, "  </link>"]))
    links.append('  <link name="panda_link8"/>\n  <link name="tool0"/>')
    for i, (a, d, alpha) in enumerate(DH):
        # URDF origin = Trans(xyz) RotXYZ(rpy): RotX(alpha) TransX(a) TransZ(d) is
        # Trans(a, -d sin(alpha), d cos(alpha)) RotX(alpha).
        xyz = " ".join(fmt(c) for c in (a, -d * math.sin(alpha), d * math.cos(alpha)))
        joints.append("\n".join([
            f'  <joint name="panda_joint{i + 1}" type="revolute">',
            f'    <parent link="panda_link{i}"/><child link="panda_link{i + 1}"/>',
            f'    <origin xyz="{xyz}" rpy="{fmt(alpha)} 0 0"/><axis xyz="0 0 1"/>',
            f'    <limit lower="{fmt(Q_MIN[i])}" upper="{fmt(Q_MAX[i])}" velocity="{fmt(DQ_MAX[i])}" effort="{EFFORT_NM[i]}"/>',
            "  </joint>"]))
    joints.append("\n".join([
        '  <joint name="panda_flange" type="fixed">',
        '    <parent link="panda_link7"/><child link="panda_link8"/>',
        f'    <origin xyz="0 0 {fmt(FLANGE_D_M)}" rpy="0 0 0"/>',
        "  </joint>",
        # The tool frame on the flange face: z the approach, y the closing direction of the
        # gripper. Turned -45 degrees about z, as the Panda's own hand is mounted.
        '  <joint name="tool_mount" type="fixed">',
        '    <parent link="panda_link8"/><child link="tool0"/>',
        f'    <origin xyz="0 0 0" rpy="0 0 {fmt(-math.pi / 4)}"/>',
        "  </joint>"]))
    header = """<?xml version="1.0"?>
<!--
  panda: a 7-DOF collaborative lab arm with the kinematics of the Franka Emika Panda: its published
  modified Denavit-Hartenberg parameters, joint ranges and joint rate limits. The link geometry is
  zerog's own, a few capsules and cylinders per link following the arm's outline, written as STL
  meshes by scripts/make_panda_arm.py (which also writes this file: edit the script, not this).
  Each collision element is one closed convex mesh, which zerog turns into a convex hull; each
  link draws with a finer visual mesh. Masses are left out: the arm is kinematic in zerog.
  The tool frame tool0 sits on the flange face, z along the approach, y the gripper's closing
  direction, turned -45 degrees about the flange axis as the Panda's hand is.
-->
<robot name="panda">
"""
    with open(os.path.join(out, "panda.urdf"), "w", newline="\n") as f:
        f.write(header + "\n".join(links) + "\n" + "\n".join(joints) + "\n</robot>\n")


if __name__ == "__main__":
    main()
