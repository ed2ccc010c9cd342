"""A scripted, inexperienced joystick operator (thesis 3.2: "controlled manually by an
inexperienced person", giving "visible spikes" in the data).

The thesis maps the joystick's signal to *differences* of coordinates and Euler angles every time
step of 50 ms.  This module reproduces that signal without a person: the operator steers the
commanded endpoint pose toward a list of waypoints with a saturating stick (speed limit), and

* trembles: a low-pass filtered (Ornstein-Uhlenbeck) jitter on the stick, smaller while in
  contact with a cube (the segments marked ``careful``);
* jerks: with a small probability per step a spike, a one-step jolt of the stick;
* hesitates: it pauses for a random moment at each waypoint before going on, and only moves on
  once it is close enough (it does not aim perfectly: it stops within ``reach_tol``, or the
  waypoint's own ``tol`` where it takes more care, e.g. the end of a push).

Everything is a pure function of the waypoints and a seed (``numpy.random.default_rng``), so the
same seed gives the same demonstration and different seeds give different ones.  The output is
the *commanded* pose every ``dt``; the demonstrator in :mod:`drake_dmp.tasks.demonstrator`
executes it on the station and records the *executed* endpoint pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.math import RollPitchYaw

from ..dmp.rotations import nearest_branch
from ..dmp.so3 import advance_rotation, matrix_to_euler_zyx, rotation_error
from ..errors import ParameterError, field_error

THESIS_STEP = 0.05  # s, the thesis's sampling/simulation step (3.2)


@dataclass(frozen=True)
class Waypoint:
    """A pose the operator steers to: position ``p`` (3,), rotation ``R`` (3, 3)."""

    p: tuple[float, float, float]
    R: tuple[tuple[float, ...], ...]
    careful: bool = False      # in contact: slower, less jitter, no spikes
    gripper: float | None = None  # gripper width to command once this waypoint is reached
    label: str = ""
    tol: float | None = None   # m, "close enough" here (None: the config's ``reach_tol``)

    def __post_init__(self):
        if self.tol is not None and not (np.isfinite(self.tol) and self.tol > 0):
            raise field_error(ParameterError, "waypoint.tol", self.tol, "must be positive")


@dataclass(frozen=True)
class OperatorConfig:
    dt: float = THESIS_STEP
    speed: float = 0.15          # m/s at full stick
    careful_speed: float = 0.04  # m/s in contact
    turn_rate: float = 0.6       # rad/s at full stick
    gain: float = 4.0            # 1/s, stick deflection per metre (or rad) of error / speed
    jitter: float = 0.15         # stick noise (fraction of full deflection)
    jitter_time: float = 0.3     # s, correlation time of the tremor
    spike_prob: float = 0.01     # per step
    spike_size: float = 1.5      # stick deflection of a spike (fraction of full; > 1 overshoots)
    reach_tol: float = 0.004     # m, "close enough" to go on
    turn_tol: float = 0.03       # rad
    pause: tuple[float, float] = (0.1, 0.4)  # s, hesitation at a waypoint (uniform)
    max_time: float = 120.0

    def __post_init__(self):
        for name in ("dt", "speed", "careful_speed", "turn_rate", "gain", "jitter_time", "max_time"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise field_error(ParameterError, f"operator.{name}", v, "must be positive")


@dataclass(frozen=True)
class OperatorSignal:
    """Commanded endpoint poses every ``dt``: ``t (T,)``, ``p (T, 3)``, ``R (T, 3, 3)``."""

    t: np.ndarray
    p: np.ndarray
    R: np.ndarray
    waypoint: np.ndarray   # (T,) index of the waypoint being steered to
    gripper: np.ndarray    # (T,) gripper width command (nan = unchanged)


def drive(start_p, start_R, waypoints: list[Waypoint], seed: int,
          config: OperatorConfig | None = None, start_gripper: float = float("nan")) -> OperatorSignal:
    """Steer from ``(start_p, start_R)`` through ``waypoints``; returns the commanded signal."""
    cfg = config or OperatorConfig()
    rng = np.random.default_rng(seed)
    p = np.asarray(start_p, dtype=float).copy()
    euler = matrix_to_euler_zyx(np.asarray(start_R, dtype=float))
    stick = np.zeros(6)
    a = np.exp(-cfg.dt / cfg.jitter_time)
    ts, ps, rs, wps, grips = [], [], [], [], []

    def emit(t, k, grip):
        """One operator sample at time t: the current position and Euler angles."""
        ts.append(t)
        ps.append(p.copy())
        rs.append(RollPitchYaw(euler[::-1]).ToRotationMatrix().matrix())
        wps.append(k)
        grips.append(grip)

    grip = start_gripper
    t = 0.0
    emit(t, 0, grip)
    for k, wp in enumerate(waypoints):
        goal_p = np.asarray(wp.p, dtype=float)
        goal_R = np.asarray(wp.R, dtype=float)
        speed = cfg.careful_speed if wp.careful else cfg.speed
        jitter = cfg.jitter * (0.3 if wp.careful else 1.0)
        tol = cfg.reach_tol if wp.tol is None else wp.tol
        while True:
            R = RollPitchYaw(euler[::-1]).ToRotationMatrix().matrix()
            e_p = goal_p - p
            e_w = rotation_error(goal_R, R)          # world-frame rotation error
            if np.linalg.norm(e_p) < tol and np.linalg.norm(e_w) < cfg.turn_tol:
                break
            if t > cfg.max_time:
                raise field_error(ParameterError, "operator.max_time", cfg.max_time,
                                  f"waypoint {k} ({wp.label or 'unnamed'}) not reached in time")
            # the stick: proportional, saturated, with tremor and the odd spike
            want = np.concatenate([cfg.gain * e_p / speed, cfg.gain * e_w / cfg.turn_rate])
            n = np.linalg.norm(want[:3])
            if n > 1.0:
                want[:3] /= n
            n = np.linalg.norm(want[3:])
            if n > 1.0:
                want[3:] /= n
            stick = a * stick + np.sqrt(1 - a * a) * jitter * rng.standard_normal(6)
            u = want + stick
            if not wp.careful and rng.random() < cfg.spike_prob:
                u = u + cfg.spike_size * rng.standard_normal(6) / np.sqrt(6)
            dp = speed * u[:3] * cfg.dt
            dw = cfg.turn_rate * u[3:] * cfg.dt
            # the joystick gives differences of coordinates and Euler angles (thesis 3.2);
            # a world-frame rotation increment is converted to Euler increments by composing.
            p = p + dp
            euler = matrix_to_euler_zyx(advance_rotation(R, dw))
            euler = nearest_branch(euler, matrix_to_euler_zyx(R))
            t += cfg.dt
            emit(t, k, grip)
        # hesitate at the waypoint, then act on the gripper if asked
        if wp.gripper is not None:
            grip = float(wp.gripper)
        for _ in range(round(rng.uniform(*cfg.pause) / cfg.dt)):
            t += cfg.dt
            emit(t, k, grip)
    return OperatorSignal(t=np.array(ts), p=np.array(ps), R=np.array(rs), waypoint=np.array(wps),
                          gripper=np.array(grips, dtype=float))
