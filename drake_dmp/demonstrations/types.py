"""The :class:`Demonstration` type: a validated :class:`~drake_dmp.dmp.trajectory.PoseTrajectory`.

A demonstration is what a DMP learns from (thesis 2.1.3, "input system"): times ``t`` in
seconds, positions ``p_WE(t)`` of some of the axes ``x, y, z`` and orientations ``R_WE(t)``.
Everything is validated once, at construction, so the learner never sees NaN, repeated times
or matrices that are not rotations; each failure is a :class:`~drake_dmp.errors.DemonstrationError`
naming the field (and the sample index) and the offending value.
"""

from __future__ import annotations

import numpy as np

from ..dmp import rotations
from ..dmp.trajectory import AXES, PoseTrajectory
from ..errors import DemonstrationError, field_error

MIN_SAMPLES = 3


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float, copy=True)
    a.setflags(write=False)
    return a


def _check_times(t) -> np.ndarray:
    t = Demonstration._numbers(t, "t")
    if t.ndim != 1:
        raise field_error(DemonstrationError, "t", t.shape, "times must be a 1-D array")
    if t.size < MIN_SAMPLES:
        raise field_error(DemonstrationError, "t", t.size,
                          f"a demonstration needs at least {MIN_SAMPLES} samples")
    Demonstration._check_finite(t, "t")
    steps = np.diff(t)
    bad = np.flatnonzero(steps <= 0.0)
    if bad.size:
        i = int(bad[0]) + 1
        kind = "duplicate" if steps[bad[0]] == 0.0 else "decreasing"
        raise field_error(DemonstrationError, f"t[{i}]", float(t[i]),
                          f"times must increase strictly ({kind}: t[{i - 1}]={float(t[i - 1])!r})")
    return t


def _check_columns(columns, d: int) -> tuple[str, ...]:
    if columns is None:
        if not 1 <= d <= len(AXES):
            raise field_error(DemonstrationError, "positions", f"{d} columns",
                              "positions need 1 to 3 columns (x, y, z)")
        return AXES[:d]
    if isinstance(columns, str):
        columns = tuple(c.strip() for c in columns.split(","))
    columns = tuple(str(c) for c in columns)
    for c in columns:
        if c not in AXES:
            raise field_error(DemonstrationError, "position_columns", c,
                              "unknown position column; expected a subset of x, y, z")
    if not columns:
        raise field_error(DemonstrationError, "position_columns", columns, "must not be empty")
    order = [AXES.index(c) for c in columns]
    if order != sorted(set(order)):
        raise field_error(DemonstrationError, "position_columns", ",".join(columns),
                          "columns must be distinct and in the order x, y, z")
    if len(columns) != d:
        raise field_error(DemonstrationError, "position_columns", ",".join(columns),
                          f"names {len(columns)} columns but positions have {d}")
    return columns


class Demonstration(PoseTrajectory):
    """A demonstrated movement: a :class:`PoseTrajectory` validated once and read-only afterwards.

    Parameters
    ----------
    t : array_like, shape (T,)
        Strictly increasing times [s], at least 3.
    positions : array_like, shape (T, D), optional
        Positions ``p_WE`` [m] of the columns ``position_columns``.
    orientations : array_like, shape (T, 3, 3), optional
        Rotation matrices ``R_WE`` (:meth:`from_quaternions` and :meth:`from_euler_zyx` take
        the other forms).  At least one of ``positions`` and ``orientations`` is needed.
    position_columns : sequence of str or str, optional
        A non-empty ordered subset of ``("x", "y", "z")`` (default: the first D).
    name : str
        A label for reports.
    velocities, accelerations, angular_velocities : array_like, optional
        Known rates, as in :class:`PoseTrajectory` (finite); derived from the samples otherwise.

    Raises
    ------
    DemonstrationError
        Naming the field (and the sample index) and the offending value.
    """

    _error = DemonstrationError

    def __init__(self, t, positions=None, orientations=None, position_columns=None, name: str = "", **rates):
        t = _check_times(t)
        n = t.size
        if positions is None and orientations is None:
            raise field_error(DemonstrationError, "positions", None,
                              "a demonstration needs positions, orientations or both")
        columns = None
        if positions is not None:
            p = self._numbers(positions, "positions")
            if p.ndim == 1:
                p = p[:, None]
            if p.ndim != 2:
                raise field_error(DemonstrationError, "positions", p.shape, "must be (T, D)")
            if p.shape[0] != n:
                raise field_error(DemonstrationError, "positions", f"{p.shape[0]} rows",
                                  f"length differs from t ({n} samples)")
            self._check_finite(p, "positions")
            columns = _check_columns(position_columns, p.shape[1])
            positions = p.copy()
        elif position_columns is not None:
            raise field_error(DemonstrationError, "position_columns", position_columns,
                              "given without positions")
        if orientations is not None:
            r = self._numbers(orientations, "orientations")
            if r.ndim != 3 or r.shape[1:] != (3, 3):
                raise field_error(DemonstrationError, "orientations", r.shape, "must be (T, 3, 3)")
            if r.shape[0] != n:
                raise field_error(DemonstrationError, "orientations", f"{r.shape[0]} matrices",
                                  f"length differs from t ({n} samples)")
            orientations = rotations.check_rotations(r, "orientations").copy()
        for field, value in rates.items():
            if value is not None:
                rates[field] = self._numbers(value, field).copy()
                self._check_finite(rates[field], field)
        super().__init__(t.copy(), positions, orientations, columns, name, **rates)

    def _assign(self, field: str, value) -> None:
        raise AttributeError(f"a Demonstration is read-only ({field} is set at construction)")
