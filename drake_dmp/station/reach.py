"""Reach study: how far from its shoulder each arm reaches a point with the gripper pointing down.

The question the scenario validation asks is "can an active arm grasp this cube / reach over this
target area?".  For a gripper-down endpoint the answer depends mostly on the horizontal distance
``r`` of the point from the arm's (vertical) ``s0`` axis, on the bearing of the point seen from
that axis and on its height below the base.  :func:`max_reach` marches outward along one bearing,
solving the station's IK (:func:`~drake_dmp.station.ik.solve_arm_ik_on`, joint limits included)
from the previous solution, and returns the last radius that solved.  :func:`reach_table`
tabulates it; the numbers in :mod:`drake_dmp.station.workspace` come from

    python -m drake_dmp.station.reach        # ~1 min on one core

and ``tests/station/test_reach.py`` re-measures a few entries.  The right arm is the mirror image of
the left one (the model is symmetric about the xz plane), so only the left arm is tabulated.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.plant import DiscreteContactApproximation, MultibodyPlant

from ..errors import UnreachableGoalError
from . import facts
from .baxter import add_baxter
from .harness import R_WE_DOWN
from .ik import solve_arm_ik_on
from .workspace import REACH_BEARINGS_DEG, REACH_HEIGHTS_BELOW_BASE

log = logging.getLogger(__name__)


def study_plant(base_height: float = 0.93):
    """Baxter alone (base welded at ``base_height``) in the neutral pose, for IK: (plant, baxter, q0)."""
    plant = MultibodyPlant(time_step=0.01)
    plant.set_discrete_contact_approximation(DiscreteContactApproximation.kSap)
    baxter = add_baxter(plant, X_WB=RigidTransform([0, 0, base_height]))
    plant.Finalize()
    context = plant.CreateDefaultContext()
    for side in facts.SIDES:
        baxter.set_arm_positions(context, side, baxter.pose("neutral", side))
    return plant, baxter, plant.GetPositions(context).copy()


def point_at(side: str, r: float, bearing_deg: float, z: float) -> np.ndarray:
    """World point at horizontal distance ``r`` from arm ``side``'s s0 axis, at ``bearing_deg``
    (0 = straight ahead, +x; positive towards +y) and height ``z``."""
    c = facts.shoulder_xy(side)
    b = np.radians(bearing_deg)
    return np.array([c[0] + r * np.cos(b), c[1] + r * np.sin(b), z])


@dataclass(frozen=True)
class March:
    """The radii :func:`max_reach` tries: ``r_start`` to ``r_stop`` by ``step`` [m]; it stops after
    ``gaps`` failures in a row once one radius solved."""

    r_start: float = 0.40
    r_stop: float = 1.2
    step: float = 0.01
    gaps: int = 3


def max_reach(plant, baxter, q0, side: str, bearing_deg: float, z: float, march: March = March()) -> float:
    """Largest radius (to ``march.step``) at which the gripper-down endpoint is reached; 0 when none.

    Each IK is seeded by the previous solution, then by ``q0`` (IK is non-convex: one seed can miss
    a reachable point).
    """
    q_seed, r_ok, misses = q0.copy(), 0.0, 0
    idx = baxter.arm_position_indices(side)
    for r in np.arange(march.r_start, march.r_stop + 1e-9, march.step):
        X = RigidTransform(R_WE_DOWN, point_at(side, r, bearing_deg, z))
        q_arm = None
        for seed in (q_seed, q0):
            try:
                q_arm = solve_arm_ik_on(plant, baxter, side, X, seed)
                break
            except UnreachableGoalError:
                continue
        if q_arm is None:
            misses += 1
            if misses >= march.gaps and r_ok > 0:
                break
            continue
        misses = 0
        q_seed = q_seed.copy()
        q_seed[idx] = q_arm
        r_ok = float(r)
    return r_ok


def reach_table(bearings_deg, heights_below_base, base_height: float = 0.93) -> np.ndarray:
    """``max_reach`` of the left arm: rows = heights below the base [m], columns = bearings [deg]."""
    plant, baxter, q0 = study_plant(base_height)
    out = np.zeros((len(heights_below_base), len(bearings_deg)))
    for i, dz in enumerate(heights_below_base):
        for j, b in enumerate(bearings_deg):
            out[i, j] = max_reach(plant, baxter, q0, "left", b, base_height - dz)
            log.info("reach: %.2f m below the base, bearing %+.0f deg: r_max = %.2f m", dz, b, out[i, j])
    return out


if __name__ == "__main__":  # pragma: no cover - regenerates the numbers of workspace.py
    logging.basicConfig(level=logging.INFO)
    table = reach_table(REACH_BEARINGS_DEG, REACH_HEIGHTS_BELOW_BASE)
    print(np.array2string(table, precision=2, separator=", "))
