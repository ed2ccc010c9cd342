"""Baxter numbers the scenario validation needs, without loading pydrake: joint limits, jaw gaps.

The joint limits are read from our model file itself (``models/baxter/baxter.urdf``, parsed with
the standard library), so the scenario check and the plant can never disagree; the jaw gaps are the
facts sheet's §4 numbers (also used by :mod:`drake_dmp.station.baxter` to build the gripper).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from functools import cache, lru_cache

import numpy as np

from .. import paths
from ..errors import field_error

SIDES = ("left", "right")
ARM_JOINT_SUFFIXES = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")

#: Named joint configurations, order s0 s1 e0 e1 w0 w1 w2 (sheet §5: SDK move_to_neutral,
#: tuck_arms.py; ``ready`` is ours, the shipped scenarios' start: the gripper pointing down 10 cm
#: above the table's near corner on the arm's side (0.52, -0.49), outside the cubes' and target's
#: area so that the path to them has free travel, with every start perturbation of the thesis
#: reached without folding the elbow (decisions: "A ready pose at the table's near corner").  The
#: head pan is 0 in all of them.
NAMED_POSES: dict[str, dict[str, tuple[float, ...]]] = {
    "zero": {"left": (0.0,) * 7, "right": (0.0,) * 7},
    "neutral": {"left": (0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0),
                "right": (0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0)},
    "untucked": {"left": (-0.08, -1.0, -1.19, 1.94, 0.67, 1.03, -0.50),
                 "right": (0.08, -1.0, 1.19, 1.94, -0.67, 1.03, 0.50)},
    "ready": {"left": (0.261, -0.789, -0.770, 1.982, 0.833, 0.729, -1.028),
              "right": (-0.261, -0.789, 0.770, 1.982, -0.833, 0.729, 1.028)},
    "tucked": {"left": (-1.0, -2.07, 3.0, 2.55, 0.0, 0.01, 0.0),
               "right": (1.0, -2.07, -3.0, 2.55, -0.0, 0.01, 0.0)},
}

#: Finger stroke (m) of each finger joint (sheet §4): l finger 0 … +stroke, r finger -stroke … 0.
FINGER_STROKE = 0.020833
#: Inner jaw gap (m) with the fingers closed, slot 2, extended narrow fingers (sheet §4, measured on
#: the tip meshes; the model's collision tips are placed to reproduce it): paddle tips (left) and
#: half-round tips (right).  The gap grows by 2 q with the l finger position q.
JAW_GAP_CLOSED = {"left": 0.0153, "right": 0.0111}


def jaw_gap_range(side: str) -> tuple[float, float]:
    """(closed, open) inner jaw gap [m] of the hand ``side``."""
    closed = JAW_GAP_CLOSED[side]
    return closed, closed + 2.0 * FINGER_STROKE


@lru_cache(maxsize=1)
def _urdf_joints() -> dict[str, ET.Element]:
    root = ET.parse(paths.models_dir() / "baxter" / "baxter.urdf").getroot()
    return {j.get("name"): j for j in root.findall("joint") if j.get("name")}


def arm_joint_names(side: str) -> tuple[str, ...]:
    return tuple(f"{side}_{j}" for j in ARM_JOINT_SUFFIXES)


@cache
def arm_position_limits(side: str) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) angles [rad] of the 7 joints of arm ``side``, as written in the model file."""
    joints = _urdf_joints()
    lims = [joints[n].find("limit") for n in arm_joint_names(side)]
    return (_frozen([float(e.get("lower")) for e in lims]), _frozen([float(e.get("upper")) for e in lims]))


@cache
def shoulder_xy(side: str) -> np.ndarray:
    """xy of arm ``side``'s ``s0`` axis (vertical) in Baxter's ``base`` frame [m], from the model file."""
    origin = _urdf_joints()[f"{side}_s0"].find("origin")
    return _frozen([float(v) for v in origin.get("xyz").split()[:2]])


def _frozen(values) -> np.ndarray:
    """A read-only array (the cached values are shared)."""
    a = np.array(values, dtype=float)
    a.setflags(write=False)
    return a


def check_arm_limits(side: str, q, field: str, error: type) -> None:
    """Raise ``error`` naming ``field[i]`` for the first angle of ``q`` outside the model's limits."""
    lower, upper = arm_position_limits(side)
    q = np.asarray(q, dtype=float)
    for i, (lo, hi, v) in enumerate(zip(lower, upper, q)):
        if not lo - 1e-9 <= v <= hi + 1e-9:
            raise field_error(error, f"{field}[{i}]", float(v), f"{arm_joint_names(side)[i]} must be in "
                              f"[{lo:.4f}, {hi:.4f}] rad (the model's joint limits)")
