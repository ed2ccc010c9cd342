"""Inverse kinematics helpers on the station's controller plant (start poses, reachability)."""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import Solve

from ..errors import UnreachableGoalError, field_error


def solve_arm_ik(station, side: str, X_WE: RigidTransform, position_tol: float = 1e-4,
                 angle_tol: float = 1e-3, q_seed: np.ndarray | None = None) -> np.ndarray:
    """The 7 angles of arm ``side`` putting its endpoint at ``X_WE`` (within joint limits).

    The other joints stay at the station's initial values; the solution is the one nearest to
    ``q_seed`` (default: the initial configuration).  Raises :class:`UnreachableGoalError`.
    """
    q_seed = station.q0 if q_seed is None else np.asarray(q_seed, dtype=float)
    return solve_arm_ik_on(station.controller_plant, station.controller_baxter, side, X_WE, q_seed,
                           position_tol, angle_tol)


def solve_arm_ik_on(plant, baxter, side: str, X_WE: RigidTransform, q_seed: np.ndarray,
                    position_tol: float = 1e-4, angle_tol: float = 1e-3) -> np.ndarray:
    """:func:`solve_arm_ik` on a Baxter-only plant (no station needed); ``q_seed`` is Baxter's full q."""
    ik = InverseKinematics(plant)  # adds the joint limits of the plant
    frame = baxter.gripper_frame(side)
    p = X_WE.translation()
    ik.AddPositionConstraint(frame, np.zeros(3), plant.world_frame(), p - position_tol, p + position_tol)
    ik.AddOrientationConstraint(frame, RigidTransform().rotation(), plant.world_frame(), X_WE.rotation(), angle_tol)
    prog, q = ik.get_mutable_prog(), ik.q()
    held = np.ones(len(q_seed), dtype=bool)
    held[baxter.arm_position_indices(side)] = False
    for i in np.flatnonzero(held):
        prog.AddBoundingBoxConstraint(q_seed[i], q_seed[i], q[i])
    prog.AddQuadraticErrorCost(np.eye(len(q_seed)), q_seed, q)
    prog.SetInitialGuess(q, q_seed)
    result = Solve(prog)
    if not result.is_success():
        raise field_error(UnreachableGoalError, "X_WE", np.round(p, 4).tolist(),
                          f"no {side}-arm configuration within joint limits reaches this pose")
    return result.GetSolution(q)[baxter.arm_position_indices(side)]
