"""Generate ``baxter.urdf``, our primitive-shape model of a Rethink Baxter, from tables of numbers.

Kinematic and inertial parameters taken from Rethink Robotics' baxter_common (BSD-3-Clause,
(c) 2013-2015 Rethink Robotics).  The numbers are those of the project's facts sheet
(``BAXTER_FACTS.md``): joints §2.3/§2.4, inertials §3.1, primitive shapes §3.2/§3.3, the electric
gripper §4.  No Rethink file is copied; the XML is written here.

Run ``python models/baxter/generate_baxter.py`` to rewrite ``baxter.urdf`` next to this script,
``--check`` to exit non-zero when the committed file is stale.  The test suite checks freshness too.

Modelling choices (see also ``drake_dmp/station/baxter.py``):

* ``base`` is a frame on ``torso`` (they coincide in the source); the station welds it to the world
  at z = 0.93 m.  ``torso`` is the root body, so an unwelded model is a free-floating robot.
* The source's 1e-4 kg placeholder links (arm mounts, cameras, sonar, cuff buttons, the endpoint...)
  become Drake ``<frame>`` elements, not bodies.  The arm-mount transform is folded into the s0
  joint origin (composed exactly here) and the mount is also kept as a frame.
* The fingers of a hand are coupled: the r finger ``<mimic>``s the l finger with multiplier -1.
  Drake turns that into a coupler constraint, honoured by SAP (which the station uses); only the
  l finger carries an actuator, so each hand has one gripper DOF worth of command.
* Collision primitives are the sheet's fitted shapes; the pairs that overlap by design are filtered
  with ``<drake:collision_filter_group>``.
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
URDF_PATH = HERE / "baxter.urdf"
CREDIT = ("Kinematic and inertial parameters taken from Rethink Robotics' baxter_common "
          "(BSD-3-Clause, (c) 2013-2015 Rethink Robotics).")
PI2 = 1.57079632679  # the value the source writes for pi/2 (sheet, units and conventions)
SIDES = ("left", "right")

# --- §2.4 arm joints: name, parent, child, xyz, rpy, lower, upper, velocity, effort -------------
ARM_JOINTS = (
    ("s0", "arm_mount", "upper_shoulder", (0.055695, 0, 0.011038), (0, 0, 0),
     -1.70167993878, 1.70167993878, 1.5, 50),
    ("s1", "upper_shoulder", "lower_shoulder", (0.069, 0, 0.27035), (-PI2, 0, 0), -2.147, 1.047, 1.5, 50),
    ("e0", "lower_shoulder", "upper_elbow", (0.102, 0, 0), (PI2, 0, PI2),
     -3.05417993878, 3.05417993878, 1.5, 50),
    ("e1", "upper_elbow", "lower_elbow", (0.069, 0, 0.26242), (-PI2, -PI2, 0), -0.05, 2.618, 1.5, 50),
    ("w0", "lower_elbow", "upper_forearm", (0.10359, 0, 0), (PI2, 0, PI2), -3.059, 3.059, 4.0, 15),
    ("w1", "upper_forearm", "lower_forearm", (0.01, 0, 0.2707), (-PI2, -PI2, 0),
     -1.57079632679, 2.094, 4.0, 15),
    ("w2", "lower_forearm", "wrist", (0.115975, 0, 0), (PI2, 0, PI2), -3.059, 3.059, 4.0, 15),
)
ARM_MOUNT = {"left": ((0.024645, 0.219645, 0.118588), (0, 0, 0.7854)),
             "right": ((0.024645, -0.219645, 0.118588), (0, 0, -0.7854))}
HAND_Z = 0.11355            # wrist -> hand (§2.4)
GRIPPER_BASE_Z = 0.025      # hand -> gripper_base, electric gripper (§2.4, §4)
FINGER_LENGTH = 0.1127      # extended_narrow fingers (§4)
ENDPOINT_Z = FINGER_LENGTH + 0.02  # gripper_base -> endpoint = 0.1327 (§4)
JOINT_DAMPING = 0.7         # all revolute and finger joints (source simulation value)

# --- §2.3 head ------------------------------------------------------------------------------------
HEAD_PAN = {"xyz": (0.06, 0, 0.686), "lower": -1.3963, "upper": 1.3963, "velocity": 10000, "effort": 50000}
HEAD_NOD = ((0.1227, 0, 0), (1.75057, 0, PI2))

# --- §3.1 inertials: mass, com, (ixx, iyy, izz, ixy, ixz, iyz) ---------------------------------
INERTIA = {
    "pedestal": (60.86397744, (0, 0, 0), (5.0635929, 6.08689388, 4.96191932, 0.00103417, 0.80199628,
                                          0.00105311)),
    "torso": (35.336455, (0, 0, 0), (1.849155, 1.662671, 0.802239, -0.000354, -0.154188, 0.003292)),
    "head": (0.547767, (0, 0, 0), (0.004641, 0.003295, 0.003415, 0.000159, 0.000242, -0.001324)),
    "screen": (0.440171, (0, 0, 0), (0.004006, 0.002800, 0.001509, 0.000230, 0.000002, 0.000029)),
    "upper_shoulder": (5.70044, (0.01783, 0.00086, 0.19127),
                       (0.04709102262, 0.03766976455, 0.03595988478, 0.00012787556, 0.00614870039,
                        0.00078086899)),
    "lower_shoulder": (3.22698, (0.06845, 0.00269, -0.00529),
                       (0.01175209419, 0.0278859752, 0.02078749298, -0.00030096398, 0.00207675762,
                        -0.00018821993)),
    "upper_elbow": (4.31272, (-0.00276, 0.00132, 0.18086),
                    (0.02661733557, 0.02844355207, 0.01248008322, 0.00029270634, 0.00392189887,
                     0.0010838933)),
    "lower_elbow": (2.07206, (0.02611, 0.00159, -0.01117),
                    (0.00711582686, 0.01318227876, 0.00926852064, 0.00036036173, 0.0007459496,
                     -0.00019663418)),
    "upper_forearm": (2.24665, (-0.00168, 0.0046, 0.13952),
                      (0.01667742825, 0.01675457264, 0.0037463115, 0.00018403705, 0.00018657629,
                       -0.00064732352)),
    "lower_forearm": (1.60979, (0.06041, 0.00697, 0.006),
                      (0.00387607152, 0.00700537914, 0.0055275524, -0.00044384784, -0.00021115038,
                       0.00015348067)),
    "wrist": (0.35093, (0.00198, 0.00125, 0.01855),
              (0.00025289155, 0.0002688601, 0.0003074118, 0.00000575311, -0.00000159345,
               -0.00000519818)),
    "hand": (0.19125, (0.01093, 0.00042, -0.01532),
             (0.00017588, 0.00021166377, 0.00023745397, 0.00000147073, 0.0000243633, 0.00000172689)),
    # §4: the source's gripper/finger inertias are unphysical; the sheet's corrected values.
    "gripper_base": (0.3, (-0.0057, 0, -0.0008), (3.50e-4, 1.80e-4, 3.87e-4, 0, 0, 0)),
}

# --- §4 gripper --------------------------------------------------------------------------------
SLOT = 2
Y_OFF_L = (SLOT - 1) * 0.0095 - 0.011   # -0.0015 at slot 2
FINGER_W = 0.01725                        # narrow finger width offset
FINGER_STROKE = 0.020833
FINGER_EFFORT, FINGER_VELOCITY = 20, 5
FINGER_MASS, FINGER_I = 0.02, (2.12e-5, 2.10e-5, 3.9e-7)   # box 0.009 x 0.0124 x 0.112
TIP_MASS, TIP_I = 0.01, (1.1e-6, 2.4e-6, 1.4e-6)
TIP_CENTRE_Z = -0.015
TIP_TYPE = {"left": "paddle", "right": "half_round"}
# Inner face of the tip (towards the other finger), measured on the meshes: paddle 8.1 mm, half
# round 10.2 mm from the tip frame.  The collision shapes are placed so that their inner faces sit
# exactly there, which makes the model's jaw gap equal the sheet's (15.3 -> 57.0 mm, 11.1 -> 52.8 mm).
TIP_FACE = {"paddle": 0.0081, "half_round": 0.0102}
PADDLE_SIZE = (0.042, 0.0065, 0.037)
HALF_ROUND_R, HALF_ROUND_L = 0.008, 0.037

# --- colours --------------------------------------------------------------------------------------
MATERIALS = {"baxter_red": (0.72, 0.08, 0.10, 1), "joint_black": (0.12, 0.12, 0.12, 1),
             "body_grey": (0.35, 0.35, 0.37, 1), "pedestal_grey": (0.55, 0.55, 0.57, 1),
             "screen_black": (0.02, 0.02, 0.02, 1), "gripper_silver": (0.75, 0.75, 0.78, 1)}

# --- §3.2 / §3.3 primitives: (kind, size, xyz, rpy, material) ----------------------------------
#   kind "box": size (x, y, z); "cylinder": (r, L); "capsule": (r, L) with L the segment length.
ALONG_Y = (PI2, 0, 0)


def _spring(sign: float):
    """The external shoulder spring as a capsule between the sheet's two end points (§3.2)."""
    a = np.array([0.0513, sign * 0.1149, 0.1319])
    b = np.array([0.1185, sign * 0.1198, 0.3662])
    d = (b - a) / np.linalg.norm(b - a)
    # R = Ry(pitch) Rx(roll) maps +z to (cos r sin p, -sin r, cos r cos p).
    roll, pitch = -math.asin(d[1]), math.atan2(d[0], d[2])
    return ("capsule", (0.024, float(np.linalg.norm(b - a))), tuple((a + b) / 2), (roll, pitch, 0),
            "joint_black")


SHAPES = {
    "upper_shoulder": [("cylinder", (0.0895, 0.2887), (-0.0065, 0, 0.1757), (0, 0, 0), "baxter_red"),
                       ("cylinder", (0.0660, 0.0710), (0.069, 0, 0.27035), ALONG_Y, "joint_black"),
                       ("cylinder", (0.020, 0.282), (0.048, 0, 0.120), ALONG_Y, "joint_black"),
                       _spring(+1), _spring(-1)],
    "lower_shoulder": [("cylinder", (0.0730, 0.1950), (0, 0, 0), (0, 0, 0), "joint_black"),
                       ("box", (0.0836, 0.1524, 0.1950), (0.0790, 0, 0), (0, 0, 0), "joint_black")],
    "upper_elbow": [("cylinder", (0.0897, 0.3046), (-0.0075, 0, 0.1647), (0, 0, 0), "baxter_red"),
                    ("cylinder", (0.0635, 0.0710), (0.069, 0, 0.26242), ALONG_Y, "joint_black")],
    "lower_elbow": [("cylinder", (0.0691, 0.1892), (0, 0, 0), (0, 0, 0), "joint_black"),
                    ("box", (0.0492, 0.1394, 0.1450), (0.0671, 0, 0), (0, 0, 0), "joint_black")],
    "upper_forearm": [("cylinder", (0.0770, 0.2641), (-0.0015, 0, 0.1139), (0, 0, 0), "baxter_red"),
                      ("cylinder", (0.0535, 0.0462), (0.010, -0.0076, 0.2707), ALONG_Y, "joint_black"),
                      ("box", (0.0083, 0.0360, 0.0352), (-0.0815, 0, 0.1157), (0, 0, 0), "joint_black")],
    "lower_forearm": [("cylinder", (0.0591, 0.1682), (0, 0, -0.0015), (0, 0, 0), "joint_black"),
                      ("box", (0.1363, 0.1211, 0.1310), (0.1002, 0.0018, 0), (0, 0, 0), "baxter_red")],
    "wrist": [("cylinder", (0.0565, 0.0852), (0, 0, 0.0964), (0, 0, 0), "joint_black")],
    "torso": [("box", (0.3708, 0.4520, 0.2665), (-0.0324, 0, 0.0717), (0, 0, 0), "body_grey"),
              ("box", (0.3408, 0.4520, 0.3950), (-0.0474, 0, 0.4025), (0, 0, 0), "body_grey"),
              ("box", (0.1660, 0.1040, 0.1050), (-0.0999, 0, 0.6525), (0, 0, 0), "joint_black"),
              ("box", (0.2585, 0.1638, 0.1703), (0.0129, 0, 0.7901), (0, 0, 0), "joint_black"),
              ("cylinder", (0.0830, 0.1400), (0.064027, 0.259027, 0.1235), (0, 0, 0), "joint_black"),
              ("cylinder", (0.0830, 0.1400), (0.064027, -0.259027, 0.1235), (0, 0, 0), "joint_black"),
              ("cylinder", (0.020, 0.2662), (0.1798, 0, 0.1859), ALONG_Y, "joint_black"),
              ("cylinder", (0.181, 0.0175), (0, 0, -0.0527), (0, 0, 0), "joint_black")],
    "pedestal": [("cylinder", (0.1622, 0.5851), (0, 0, -0.3540), (0, 0, 0), "pedestal_grey"),
                 ("box", (0.9191, 0.8314, 0.1050), (-0.0424, 0, -0.6991), (0, 0, 0), "pedestal_grey"),
                 ("box", (0.1730, 0.1970, 0.1726), (0.3306, 0.3172, -0.8379), (0, 0, 0), "joint_black"),
                 ("box", (0.1730, 0.1970, 0.1726), (0.3306, -0.3172, -0.8379), (0, 0, 0), "joint_black"),
                 ("box", (0.2115, 0.2234, 0.1726), (-0.3962, 0.3040, -0.8379), (0, 0, 0), "joint_black"),
                 ("box", (0.2115, 0.2234, 0.1726), (-0.3962, -0.3040, -0.8379), (0, 0, 0), "joint_black")],
    "head": [("cylinder", (0.0788, 0.1038), (0, 0, -0.0136), (0, 0, 0), "joint_black")],
    "screen": [("box", (0.2676, 0.1887, 0.0796), (0, -0.0146, -0.0192), (0, 0, 0), "screen_black")],
    # §4: gripper base = the mesh's bounding box (long side along y, the finger travel).
    "gripper_base": [("box", (0.0659, 0.1056, 0.0534), (-0.00565, 0, -0.0008), (0, 0, 0),
                      "gripper_silver")],
}
# §3.2: the hand has no mesh; a visual-only puck inside the wrist cylinder.
VISUAL_ONLY = {"hand": [("cylinder", (0.04, 0.0464), (0, 0, -0.0232), (0, 0, 0), "joint_black")]}

# --- auxiliary frames (placeholders of the source) ----------------------------------------------
TORSO_FRAMES = (("sonar_ring", (0.0947, 0, 0.817), (0, 0, 0)),
                ("left_torso_itb", (-0.08897, 0.15593, 0.389125), (-PI2, 3.1415, 0)),
                ("right_torso_itb", (-0.08897, -0.15593, 0.389125), (PI2, 0, 0)))
ARM_FRAMES = (("upper_elbow_visual", "lower_shoulder", (0.107, 0, 0), (PI2, 0, PI2)),
              ("upper_forearm_visual", "lower_elbow", (0.088, 0, 0), (PI2, 0, PI2)),
              ("arm_itb", "upper_forearm", (-0.0565, 0, 0.12), (-PI2, 0, PI2)),
              ("hand_camera", "hand", (0.03825, 0.012, 0.015355), (0, 0, -1.57079633)),
              ("hand_camera_axis", "hand", (0.03825, 0.012, 0.015355), (0, 0, 0)),
              ("hand_range", "hand", (0.032, -0.020245, 0.0288), (0, -PI2, -PI2)),
              ("hand_accelerometer", "hand", (0.00198, 0.000133, -0.0146), (0, 0, 0)))


# ================================================================================================
# XML emission
# ================================================================================================
def _num(x: float) -> str:
    """Shortest exact text of a number (``repr``), without ``-0``."""
    x = float(x)
    if x == 0.0:
        return "0"
    text = repr(x)
    return text.removesuffix(".0")


def _vec(v) -> str:
    return " ".join(_num(x) for x in v)


def _rpy_matrix(rpy) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll), the URDF convention."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def _sub(parent: ET.Element, tag: str, **attrib) -> ET.Element:
    return ET.SubElement(parent, tag, {k: str(v) for k, v in attrib.items()})


def _origin(parent: ET.Element, xyz, rpy=(0, 0, 0)) -> None:
    _sub(parent, "origin", xyz=_vec(xyz), rpy=_vec(rpy))


def _geometry(parent: ET.Element, kind: str, size) -> None:
    geometry = _sub(parent, "geometry")
    if kind == "box":
        _sub(geometry, "box", size=_vec(size))
    else:  # cylinder or capsule: (radius, length)
        _sub(geometry, kind, radius=_num(size[0]), length=_num(size[1]))


def _link(robot: ET.Element, name: str, inertial, shapes=(), visual_only=()) -> None:
    """A body: inertial (mass, com, inertia about the com), collision+visual shapes, visual-only."""
    link = _sub(robot, "link", name=name)
    mass, com, (ixx, iyy, izz, ixy, ixz, iyz) = inertial
    node = _sub(link, "inertial")
    _origin(node, com)
    _sub(node, "mass", value=_num(mass))
    _sub(node, "inertia", ixx=_num(ixx), ixy=_num(ixy), ixz=_num(ixz), iyy=_num(iyy), iyz=_num(iyz),
         izz=_num(izz))
    for i, (kind, size, xyz, rpy, material) in enumerate(list(shapes) + list(visual_only)):
        visual = _sub(link, "visual", name=f"{name}_visual_{i}")
        _origin(visual, xyz, rpy)
        _geometry(visual, kind, size)
        _sub(visual, "material", name=material)
    for i, (kind, size, xyz, rpy, _material) in enumerate(shapes):
        collision = _sub(link, "collision", name=f"{name}_collision_{i}")
        _origin(collision, xyz, rpy)
        _geometry(collision, kind, size)


def _joint(robot: ET.Element, name: str, kind: str, parent: str, child: str, xyz, rpy=(0, 0, 0),
           axis=None, limits=None, mimic=None) -> None:
    joint = _sub(robot, "joint", name=name, type=kind)
    _origin(joint, xyz, rpy)
    _sub(joint, "parent", link=parent)
    _sub(joint, "child", link=child)
    if axis is not None:
        _sub(joint, "axis", xyz=_vec(axis))
    if limits is not None:
        lower, upper, velocity, effort = limits
        _sub(joint, "limit", lower=_num(lower), upper=_num(upper), effort=_num(effort),
             velocity=_num(velocity))
        _sub(joint, "dynamics", damping=_num(JOINT_DAMPING), friction="0")
    if mimic is not None:
        _sub(joint, "mimic", joint=mimic, multiplier="-1", offset="0")


def _frame(robot: ET.Element, name: str, link: str, xyz, rpy=(0, 0, 0)) -> None:
    _sub(robot, "frame", name=name, link=link, xyz=_vec(xyz), rpy=_vec(rpy))


def _transmission(robot: ET.Element, joint: str) -> None:
    node = _sub(robot, "transmission", name=f"{joint}_transmission")
    _sub(node, "type").text = "transmission_interface/SimpleTransmission"
    _sub(node, "joint", name=joint)
    actuator = _sub(node, "actuator", name=f"{joint}_motor")
    _sub(actuator, "mechanicalReduction").text = "1"


def _filter_group(robot: ET.Element, name: str, links) -> None:
    """Filter every collision pair among ``links`` (a group that ignores itself)."""
    group = _sub(robot, "drake:collision_filter_group", name=name)
    for link in links:
        _sub(group, "drake:member", link=link)
    _sub(group, "drake:ignored_collision_filter_group", name=name)


def finger_names(side: str) -> tuple[str, str]:
    """(l finger joint, r finger joint) of a hand, e.g. ``l_gripper_l_finger_joint``."""
    p = side[0]
    return f"{p}_gripper_l_finger_joint", f"{p}_gripper_r_finger_joint"


def _gripper(robot: ET.Element, side: str) -> list[str]:
    """§4 electric gripper on ``{side}_gripper_base``; returns the bodies it adds."""
    base = f"{side}_gripper_base"
    _link(robot, base, INERTIA["gripper_base"], SHAPES["gripper_base"])
    _joint(robot, f"{side}_gripper_base", "fixed", f"{side}_hand", base, (0, 0, GRIPPER_BASE_Z))
    _frame(robot, f"{side}_gripper", base, (0, 0, ENDPOINT_Z))
    bodies = [base]
    tip = TIP_TYPE[side]
    for finger, joint, s in zip("lr", finger_names(side), (+1, -1)):
        link = f"{side[0]}_gripper_{finger}_finger"
        blade = ("box", (0.010, 0.0135, FINGER_LENGTH), (0, s * FINGER_W, 0.0615), (0, 0, 0), "joint_black")
        knuckle = ("box", (0.010, 0.050, 0.017), (-s * 0.005, -s * 0.003, 0.0083), (0, 0, 0), "joint_black")
        _link(robot, link, (FINGER_MASS, (0, s * 0.017, 0.056), FINGER_I + (0, 0, 0)), [blade, knuckle])
        limits = (0, FINGER_STROKE) if s > 0 else (-FINGER_STROKE, 0)
        _joint(robot, joint, "prismatic", base, link, (0, s * Y_OFF_L, 0.020), axis=(0, 1, 0),
               limits=limits + (FINGER_VELOCITY, FINGER_EFFORT),
               mimic=None if s > 0 else finger_names(side)[0])
        # The tip's inner face (towards the other finger, -s*y) sits TIP_FACE[tip] from its frame.
        if tip == "paddle":
            centre = (0, -s * (TIP_FACE[tip] - PADDLE_SIZE[1] / 2), TIP_CENTRE_Z)
            pad = ("box", PADDLE_SIZE, centre, (0, 0, 0), "gripper_silver")
        else:
            centre = (0, -s * (TIP_FACE[tip] - HALF_ROUND_R), TIP_CENTRE_Z)
            pad = ("cylinder", (HALF_ROUND_R, HALF_ROUND_L), centre, (0, 0, 0), "gripper_silver")
        _link(robot, f"{link}_tip", (TIP_MASS, centre, TIP_I + (0, 0, 0)), [pad])
        _joint(robot, f"{link}_tip_joint", "fixed", link, f"{link}_tip", (0, s * FINGER_W, FINGER_LENGTH))
        bodies += [link, f"{link}_tip"]
    return bodies


def _arm(robot: ET.Element, side: str) -> None:
    mount_xyz, mount_rpy = ARM_MOUNT[side]
    _frame(robot, f"{side}_arm_mount", "torso", mount_xyz, mount_rpy)
    for name, parent, child, xyz, rpy, lower, upper, velocity, effort in ARM_JOINTS:
        _link(robot, f"{side}_{child}", INERTIA[child], SHAPES.get(child, ()))
        if parent == "arm_mount":  # fold the placeholder mount link into the s0 origin, exactly
            xyz = np.asarray(mount_xyz) + _rpy_matrix(mount_rpy) @ np.asarray(xyz, dtype=float)
            rpy, parent_link = mount_rpy, "torso"
        else:
            parent_link = f"{side}_{parent}"
        _joint(robot, f"{side}_{name}", "revolute", parent_link, f"{side}_{child}", xyz, rpy,
               axis=(0, 0, 1), limits=(lower, upper, velocity, effort))
    _link(robot, f"{side}_hand", INERTIA["hand"], visual_only=VISUAL_ONLY["hand"])
    _joint(robot, f"{side}_hand", "fixed", f"{side}_wrist", f"{side}_hand", (0, 0, HAND_Z))
    hand_bodies = _gripper(robot, side)
    for name, parent, xyz, rpy in ARM_FRAMES:
        _frame(robot, f"{side}_{name}", f"{side}_{parent}", xyz, rpy)
    # Pairs that overlap by design (sheet §7): parent-child arm links, shoulder-torso, shoulder-elbow.
    chain = [f"{side}_{j[2]}" for j in ARM_JOINTS]
    for a, b in itertools.pairwise(chain):
        _filter_group(robot, f"{a}__{b}", (a, b))
    _filter_group(robot, f"{side}_shoulder__torso", (f"{side}_upper_shoulder", f"{side}_lower_shoulder", "torso"))
    _filter_group(robot, f"{side}_upper_shoulder__upper_elbow", (f"{side}_upper_shoulder", f"{side}_upper_elbow"))
    _filter_group(robot, f"{side}_hand_and_gripper", [f"{side}_wrist", f"{side}_hand"] + hand_bodies)


def build_urdf() -> str:
    """The complete URDF text (deterministic)."""
    robot = ET.Element("robot", {"name": "baxter", "xmlns:drake": "http://drake.mit.edu"})
    robot.append(ET.Comment(f" {CREDIT} "))
    robot.append(ET.Comment(" Generated by generate_baxter.py from the numbers of BAXTER_FACTS.md; "
                            "do not edit by hand. "))
    for name, rgba in MATERIALS.items():
        _sub(_sub(robot, "material", name=name), "color", rgba=_vec(rgba))
    _link(robot, "torso", INERTIA["torso"], SHAPES["torso"])
    _frame(robot, "base", "torso", (0, 0, 0))
    _link(robot, "pedestal", INERTIA["pedestal"], SHAPES["pedestal"])
    _joint(robot, "pedestal_fixed", "fixed", "torso", "pedestal", (0, 0, 0))
    for name, xyz, rpy in TORSO_FRAMES:
        _frame(robot, name, "torso", xyz, rpy)
    _link(robot, "head", INERTIA["head"], SHAPES["head"])
    _joint(robot, "head_pan", "revolute", "torso", "head", HEAD_PAN["xyz"], axis=(0, 0, 1),
           limits=(HEAD_PAN["lower"], HEAD_PAN["upper"], HEAD_PAN["velocity"], HEAD_PAN["effort"]))
    _link(robot, "screen", INERTIA["screen"], SHAPES["screen"])
    _joint(robot, "head_nod", "fixed", "head", "screen", *HEAD_NOD)
    _frame(robot, "head_camera", "head", (0.12839, 0, 0.06368), (1.75057, 0, PI2))
    _frame(robot, "display", "screen", (0, -0.016, 0))
    _filter_group(robot, "torso_pedestal_head", ("torso", "pedestal", "head", "screen"))
    for side in SIDES:
        _arm(robot, side)
    for side in SIDES:
        for name, *_ in ARM_JOINTS:
            _transmission(robot, f"{side}_{name}")
        _transmission(robot, finger_names(side)[0])
    _transmission(robot, "head_pan")
    ET.indent(robot, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if baxter.urdf is stale")
    parser.add_argument("--output", type=Path, default=URDF_PATH)
    args = parser.parse_args(argv)
    text = build_urdf()
    if args.check:
        current = args.output.read_text() if args.output.exists() else ""
        if current != text:
            print(f"{args.output} is stale; run {Path(__file__).name}", file=sys.stderr)
            return 1
        return 0
    args.output.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
