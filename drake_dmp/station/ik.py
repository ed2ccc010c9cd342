"""Inverse kinematics helpers on the station's controller plant (start poses, reachability).

IK is non-convex: one local solve from one seed can miss a pose that another seed reaches.
:func:`solve_arm_ik` takes further ``guesses`` (e.g. :func:`arm_ik_guesses`: the arm's diff-IK
posture, the named poses and seeded random configurations within the joint limits), tried only
when the solve from ``q_seed`` fails; of their solutions the one nearest ``q_seed`` is kept.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import Solve

from ..errors import UnreachableGoalError, field_error
from . import facts

#: Random arm configurations (within the joint limits, a fixed seed) in :func:`arm_ik_guesses`.
RANDOM_GUESSES = 64


def solve_arm_ik(station, side: str, X_WE: RigidTransform, position_tol: float = 1e-4,
                 angle_tol: float = 1e-3, q_seed: np.ndarray | None = None,
                 guesses: Sequence[np.ndarray] = ()) -> np.ndarray:
    """The 7 angles of arm ``side`` putting its endpoint at ``X_WE`` (within joint limits).

    Parameters
    ----------
    station
        The station (its controller plant and initial configuration ``q0``).
    side
        ``"left"`` or ``"right"``.
    X_WE
        The endpoint pose in world.
    position_tol, angle_tol
        Tolerances [m] and [rad] of the pose.
    q_seed
        Baxter's full q: the other joints stay at its values, and the solution is the one nearest
        to it (default: the initial configuration).
    guesses
        Further initial guesses of the 7 arm angles, tried when the solve from ``q_seed`` fails
        (e.g. :func:`arm_ik_guesses`); the solution nearest to ``q_seed`` is returned.

    Returns
    -------
    numpy.ndarray
        The 7 arm angles.  Raises :class:`UnreachableGoalError` when no guess solves.
    """
    q_seed = station.q0 if q_seed is None else np.asarray(q_seed, dtype=float)
    return solve_arm_ik_on(station.controller_plant, station.controller_baxter, side, X_WE, q_seed,
                           position_tol, angle_tol, guesses)


def solve_arm_ik_on(plant, baxter, side: str, X_WE: RigidTransform, q_seed: np.ndarray,
                    position_tol: float = 1e-4, angle_tol: float = 1e-3,
                    guesses: Sequence[np.ndarray] = ()) -> np.ndarray:
    """:func:`solve_arm_ik` on a Baxter-only plant (no station needed); ``q_seed`` is Baxter's full q."""
    ik = InverseKinematics(plant)  # adds the joint limits of the plant
    frame = baxter.gripper_frame(side)
    p = X_WE.translation()
    ik.AddPositionConstraint(frame, np.zeros(3), plant.world_frame(), p - position_tol, p + position_tol)
    ik.AddOrientationConstraint(frame, RigidTransform().rotation(), plant.world_frame(), X_WE.rotation(), angle_tol)
    prog, q = ik.get_mutable_prog(), ik.q()
    arm = baxter.arm_position_indices(side)
    held = np.ones(len(q_seed), dtype=bool)
    held[arm] = False
    for i in np.flatnonzero(held):
        prog.AddBoundingBoxConstraint(q_seed[i], q_seed[i], q[i])
    prog.AddQuadraticErrorCost(np.eye(len(q_seed)), q_seed, q)
    solutions = []
    for k, guess in enumerate([q_seed[arm], *guesses]):
        start = q_seed.copy()
        start[arm] = guess
        result = Solve(prog, start)
        if result.is_success():
            solutions.append(result.GetSolution(q)[arm])
            if k == 0:
                break  # the seed itself solves: its local answer, as without guesses
    if not solutions:
        raise field_error(UnreachableGoalError, "X_WE", np.round(p, 4).tolist(),
                          f"no {side}-arm configuration within joint limits reaches this pose")
    return min(solutions, key=lambda sol: float(np.linalg.norm(sol - q_seed[arm])))


def arm_ik_guesses(station, side: str, count: int = RANDOM_GUESSES, seed: int = 0) -> list[np.ndarray]:
    """Initial guesses for arm ``side``'s IK: its diff-IK posture (if set), the named poses and
    ``count`` configurations drawn uniformly within the joint limits (``seed`` fixes them)."""
    out = []
    posture = getattr(station.scenario.control, f"{side}_posture", None)
    if posture is not None:
        out.append(np.asarray(posture, dtype=float))
    out += [np.asarray(poses[side], dtype=float) for poses in facts.NAMED_POSES.values()]
    lower, upper = facts.arm_position_limits(side)
    out += list(np.random.default_rng(seed).uniform(lower, upper, (count, len(lower))))
    return out
