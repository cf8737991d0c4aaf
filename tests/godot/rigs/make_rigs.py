#!/usr/bin/env python3
"""Writes the test rigs and test poses that the retarget tests load (committed results):

  tests/godot/project/rigs/<rig>.glb    real glTF 2.0 binaries, imported by Godot (test_imported_rigs.gd)
  tests/godot/project/rigs/<rig>.rig    the same rig as plain text, read by the core tests
                                        (tests/retarget/test_rig_frames.cpp): one source for both
  tests/godot/project/rigs/poses.bvh    the test poses on the Axis Studio skeleton, one row each

Every rig is the same character (the Axis Studio template scaled 1.1, so it is taller than the
performer) built in a different skeleton space:

  blender_mixamo   an "Armature" node rotated -90 degrees about X and scaled 0.01 above the skeleton:
                   skeleton space Z up, facing -Y, centimetres; mixamorig:* names with Spine,
                   Spine1, Spine2 and four-bone fingers; bones' +Y along the bone (Blender's rule)
  facing_neg_z     Y up, facing -Z, metres; SkeletonProfileHumanoid names
  rolls_ue         Y up, facing -X, metres; UE names; bones' +X along the bone, random rolls
  extras_scaled    an "Armature" node scaled 100 (one skeleton unit is 100 m, the bones are tiny),
                   facing +Z; profile names plus a Root bone, twist bones, a tail, eyes and a jaw;
                   random bone rests
  blender_bonemap  the blender_mixamo file imported through Godot's own retarget path (BoneMap with
                   SkeletonProfileHumanoid, rest fixer): its .glb.import is written here too
  abdomen_scaled   an "Armature" node scaled 100; spine Abdomen / Torso / Chest, fingers numbered 2-4
                   plus _end leaves (Index2.L ... Index4.L_end), Blender .L / .R sides
  vrm0_custom      VRM 0.x (faces -Z) with names no matcher reads (tummy, f2a.l, Finger.001.l) and its
                   humanoid table in extensions.VRM.humanoid.humanBones
  vrm1_helpers     VRM 1.0 (J_Bip_* names, random rests) with twist, aim and copy helper bones and its
                   table in extensions.VRMC_vrm.humanoid.humanBones
  ue_rooted        UE names under an extra "root" bone rotated 90 degrees about X
  a_pose           an A-pose rest (upper arms 56 degrees below horizontal), and a_pose_twin, the same
                   rig with a T-pose rest (same names)
  arms_down_mixamo blender_mixamo with the arms hanging 79 degrees in the rest (its twin: blender_mixamo)

Plain Python 3 (no packages): glTF is written as JSON + a binary chunk with struct.
The Axis template and the real frame come from ../shared/data (or $AXIS_SHARED_DATA):
  python3 tests/godot/rigs/make_rigs.py
"""

import base64
import json
import math
import os
import random
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
OUT = os.path.join(REPO, "tests", "godot", "project", "rigs")
SIZE = 1.1  # the rig's size relative to the performer template

# ---------------------------------------------------------------------------------------------
# Quaternions (x, y, z, w) and vectors as tuples.


def qmul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def qconj(q):
    return (-q[0], -q[1], -q[2], q[3])


def qaxis(axis, degrees):
    n = math.sqrt(sum(c * c for c in axis))
    s = math.sin(math.radians(degrees) / 2)
    return (axis[0] / n * s, axis[1] / n * s, axis[2] / n * s, math.cos(math.radians(degrees) / 2))


def qrot(q, v):
    r = qmul(qmul(q, (v[0], v[1], v[2], 0.0)), qconj(q))
    return (r[0], r[1], r[2])


def qnorm(q):
    n = math.sqrt(sum(c * c for c in q))
    return tuple(c / n for c in q)


def qarc(a, b):
    """Shortest rotation taking unit a to unit b."""
    d = sum(x * y for x, y in zip(a, b))
    c = cross(a, b)
    if d < -0.999999:
        perp = cross(a, (1, 0, 0)) if abs(a[0]) < 0.9 else cross(a, (0, 1, 0))
        return qaxis(perp, 180)
    return qnorm((c[0], c[1], c[2], 1 + d))


def qmat(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def euler_yxz(q):
    """Degrees (y, x, z) with R = Ry * Rx * Rz, the Axis BVH order."""
    m = qmat(q)
    b = math.asin(max(-1.0, min(1.0, -m[1][2])))
    a = math.atan2(m[0][2], m[2][2])
    c = math.atan2(m[1][0], m[1][1])
    return (math.degrees(a), math.degrees(b), math.degrees(c))


def from_yxz(y, x, z):
    return qmul(qmul(qaxis((0, 1, 0), y), qaxis((1, 0, 0), x)), qaxis((0, 0, 1), z))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def scale(a, s):
    return tuple(x * s for x in a)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalize(a):
    n = math.sqrt(sum(x * x for x in a))
    return tuple(x / n for x in a)


# ---------------------------------------------------------------------------------------------
# The Axis template and the real frame (shared data).


def shared_dir():
    for cand in (os.environ.get("AXIS_SHARED_DATA", ""), os.path.join(REPO, "..", "shared", "data"),
                 "/work/shared/data"):
        if cand and os.path.exists(os.path.join(cand, "axis_hierarchy_PNS.bvh")):
            return cand
    sys.exit("make_rigs.py: ../shared/data/axis_hierarchy_PNS.bvh not found (set AXIS_SHARED_DATA)")


def read_bvh(path):
    """(joints [(name, parent, offset_cm, channels)], rows [[floats]])."""
    joints, stack, rows = [], [], []
    lines = open(path).read().splitlines()
    i = 0
    while i < len(lines):
        t = lines[i].split()
        i += 1
        if not t:
            continue
        if t[0] in ("ROOT", "JOINT"):
            joints.append([t[1], stack[-1] if stack else -1, None, []])
            stack.append(len(joints) - 1)
        elif t[0] == "End":
            stack.append(None)
        elif t[0] == "OFFSET" and stack[-1] is not None:
            joints[stack[-1]][2] = tuple(float(v) for v in t[1:4])
        elif t[0] == "CHANNELS":
            joints[stack[-1]][3] = t[2:]
        elif t[0] == "}":
            stack.pop()
        elif t[0] == "MOTION":
            i += 2
            rows = [[float(v) for v in l.split()] for l in lines[i:] if l.strip()]
            break
    return joints, rows


DATA = shared_dir()
TEMPLATE, _ = read_bvh(os.path.join(DATA, "axis_hierarchy_PNS.bvh"))
AXIS_NAMES = [j[0] for j in TEMPLATE]
AXIS_POS = {}  # template joint positions, metres, character frame (X left, Y up, Z forward)
for name, parent, offset, _ in TEMPLATE:
    base = AXIS_POS[TEMPLATE[parent][0]] if parent >= 0 else (0.0, 0.0, 0.0)
    AXIS_POS[name] = add(base, scale(offset, 0.01))

# ---------------------------------------------------------------------------------------------
# The character: (mixamo key, parent key, position in metres in the character frame).


def character(arm_down=0.0):
    """arm_down: degrees the upper arms hang below horizontal (an A-pose rest), turned about the
    character's forward at the upper arm's joint; everything below the upper arm turns with it."""
    bones = []

    def bone(key, parent, pos):
        bones.append((key, parent, scale(pos, SIZE)))

    def at(name):
        pos = AXIS_POS[name]
        for side, sign in (("Left", -1), ("Right", 1)):
            below_arm = name.startswith(side) and not name.startswith(side + "Shoulder") and \
                not name.startswith(side + "Up") and not name.startswith(side + "Leg") and \
                not name.startswith(side + "Foot") and not name.startswith(side + "Toe") and name != side + "Arm"
            if arm_down and below_arm:
                pivot = AXIS_POS[side + "Arm"]
                pos = add(pivot, qrot(qaxis((0, 0, 1), sign * arm_down), sub(pos, pivot)))
        return pos

    bone("Hips", None, at("Hips"))
    bone("Spine", "Hips", at("Spine"))
    bone("Spine1", "Spine", at("Spine1"))
    bone("Spine2", "Spine1", at("Spine2"))
    bone("Neck", "Spine2", at("Neck"))
    bone("Head", "Neck", at("Head"))
    bone("HeadTop_End", "Head", add(at("Head"), (0, 0.17, 0.02)))
    for side in ("Left", "Right"):
        bone(side + "Shoulder", "Spine2", at(side + "Shoulder"))
        bone(side + "Arm", side + "Shoulder", at(side + "Arm"))
        bone(side + "ForeArm", side + "Arm", at(side + "ForeArm"))
        bone(side + "Hand", side + "ForeArm", at(side + "Hand"))
        for finger in ("Thumb", "Index", "Middle", "Ring", "Pinky"):
            parent = side + "Hand"
            for k in (1, 2, 3):
                name = side + "Hand" + finger + str(k)
                bone(name, parent, at(name))
                parent = name
            last, before = at(side + "Hand" + finger + "3"), at(side + "Hand" + finger + "2")
            bone(side + "Hand" + finger + "4", parent, add(last, scale(sub(last, before), 0.8)))
        bone(side + "UpLeg", "Hips", at(side + "UpLeg"))
        bone(side + "Leg", side + "UpLeg", at(side + "Leg"))
        bone(side + "Foot", side + "Leg", at(side + "Foot"))
        bone(side + "ToeBase", side + "Foot", add(at(side + "Foot"), (0, -0.06, 0.12)))
        bone(side + "Toe_End", side + "ToeBase", add(at(side + "Foot"), (0, -0.07, 0.2)))
    return bones


PROFILE = {"Spine1": "Chest", "Spine2": "UpperChest", "Arm": "UpperArm", "ForeArm": "LowerArm",
           "UpLeg": "UpperLeg", "Leg": "LowerLeg", "ToeBase": "Toes"}
PROFILE_FINGER = {"Thumb": ("Metacarpal", "Proximal", "Distal"),
                  "Index": ("Proximal", "Intermediate", "Distal")}


def profile_name(key):
    """SkeletonProfileHumanoid name, or None for bones the profile does not have (end bones)."""
    if key.endswith("_End") or key.endswith("4"):
        return None
    for side in ("Left", "Right"):
        if key.startswith(side + "Hand") and len(key) > len(side) + 4:
            rest = key[len(side) + 4:]
            finger, k = rest[:-1], int(rest[-1])
            parts = PROFILE_FINGER.get(finger, PROFILE_FINGER["Index"])
            return side + ("Little" if finger == "Pinky" else finger) + parts[k - 1]
        if key.startswith(side):
            part = key[len(side):]
            return side + PROFILE.get(part, part)
    return PROFILE.get(key, key)


UE = {"Hips": "pelvis", "Spine": "spine_01", "Spine1": "spine_02", "Spine2": "spine_03", "Neck": "neck_01",
      "Head": "head", "Shoulder": "clavicle", "Arm": "upperarm", "ForeArm": "lowerarm", "Hand": "hand",
      "UpLeg": "thigh", "Leg": "calf", "Foot": "foot", "ToeBase": "ball"}


def ue_name(key):
    if key.endswith("_End") or key.endswith("4"):
        return None
    for side, s in (("Left", "l"), ("Right", "r")):
        if key.startswith(side + "Hand") and len(key) > len(side) + 4:
            rest = key[len(side) + 4:]
            return "%s_%02d_%s" % (rest[:-1].lower(), int(rest[-1]), s)
        if key.startswith(side):
            return UE[key[len(side):]] + "_" + s
    return UE[key]


# ---------------------------------------------------------------------------------------------
# Rigs: skeleton space, bone names and bone axes.


class Rig:
    def __init__(self, name, frame, units_per_metre, armature_rotation, armature_scale, namer, axis_rule,
                 seed=0, extras=False, arm_down=0.0, helpers=None, root=None, humanoid=None):
        """arm_down: an A-pose rest (character(arm_down)); helpers(keys, parents, positions, units) adds
        bones; root: the rotation of an extra root bone above the hips (UE style); humanoid: "VRM0" or
        "VRM1" writes the VRM humanoid table (humanBones) into the glTF's extensions."""
        self.name = name
        self.frame = frame  # character frame -> skeleton space (the truth the tests check against)
        self.armature_rotation = armature_rotation
        self.armature_scale = armature_scale
        self.humanoid = humanoid
        self.arm_down = arm_down
        rng = random.Random(seed)
        keys, parents, positions = [], [], []
        index = {}
        self.roles = {}  # bone name -> VRM humanoid role
        for key, parent, pos in character(arm_down):
            name_ = namer(key)
            if name_ is None:
                continue
            index[key] = len(keys)
            keys.append(name_)
            parents.append(index[parent] if parent else -1)
            positions.append(scale(qrot(frame, pos), units_per_metre))
            role = vrm_role(key, humanoid)
            if humanoid and role:
                self.roles[name_] = role
        if extras:
            self._add_extras(keys, parents, positions, units_per_metre)
        if helpers:
            helpers(keys, parents, positions, units_per_metre)
        if root is not None:
            keys.append("root")
            parents.append(-1)
            positions.append((0.0, 0.0, 0.0))
            parents[keys.index(namer("Hips"))] = len(keys) - 1
        self.root_rotation = root
        children = [[] for _ in keys]
        for i, p in enumerate(parents):
            if p >= 0:
                children[p].append(i)
        globals_ = []
        for i in range(len(keys)):
            # The direction of the bone: to its first child, else its parent's.
            if children[i]:
                d = sub(positions[children[i][0]], positions[i])
            elif parents[i] >= 0:
                d = sub(positions[i], positions[parents[i]])
            else:
                d = qrot(frame, (0, 1, 0))
            d = normalize(d)
            if axis_rule == "y_along":  # Blender: +Y along the bone, roll 0 from the skeleton's axes
                q = qarc((0, 1, 0), d)
            elif axis_rule == "x_along":  # UE: +X along the bone, a random roll about it
                q = qmul(qaxis(d, rng.uniform(-180, 180)), qarc((1, 0, 0), d))
            elif axis_rule == "random":
                q = qnorm(tuple(rng.gauss(0, 1) for _ in range(4)))
            else:  # "frame": the bones' axes are the character's
                q = frame
            if root is not None and keys[i] == "root":
                q = root
            globals_.append(qnorm(q))
        self.bones = []
        for i in range(len(keys)):
            p = parents[i]
            if p < 0:
                rot, pos = globals_[i], positions[i]
            else:
                inv = qconj(globals_[p])
                rot = qnorm(qmul(inv, globals_[i]))
                pos = qrot(inv, sub(positions[i], positions[p]))
            self.bones.append((keys[i], p, rot, pos))

    @staticmethod
    def _add_extras(keys, parents, positions, units):
        def insert_between(name, child):
            insert_bone_between(keys, parents, positions, name, child)

        def leaf(name, parent, offset):
            add_leaf_bone(keys, parents, positions, name, parent, parent, scale(offset, units))

        insert_between("LeftUpperArmTwist", "LeftLowerArm")
        insert_between("RightLowerArmTwist", "RightHand")
        leaf("RightUpperArmTwist", "RightUpperArm", (-0.12, 0, 0))
        leaf("Tail", "Hips", (0, -0.05, -0.12))
        leaf("Tail1", "Tail", (0, -0.10, -0.15))
        leaf("LeftEye", "Head", (0.03, 0.06, 0.08))
        leaf("RightEye", "Head", (-0.03, 0.06, 0.08))
        leaf("Jaw", "Head", (0, -0.02, 0.05))
        # A root bone at the floor above Hips.
        keys.append("Root")
        parents.append(-1)
        positions.append((0.0, 0.0, 0.0))
        parents[keys.index("Hips")] = len(keys) - 1
        # Root comes last: a parent after its children (glTF and Skeleton3D allow it).


def vrm_role(key, version):
    """The VRM humanoid role of a character bone (VRM 0.x and 1.0 differ in the thumb), or None."""
    if not version:
        return None
    centre = {"Hips": "hips", "Spine": "spine", "Spine1": "chest", "Spine2": "upperChest", "Neck": "neck",
              "Head": "head"}
    if key in centre:
        return centre[key]
    limbs = {"Shoulder": "Shoulder", "Arm": "UpperArm", "ForeArm": "LowerArm", "Hand": "Hand", "UpLeg": "UpperLeg",
             "Leg": "LowerLeg", "Foot": "Foot", "ToeBase": "Toes"}
    for side in ("Left", "Right"):
        if not key.startswith(side):
            continue
        part = key[len(side):]
        if part in limbs:
            return side.lower() + limbs[part]
        if part.startswith("Hand") and part[-1].isdigit() and int(part[-1]) <= 3:
            finger, k = part[4:-1], int(part[-1])
            finger = "Little" if finger == "Pinky" else finger
            if finger == "Thumb":
                segs = ("Proximal", "Intermediate", "Distal") if version == "VRM0" else ("Metacarpal", "Proximal", "Distal")
            else:
                segs = ("Proximal", "Intermediate", "Distal")
            return side.lower() + finger + segs[k - 1]
    return None


def quaternius_name(key):
    """Abdomen / Torso / Chest, fingers numbered 2-4 with _end leaves, Blender .L / .R sides."""
    centre = {"Hips": "Hips", "Spine": "Abdomen", "Spine1": "Torso", "Spine2": "Chest", "Neck": "Neck", "Head": "Head",
              "HeadTop_End": "Head_end"}
    if key in centre:
        return centre[key]
    parts = {"Shoulder": "Shoulder", "Arm": "UpperArm", "ForeArm": "LowerArm", "Hand": "Wrist", "UpLeg": "UpperLeg",
             "Leg": "LowerLeg", "Foot": "Foot", "ToeBase": "Toes", "Toe_End": "Toes_end"}
    for side, s in (("Left", "L"), ("Right", "R")):
        if not key.startswith(side):
            continue
        part = key[len(side):]
        if part in parts:
            name = parts[part]
            return name.replace("_end", "") + "." + s + "_end" if name.endswith("_end") else name + "." + s
        finger, k = part[4:-1], int(part[-1])
        if k == 4:
            return "%s4.%s_end" % (finger, s)
        return "%s%d.%s" % (finger, k + 1, s)
    return None


VRM0_CUSTOM = {"Hips": "hip", "Spine": "tummy", "Spine1": "ribs", "Spine2": "breast", "Neck": "nape", "Head": "skull",
               "Shoulder": "collar", "Arm": "ua", "ForeArm": "la", "Hand": "paw", "UpLeg": "haunch", "Leg": "shank",
               "Foot": "hoof", "ToeBase": "toe"}


def vrm0_name(key):
    """Non-standard names a name matcher cannot read (tummy, f2a.l, Finger.001.l)."""
    if key in VRM0_CUSTOM:
        return VRM0_CUSTOM[key]
    for side, s in (("Left", "l"), ("Right", "r")):
        if not key.startswith(side):
            continue
        part = key[len(side):]
        if part in VRM0_CUSTOM:
            return VRM0_CUSTOM[part] + "." + s
        if part.startswith("Hand") and part[-1].isdigit():
            finger, k = part[4:-1], int(part[-1])
            if k == 4:
                return None
            if finger in ("Thumb", "Index"):
                return "f%d%s.%s" % (1 if finger == "Thumb" else 2, "abc"[k - 1], s)
            n = {"Middle": 0, "Ring": 3, "Pinky": 6}[finger] + k
            return "Finger.%03d.%s" % (n, s)
    return None


VRM1_PARTS = {"Hips": "C_Hips", "Spine": "C_Spine", "Spine1": "C_Chest", "Spine2": "C_UpperChest", "Neck": "C_Neck",
              "Head": "C_Head"}


def vrm1_name(key):
    """VRoid-style J_Bip_* names."""
    if key in VRM1_PARTS:
        return "J_Bip_" + VRM1_PARTS[key]
    parts = {"Shoulder": "Shoulder", "Arm": "UpperArm", "ForeArm": "LowerArm", "Hand": "Hand", "UpLeg": "UpperLeg",
             "Leg": "LowerLeg", "Foot": "Foot", "ToeBase": "ToeBase"}
    for side, s in (("Left", "L"), ("Right", "R")):
        if not key.startswith(side):
            continue
        part = key[len(side):]
        if part in parts:
            return "J_Bip_%s_%s" % (s, parts[part])
        if part.startswith("Hand") and part[-1].isdigit():
            finger, k = part[4:-1], int(part[-1])
            if k == 4:
                return None
            return "J_Bip_%s_%s%d" % (s, "Little" if finger == "Pinky" else finger, k)
    return None


def insert_bone_between(keys, parents, positions, name, child):
    """A twist bone halfway along child's parent bone, in the chain above child."""
    c = keys.index(child)
    p = parents[c]
    keys.append(name)
    parents.append(p)
    positions.append(scale(add(positions[p], positions[c]), 0.5))
    parents[c] = len(keys) - 1


def add_leaf_bone(keys, parents, positions, name, parent, at_bone, offset):
    """A childless bone under parent, at at_bone's joint moved by offset (skeleton units)."""
    keys.append(name)
    parents.append(keys.index(parent))
    positions.append(add(positions[keys.index(at_bone)], offset))


def vrm1_helpers(keys, parents, positions, units):
    """VRM 1.0 avatars' helper bones: twist bones inside the arm chains, aim and copy bones beside."""
    def insert_between(name, child):
        insert_bone_between(keys, parents, positions, name, child)

    def leaf(name, parent, at_bone, offset=(0, 0, 0)):
        add_leaf_bone(keys, parents, positions, name, parent, at_bone, scale(offset, units))

    for s in ("L", "R"):
        insert_between("J_Sec_%s_UpperArmTwist" % s, "J_Bip_%s_LowerArm" % s)
        insert_between("J_Sec_%s_LowerArmTwist" % s, "J_Bip_%s_Hand" % s)
        leaf("J_Aim_%s_Elbow" % s, "J_Bip_%s_UpperArm" % s, "J_Bip_%s_LowerArm" % s, (0, 0, -0.05))
        leaf("J_Copy_%s_Hand" % s, "J_Sec_%s_LowerArmTwist" % s, "J_Bip_%s_Hand" % s)
        leaf("J_Sec_%s_Bust1" % s, "J_Bip_C_UpperChest", "J_Bip_C_UpperChest", (0.08 if s == "L" else -0.08, 0, 0.1))
    leaf("J_Adj_C_Face", "J_Bip_C_Head", "J_Bip_C_Head", (0, 0.08, 0.06))


RIGS = [
    Rig("blender_mixamo", qaxis((1, 0, 0), 90), 100.0, qaxis((1, 0, 0), -90), 0.01,
        lambda k: "mixamorig:" + k, "y_along"),
    Rig("facing_neg_z", qaxis((0, 1, 0), 180), 1.0, (0, 0, 0, 1), 1.0, profile_name, "frame"),
    Rig("rolls_ue", qaxis((0, 1, 0), -90), 1.0, (0, 0, 0, 1), 1.0, ue_name, "x_along", seed=9),
    Rig("extras_scaled", (0, 0, 0, 1), 0.01, (0, 0, 0, 1), 100.0, profile_name, "random", seed=4,
        extras=True),
    # Issue 21's shapes.
    Rig("abdomen_scaled", (0, 0, 0, 1), 0.01, (0, 0, 0, 1), 100.0, quaternius_name, "y_along"),
    Rig("vrm0_custom", qaxis((0, 1, 0), 180), 1.0, (0, 0, 0, 1), 1.0, vrm0_name, "y_along", humanoid="VRM0"),
    Rig("vrm1_helpers", (0, 0, 0, 1), 1.0, (0, 0, 0, 1), 1.0, vrm1_name, "random", seed=5, helpers=vrm1_helpers,
        humanoid="VRM1"),
    Rig("ue_rooted", (0, 0, 0, 1), 1.0, (0, 0, 0, 1), 1.0, ue_name, "x_along", seed=11, root=qaxis((1, 0, 0), 90)),
    Rig("a_pose", (0, 0, 0, 1), 1.0, (0, 0, 0, 1), 1.0, lambda k: k, "y_along", arm_down=56.0),
    Rig("a_pose_twin", (0, 0, 0, 1), 1.0, (0, 0, 0, 1), 1.0, lambda k: k, "y_along"),
    Rig("arms_down_mixamo", qaxis((1, 0, 0), 90), 100.0, qaxis((1, 0, 0), -90), 0.01, lambda k: "mixamorig:" + k,
        "y_along", arm_down=79.0),
]
# The T-pose twin each rest-not-T-pose rig is measured against (same bone names).
TWINS = {"a_pose": "a_pose_twin", "arms_down_mixamo": "blender_mixamo"}

# ---------------------------------------------------------------------------------------------
# glTF binary.


def mat4(rot, pos, s=1.0):
    m = qmat(rot)
    return [[m[r][c] * s for c in range(3)] + [pos[r]] for r in range(3)] + [[0, 0, 0, 1]]


def mmul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(4)) for c in range(4)] for r in range(4)]


def rigid_inverse(m):
    """Inverse of rotation * uniform scale + translation."""
    s2 = sum(m[0][c] ** 2 for c in range(3))
    r = [[m[c][rr] / s2 for c in range(3)] for rr in range(3)]
    t = [-sum(r[rr][c] * m[c][3] for c in range(3)) for rr in range(3)]
    return [r[0] + [t[0]], r[1] + [t[1]], r[2] + [t[2]], [0, 0, 0, 1]]


def write_glb(rig, path):
    nodes = [{"name": "Armature", "children": [], "rotation": list(rig.armature_rotation),
              "scale": [rig.armature_scale] * 3}]
    bone_node = []
    for name, parent, rot, pos in rig.bones:
        bone_node.append(len(nodes))
        nodes.append({"name": name, "rotation": list(rot), "translation": list(pos)})
    for i, (name, parent, rot, pos) in enumerate(rig.bones):
        (nodes[bone_node[parent]].setdefault("children", []) if parent >= 0 else nodes[0]["children"]).append(
            bone_node[i])
    # Inverse bind matrices: the bones' rest globals in the armature's space (where the mesh is).
    glob = [None] * len(rig.bones)

    def g(i):
        if glob[i] is None:
            name, parent, rot, pos = rig.bones[i]
            local = mat4(rot, pos)
            glob[i] = local if parent < 0 else mmul(g(parent), local)
        return glob[i]

    ibm = b"".join(struct.pack("<16f", *[rigid_inverse(g(i))[r][c] for c in range(4) for r in range(4)])
                   for i in range(len(rig.bones)))
    # One small triangle at the hips, skinned to Hips, so that the importer builds a Skeleton3D
    # exactly as for a real character.
    hips = [n for n, *_ in rig.bones].index(next(n for n, *_ in rig.bones if n.lower().endswith("hips")
                                                 or n in ("pelvis", "hip")))
    h = [g(hips)[r][3] for r in range(3)]
    d = 0.1 * max(abs(c) for c in h) or 0.1
    verts = [h, [h[0] + d, h[1], h[2]], [h[0], h[1] + d, h[2]]]
    pos_bytes = b"".join(struct.pack("<3f", *v) for v in verts)
    joints = b"".join(struct.pack("<4H", hips, 0, 0, 0) for _ in verts)
    weights = b"".join(struct.pack("<4f", 1, 0, 0, 0) for _ in verts)
    blobs = [ibm, pos_bytes, joints, weights]
    views, offset = [], 0
    bin_ = b""
    for blob in blobs:
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(blob)})
        bin_ += blob
        offset += len(blob)
    mesh_node = len(nodes)
    nodes.append({"name": rig.name + "_mesh", "mesh": 0, "skin": 0})
    nodes[0]["children"].append(mesh_node)
    extensions = {}
    node_of = {name: bone_node[i] for i, (name, *_rest) in enumerate(rig.bones)}
    if rig.humanoid == "VRM0":
        extensions["VRM"] = {"specVersion": "0.0", "humanoid": {"humanBones": [
            {"bone": role, "node": node_of[name], "useDefaultValues": True} for name, role in rig.roles.items()]}}
    elif rig.humanoid == "VRM1":
        extensions["VRMC_vrm"] = {"specVersion": "1.0", "humanoid": {"humanBones": {
            role: {"node": node_of[name]} for name, role in rig.roles.items()}}}
    gltf = {
        "asset": {"version": "2.0", "generator": "axis_mocap tests/godot/rigs/make_rigs.py"},
        "scene": 0,
        "scenes": [{"name": rig.name, "nodes": [0]}],
        "nodes": nodes,
        "skins": [{"name": "Skeleton", "joints": bone_node, "inverseBindMatrices": 0}],
        "meshes": [{"name": "body", "primitives": [{"attributes": {"POSITION": 1, "JOINTS_0": 2, "WEIGHTS_0": 3}}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(rig.bones), "type": "MAT4"},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [min(v[c] for v in verts) for c in range(3)], "max": [max(v[c] for v in verts) for c in range(3)]},
            {"bufferView": 2, "componentType": 5123, "count": 3, "type": "VEC4"},
            {"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC4"},
        ],
        "bufferViews": views,
        "buffers": [{"byteLength": len(bin_)}],
    }
    if extensions:
        gltf["extensionsUsed"] = sorted(extensions)
        gltf["extensions"] = extensions
    js = json.dumps(gltf, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    bin_ += b"\0" * (-len(bin_) % 4)
    data = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(bin_))
    data += struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(bin_), 0x004E4942) + bin_
    open(path, "wb").write(data)


def fmt(values):
    return " ".join("%.9g" % v for v in values)


def write_rig_text(rig, path):
    with open(path, "w") as f:
        f.write("# %s: written by tests/godot/rigs/make_rigs.py; the same rig as %s.glb\n" % (rig.name, rig.name))
        f.write("# frame: the character frame (X left, Y up, Z forward) in skeleton space, as a quaternion x y z w\n")
        f.write("# armature: the skeleton's transform in the model root: quaternion x y z w, uniform scale\n")
        f.write("# bone: name, parent index, rest local to the parent: quaternion x y z w, position\n")
        f.write("frame %s\n" % fmt(rig.frame))
        f.write("armature %s %s\n" % (fmt(rig.armature_rotation), fmt([rig.armature_scale])))
        for name, parent, rot, pos in rig.bones:
            f.write("bone %s %d %s %s\n" % (name, parent, fmt(rot), fmt(pos)))
        if rig.humanoid:
            f.write("# humanoid: the VRM humanBones table the .glb carries (%s), as role and bone name\n" % rig.humanoid)
            for name, role in rig.roles.items():
                f.write("humanoid %s %s %s\n" % (rig.humanoid, role, name))
        if rig.name in TWINS:
            f.write("twin %s\n" % TWINS[rig.name])


# ---------------------------------------------------------------------------------------------
# Poses: local rotations of Axis Studio bones (Euler Y X Z degrees) and the Hips position.


def poses():
    out = []

    def pose(name, rotations=None, hips=(0, 0, 0)):
        out.append((name, rotations or {}, hips))

    pose("t_pose")
    pose("arms_up", {"LeftArm": (0, 0, 90), "RightArm": (0, 0, -90)})
    pose("arms_forward", {"LeftArm": (-90, 0, 0), "RightArm": (90, 0, 0)})
    pose("elbows_wrists", {"LeftForeArm": (-90, 0, 0), "RightForeArm": (80, 0, 20), "LeftHand": (0, 40, -30),
                           "RightHand": (25, -35, 10)})
    pose("squat", {"LeftUpLeg": (0, -95, 0), "RightUpLeg": (0, -95, 0), "LeftLeg": (0, 100, 0),
                   "RightLeg": (0, 100, 0), "Spine": (0, 20, 0), "LeftArm": (-70, 0, 0), "RightArm": (70, 0, 0)},
         hips=(0, -40, -5))
    pose("turn_90", {"Hips": (90, 0, 0)}, hips=(10, 0, 20))
    pose("lean_twist", {"Spine": (0, 25, 0), "Spine1": (30, 0, 0), "Spine2": (0, 0, 15), "Neck": (-20, 10, 0),
                        "Head": (15, -10, 5)})
    fist = {}
    for side, sign in (("Left", -1), ("Right", 1)):
        for finger in ("Index", "Middle", "Ring", "Pinky"):
            for k in (1, 2, 3):
                fist[side + "Hand" + finger + str(k)] = (0, 0, sign * 80)
        fist[side + "HandThumb2"] = (sign * 30, 0, sign * 20)
        fist[side + "HandThumb3"] = (sign * 40, 0, 0)
    pose("fists", fist)
    rng = random.Random(2026)
    for n in range(3):
        rot = {b: (rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50)) for b in AXIS_NAMES}
        pose("random_%d" % n, rot, hips=(rng.uniform(-30, 30), rng.uniform(-15, 5), rng.uniform(-30, 30)))
    # A real frame: the Axis Neuron sample's first row on the Axis Studio skeleton (same bone names;
    # Neuron's Spine3 folded into Spine2).
    joints, rows = read_bvh(os.path.join(DATA, "axis_neuron_sample_motion.bvh"))
    row, k, local = rows[0], 0, {}
    hips = (0, 0, 0)
    for name, parent, offset, channels in joints:
        vals = dict(zip(channels, row[k:k + len(channels)]))
        k += len(channels)
        q = qmul(qmul(qaxis((0, 1, 0), vals["Yrotation"]), qaxis((1, 0, 0), vals["Xrotation"])),
                 qaxis((0, 0, 1), vals["Zrotation"]))
        local[name] = q
        if parent < 0:
            hips = (vals["Xposition"] - TEMPLATE[0][2][0], vals["Yposition"] - TEMPLATE[0][2][1],
                    vals["Zposition"] - TEMPLATE[0][2][2])
    local["Spine2"] = qmul(local["Spine2"], local.pop("Spine3"))
    pose("real_neuron_frame", {b: euler_yxz(q) for b, q in local.items() if b in AXIS_NAMES}, hips=hips)
    # Issue 21: at least 20 poses; the performer in an A-pose and with the arms hanging, more
    # random poses, and the real frame with the arms raised and the body turned on top.
    pose("performer_a_pose", {"LeftArm": (0, 0, -56), "RightArm": (0, 0, 56)})
    pose("arms_hanging", {"LeftArm": (0, 0, -80), "RightArm": (0, 0, 80), "LeftForeArm": (-20, 0, 0),
                          "RightForeArm": (20, 0, 0)})
    real = {b: euler_yxz(q) for b, q in local.items() if b in AXIS_NAMES}
    real.update({"LeftArm": (10, 0, 60), "RightArm": (-10, 0, -60), "Hips": (45, 0, 0)})
    pose("real_neuron_frame_arms_up", real, hips=hips)
    for n in range(3, 9):
        rot = {b: (rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50)) for b in AXIS_NAMES}
        pose("random_%d" % n, rot, hips=(rng.uniform(-30, 30), rng.uniform(-15, 5), rng.uniform(-30, 30)))
    return out


def write_poses(path):
    template = open(os.path.join(DATA, "axis_hierarchy_PNS.bvh")).read()
    hierarchy = template[:template.index("MOTION")]
    ps = poses()
    with open(path, "w") as f:
        f.write(hierarchy)
        f.write("MOTION\nFrames: %d\nFrame Time: 0.5\n" % len(ps))
        for name, rotations, hips in ps:
            row = []
            for jname, parent, offset, channels in TEMPLATE:
                y, x, z = rotations.get(jname, (0, 0, 0))
                pos = add(offset, hips) if parent < 0 else offset
                vals = {"Xposition": pos[0], "Yposition": pos[1], "Zposition": pos[2], "Yrotation": y,
                        "Xrotation": x, "Zrotation": z}
                row += [vals[c] for c in channels]
            f.write(" ".join("%.6f" % v for v in row) + "\n")
    with open(path.replace(".bvh", ".txt"), "w") as f:
        f.write("# The rows of poses.bvh, in order (written by make_rigs.py).\n")
        f.write("\n".join(p[0] for p in ps) + "\n")


# ---------------------------------------------------------------------------------------------
# Godot's own retarget path for the Blender-style file: a BoneMap onto SkeletonProfileHumanoid.


def write_bonemap(path):
    rig = RIGS[0]
    names = [b[0] for b in rig.bones]
    lines = ['[gd_resource type="BoneMap" load_steps=2 format=3]', "",
             '[sub_resource type="SkeletonProfileHumanoid" id="SkeletonProfileHumanoid_1"]', "", "[resource]",
             'profile = SubResource("SkeletonProfileHumanoid_1")']
    for key, parent, pos in character():
        target = profile_name(key)
        if target is not None and "mixamorig:" + key in names:
            # Godot's glTF importer turns ":" in bone names into "_".
            lines.append('bone_map/%s = &"mixamorig_%s"' % (target, key))
    open(path, "w").write("\n".join(lines) + "\n")


def write_bonemap_import(path):
    """Import settings only, when the file is absent (Godot completes it on its first import, and the
    completed file is committed): the skeleton goes through Godot's retargeting with the BoneMap above
    and the default rest fixer (apply node transforms, overwrite axis), as a user would set it up in
    the Advanced Import Settings."""
    if os.path.exists(path):
        return
    open(path, "w").write("\n".join([
        "[remap]", "", 'importer="scene"', 'type="PackedScene"', "", "[params]", "",
        "_subresources={", '"nodes": {', '"PATH:Armature/Skeleton3D": {',
        '"retarget/bone_map": Resource("res://rigs/mixamo_bone_map.tres")', "}", "}", "}", ""]))


def main():
    os.makedirs(OUT, exist_ok=True)
    for rig in RIGS:
        write_glb(rig, os.path.join(OUT, rig.name + ".glb"))
        write_rig_text(rig, os.path.join(OUT, rig.name + ".rig"))
    # The BoneMap case is the Blender-style file byte for byte, imported with other settings.
    with open(os.path.join(OUT, "blender_mixamo.glb"), "rb") as src:
        open(os.path.join(OUT, "blender_bonemap.glb"), "wb").write(src.read())
    write_bonemap(os.path.join(OUT, "mixamo_bone_map.tres"))
    write_bonemap_import(os.path.join(OUT, "blender_bonemap.glb.import"))
    write_poses(os.path.join(OUT, "poses.bvh"))
    print("wrote", OUT)


if __name__ == "__main__":
    main()
