"""The :class:`Demonstration` type: sampled positions and/or orientations over time.

A demonstration is what a DMP learns from (thesis 2.1.3, "input system"): times ``t`` in
seconds, positions ``p_WE(t)`` of some of the axes ``x, y, z`` and orientations ``R_WE(t)``.
Everything is validated once, at construction, so the learner never sees NaN, repeated times
or matrices that are not rotations; each failure is a :class:`~drake_dmp.errors.DemonstrationError`
naming the field (and the sample index) and the offending value.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from ..dmp import rotations
from ..errors import DemonstrationError, ParameterError, field_error

AXES = ("x", "y", "z")
MIN_SAMPLES = 3


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float, copy=True)
    a.setflags(write=False)
    return a


def _check_finite(a: np.ndarray, field: str) -> None:
    bad = np.argwhere(~np.isfinite(a))
    if bad.size:
        idx = tuple(int(i) for i in bad[0])
        where = ",".join(str(i) for i in idx)
        raise field_error(DemonstrationError, f"{field}[{where}]", float(a[idx]),
                          "values must be finite (no NaN/inf)")


def _as_float(a, field: str) -> np.ndarray:
    try:
        return np.asarray(a, dtype=float)
    except (TypeError, ValueError) as exc:
        raise field_error(DemonstrationError, field, a, f"must be an array of numbers ({exc})") from None


def _check_times(t) -> np.ndarray:
    t = _as_float(t, "t")
    if t.ndim != 1:
        raise field_error(DemonstrationError, "t", t.shape, "times must be a 1-D array")
    if t.size < MIN_SAMPLES:
        raise field_error(DemonstrationError, "t", t.size,
                          f"a demonstration needs at least {MIN_SAMPLES} samples")
    _check_finite(t, "t")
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


class Demonstration:
    """A demonstrated movement, validated once and read-only afterwards.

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

    Raises
    ------
    DemonstrationError
        Naming the field (and the sample index) and the offending value.
    """

    __slots__ = ("_columns", "_orientations", "_positions", "_t", "name")

    def __init__(self, t, positions=None, orientations=None, position_columns=None, name: str = ""):
        t = _check_times(t)
        n = t.size
        if positions is None and orientations is None:
            raise field_error(DemonstrationError, "positions", None,
                              "a demonstration needs positions, orientations or both")
        columns: tuple[str, ...] = ()
        if positions is not None:
            p = _as_float(positions, "positions")
            if p.ndim == 1:
                p = p[:, None]
            if p.ndim != 2:
                raise field_error(DemonstrationError, "positions", p.shape, "must be (T, D)")
            if p.shape[0] != n:
                raise field_error(DemonstrationError, "positions", f"{p.shape[0]} rows",
                                  f"length differs from t ({n} samples)")
            _check_finite(p, "positions")
            columns = _check_columns(position_columns, p.shape[1])
            positions = _frozen(p)
        elif position_columns is not None:
            raise field_error(DemonstrationError, "position_columns", position_columns,
                              "given without positions")
        if orientations is not None:
            r = _as_float(orientations, "orientations")
            if r.ndim != 3 or r.shape[1:] != (3, 3):
                raise field_error(DemonstrationError, "orientations", r.shape, "must be (T, 3, 3)")
            if r.shape[0] != n:
                raise field_error(DemonstrationError, "orientations", f"{r.shape[0]} matrices",
                                  f"length differs from t ({n} samples)")
            orientations = _frozen(rotations.check_rotations(r, "orientations"))
        self._t = _frozen(t)
        self._positions = positions
        self._orientations = orientations
        self._columns = columns
        self.name = str(name)

    # --- constructors ---------------------------------------------------------------------
    @classmethod
    def from_quaternions(cls, t, positions=None, quaternions=None, position_columns=None, name=""):
        """Orientations given as unit quaternions ``(w, x, y, z)`` (normalised; zero norm is an error)."""
        r = None
        if quaternions is not None:
            q = _as_float(quaternions, "quaternions")
            if q.ndim != 2:
                raise field_error(DemonstrationError, "quaternions", q.shape, "must be (T, 4)")
            r = rotations.quat_to_matrix(rotations.check_quaternions(q, "quaternions"))
        return cls(t, positions, r, position_columns, name)

    @classmethod
    def from_euler_zyx(cls, t, positions=None, angles=None, position_columns=None, name=""):
        """Orientations given as Euler ZYX angles ``(alpha, beta, gamma)``, ``R = Rz Ry Rx`` (A.5)."""
        r = None
        if angles is not None:
            a = _as_float(angles, "angles")
            if a.ndim != 2 or a.shape[1] != 3:
                raise field_error(DemonstrationError, "angles", a.shape, "must be (T, 3)")
            _check_finite(a, "angles")
            r = Rotation.from_euler("ZYX", a).as_matrix()
        return cls(t, positions, r, position_columns, name)

    # --- data -----------------------------------------------------------------------------
    @property
    def t(self) -> np.ndarray:
        return self._t

    @property
    def positions(self) -> np.ndarray | None:
        return self._positions

    @property
    def orientations(self) -> np.ndarray | None:
        return self._orientations

    @property
    def position_columns(self) -> tuple[str, ...]:
        return self._columns

    @property
    def n_samples(self) -> int:
        return int(self._t.size)

    @property
    def duration(self) -> float:
        return float(self._t[-1] - self._t[0])

    @property
    def quaternions(self) -> np.ndarray | None:
        """``(T, 4)`` unit quaternions ``(w, x, y, z)`` with continuous signs (``q_i . q_{i-1} >= 0``)."""
        if self._orientations is None:
            return None
        return rotations.quaternion_path(self._orientations)

    @property
    def euler_zyx(self) -> np.ndarray | None:
        """``(T, 3)`` Euler ZYX angles (A.7-A.9), each unwrapped over time."""
        if self._orientations is None:
            return None
        return rotations.euler_zyx_path(self._orientations)

    # --- derived --------------------------------------------------------------------------
    def resampled(self, n_samples: int | None = None, dt: float | None = None) -> Demonstration:
        """The same movement on a uniform time grid from ``t[0]`` to ``t[-1]``.

        Positions by a cubic spline (``scipy.interpolate.CubicSpline``, not-a-knot), orientations
        by spherical linear interpolation (``scipy.spatial.transform.Slerp``), which stays on SO(3).
        Give ``n_samples`` or ``dt`` (rounded to the nearest count covering the duration); neither
        keeps the current count.
        """
        from scipy.interpolate import CubicSpline
        from scipy.spatial.transform import Rotation, Slerp

        if n_samples is not None and dt is not None:
            raise ParameterError(f"n_samples={n_samples}, dt={dt}: give one of them, not both")
        if dt is not None:
            if not np.isfinite(dt) or dt <= 0:
                raise field_error(ParameterError, "dt", dt, "must be positive")
            n_samples = round(self.duration / dt) + 1
        n = self.n_samples if n_samples is None else n_samples
        if int(n) != n or n < MIN_SAMPLES:
            raise field_error(ParameterError, "n_samples", n_samples, f"must be an integer >= {MIN_SAMPLES}")
        t_new = np.linspace(self._t[0], self._t[-1], int(n))
        p = None if self._positions is None else CubicSpline(self._t, self._positions, axis=0)(t_new)
        r = None
        if self._orientations is not None:
            r = Slerp(self._t, Rotation.from_matrix(self._orientations))(t_new).as_matrix()
        return Demonstration(t_new, p, r, self._columns or None, self.name)

    def velocities(self, smooth: float | None = None) -> np.ndarray:
        """``(T, D)`` position velocities; ``smooth`` is a Savitzky-Golay window in seconds."""
        return self._position_derivative(1, smooth)

    def accelerations(self, smooth: float | None = None) -> np.ndarray:
        """``(T, D)`` position accelerations; ``smooth`` as in :meth:`velocities`."""
        return self._position_derivative(2, smooth)

    def angular_velocities(self, smooth: float | None = None) -> np.ndarray:
        """``(T, 3)`` angular velocities ``w_WE`` in the world frame, with ``dR/dt = [w]x R``."""
        from ..dmp import derivatives

        if self._orientations is None:
            raise field_error(DemonstrationError, "orientations", None, "this demonstration has none")
        return derivatives.angular_velocity(self._t, self._orientations, smooth=smooth)[0]

    def _position_derivative(self, order: int, smooth: float | None) -> np.ndarray:
        from ..dmp import derivatives

        if self._positions is None:
            raise field_error(DemonstrationError, "positions", None, "this demonstration has none")
        return derivatives.time_derivatives(self._t, self._positions, smooth=smooth)[order - 1]

    def __len__(self) -> int:
        return self.n_samples

    def __repr__(self) -> str:
        parts = [f"{self.n_samples} samples over {self.duration:.3g} s"]
        if self._positions is not None:
            parts.append("positions " + ",".join(self._columns))
        if self._orientations is not None:
            parts.append("orientations")
        label = f" {self.name!r}" if self.name else ""
        return f"Demonstration{label}({'; '.join(parts)})"
