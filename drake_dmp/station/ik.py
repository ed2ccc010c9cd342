"""Inverse kinematics helpers on the station's controller plant (start poses, reachability).

IK is non-convex: one local solve from one seed can miss a pose that another seed reaches.
:func:`solve_arm_ik` takes further ``guesses`` (e.g. :func:`arm_ik_guesses`: the arm's diff-IK
posture, the named poses and seeded random configurations within the joint limits), tried only
when the solve from ``q_seed`` fails; of their solutions the one nearest ``q_seed`` is kept.
Such a solution may lie in another branch of the arm's configuration space than ``q_seed``, one
the arm cannot move out of; :func:`approach_arm_ik` keeps the seed's branch by following a path of
poses from the seed's, and :func:`connected_arm_ik` (the tasks' start poses) also takes another
branch's solution when that path leads from it back to the seed's pose.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import Solve

from ..errors import UnreachableGoalError, field_error
from . import facts

#: Random arm configurations (within the joint limits, a fixed seed) in :func:`arm_ik_guesses`.
RANDOM_GUESSES = 64
#: Local solves along :func:`approach_arm_ik`'s path of poses.
APPROACH_STEPS = 10
#: Largest joint difference [rad] of two IK answers for one pose taken as the same configuration.
SAME_BRANCH = 0.01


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
    solutions = _solutions(plant, baxter, side, X_WE, q_seed, position_tol, angle_tol, guesses, first=True)
    if not solutions:
        raise field_error(UnreachableGoalError, "X_WE", np.round(X_WE.translation(), 4).tolist(),
                          f"no {side}-arm configuration within joint limits reaches this pose")
    return solutions[0]


def _solutions(plant, baxter, side: str, X_WE: RigidTransform, q_seed: np.ndarray, position_tol: float,
               angle_tol: float, guesses: Sequence[np.ndarray], first: bool) -> list[np.ndarray]:
    """The arm angles reaching ``X_WE`` from ``q_seed``'s arm angles and from each guess, nearest
    ``q_seed`` first; with ``first``, only the seed's own solution when it solves."""
    prog, q, arm = _pose_program(plant, baxter, side, X_WE, q_seed, position_tol, angle_tol)
    solutions = []
    for k, guess in enumerate([q_seed[arm], *guesses]):
        start = q_seed.copy()
        start[arm] = guess
        result = Solve(prog, start)
        if result.is_success():
            solutions.append(result.GetSolution(q)[arm])
            if k == 0 and first:
                break  # the seed itself solves: its local answer, as without guesses
    return sorted(solutions, key=lambda sol: float(np.linalg.norm(sol - q_seed[arm])))


def _pose_program(plant, baxter, side: str, X_WE: RigidTransform, q_seed: np.ndarray,
                  position_tol: float, angle_tol: float):
    """The IK program ``(prog, q, arm indices)``: arm ``side``'s endpoint at ``X_WE`` within joint
    limits, the other joints held at ``q_seed``'s values, the cost the distance to ``q_seed``."""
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
    return prog, q, arm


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


def approach_arm_ik(station, side: str, X_WE: RigidTransform, q_seed: np.ndarray | None = None,
                    steps: int = APPROACH_STEPS, position_tol: float = 1e-4, angle_tol: float = 1e-3) -> np.ndarray:
    """The 7 angles of arm ``side`` at ``X_WE`` reached from ``q_seed`` by a continuous motion.

    The endpoint moves from its pose at ``q_seed`` to ``X_WE`` on a straight line, its orientation
    on the geodesic, in ``steps`` local solves, each from the last one's angles.  A solve from
    farther guesses can land in another branch (e.g. the shoulder raised past vertical and the
    elbow folded) from which the arm cannot follow the motion that starts there; this path stays
    in ``q_seed``'s branch (decisions: "A start is reached from the initial configuration").
    ``station``, ``side`` and ``X_WE`` as in :func:`solve_arm_ik`; ``q_seed`` is Baxter's full q
    where the motion starts (default: the initial configuration; the other joints keep its
    values); the tolerances hold at every pose on the path.  Raises :class:`UnreachableGoalError`
    when a pose on the path has no configuration within the joint limits near the last one.
    """
    plant, baxter = station.controller_plant, station.controller_baxter
    q_seed = station.q0 if q_seed is None else np.asarray(q_seed, dtype=float)
    X_start = station.initial_endpoint_pose(side, q_seed)
    p0, R0 = X_start.translation(), X_start.rotation()
    turn = R0.inverse().multiply(X_WE.rotation()).ToAngleAxis()
    q = q_seed.copy()
    for k in range(1, steps + 1):
        a = k / steps
        X = RigidTransform(R0.multiply(RotationMatrix(AngleAxis(a * turn.angle(), turn.axis()))),
                           p0 + a * (X_WE.translation() - p0))
        prog, q_var, _ = _pose_program(plant, baxter, side, X, q, position_tol, angle_tol)
        result = Solve(prog, q)  # the configuration nearest the last one: each step a small motion
        if not result.is_success():
            raise field_error(UnreachableGoalError, "X_WE", np.round(X_WE.translation(), 4).tolist(),
                              f"the {side} arm loses the path to this pose at {100 * a:.0f} % of the way from its "
                              "configuration: no configuration within the joint limits continues it")
        q = result.GetSolution(q_var)
    # at the goal, the configuration nearest the seed's from there; the single solve from the seed
    # gives the same one, up to the solver's tolerance, when it lands in this branch: its answer then
    arm = baxter.arm_position_indices(side)
    prog, q_var, _ = _pose_program(plant, baxter, side, X_WE, q_seed, position_tol, angle_tol)
    result = Solve(prog, q)
    if result.is_success():
        q = result.GetSolution(q_var)
    result = Solve(prog, q_seed)
    if result.is_success() and np.abs(result.GetSolution(q_var)[arm] - q[arm]).max() < SAME_BRANCH:
        q = result.GetSolution(q_var)
    return q[arm].copy()


def connected_arm_ik(station, side: str, X_WE: RigidTransform, q_seed: np.ndarray | None = None,
                     guesses: Sequence[np.ndarray] = (), steps: int = APPROACH_STEPS) -> np.ndarray:
    """The 7 angles of arm ``side`` at ``X_WE`` in a configuration connected to ``q_seed``'s.

    :func:`approach_arm_ik`'s answer; when its path is lost, the solutions from ``q_seed`` and the
    ``guesses`` (nearest ``q_seed`` first) from which the same path back to ``q_seed``'s endpoint
    pose can be followed: the arm can move from there into the workspace it started in.  A
    configuration that cannot (e.g. the shoulder raised past vertical, the elbow folded at its
    limit) is no start for a motion (decisions: "A start is reached from the initial configuration").
    Parameters as :func:`approach_arm_ik`; raises :class:`UnreachableGoalError` when no
    configuration qualifies.
    """
    q_seed = station.q0 if q_seed is None else np.asarray(q_seed, dtype=float)
    try:
        return approach_arm_ik(station, side, X_WE, q_seed, steps)
    except UnreachableGoalError as exc:
        lost = exc
    plant, baxter = station.controller_plant, station.controller_baxter
    arm = baxter.arm_position_indices(side)
    X_seed = station.initial_endpoint_pose(side, q_seed)
    tried: list[np.ndarray] = []
    for q_arm in _solutions(plant, baxter, side, X_WE, q_seed, 1e-4, 1e-3, guesses, first=False):
        if any(np.abs(q_arm - other).max() < SAME_BRANCH for other in tried):
            continue
        tried.append(q_arm)
        q = q_seed.copy()
        q[arm] = q_arm
        try:
            approach_arm_ik(station, side, X_seed, q, steps)
        except UnreachableGoalError:
            continue
        return q_arm
    raise field_error(UnreachableGoalError, "X_WE", np.round(X_WE.translation(), 4).tolist(),
                      f"{lost.args[0].split(': ', 1)[-1]}; no configuration reaching it returns to the "
                      "initial pose either") from None
