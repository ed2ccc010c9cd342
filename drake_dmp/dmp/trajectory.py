"""The one sampled pose-trajectory type: times, positions and/or orientations.

Demonstrations (:class:`drake_dmp.demonstrations.Demonstration` validates on top), rollouts of a
learned model, the station's logged endpoint and cube motions and the task figures all hold a
:class:`PoseTrajectory`.  Rates a source knows (a rollout integrates them) are kept; the others
are derived from the samples with the learner's differences (:mod:`.derivatives`), so a figure, a
log and the learner's targets use one formula.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError, field_error
from . import derivatives, rotations

AXES = ("x", "y", "z")

_RATES = ("velocities", "accelerations", "angular_velocities")


def read_only(a) -> np.ndarray | None:
    """A read-only float view of ``a`` (no copy when ``a`` is a float array; ``None`` stays)."""
    if a is None:
        return None
    a = np.asarray(a, dtype=float).view()
    a.setflags(write=False)
    return a


class PoseTrajectory:
    """A sampled motion of one frame: times, positions ``p_W`` and/or orientations ``R_W``.

    Parameters
    ----------
    t : array_like, shape (T,)
        Times [s], increasing.
    positions : array_like, shape (T, D), optional
        Positions of the columns ``position_columns`` (m for the robot's frames).
    orientations : array_like, shape (T, 3, 3), optional
        Rotation matrices.
    position_columns : sequence of str, optional
        Names of the position columns, a subset of ``("x", "y", "z")`` (default: the first D).
    name : str
        A label for reports.
    velocities, accelerations : array_like, shape (T, D), optional
        Known position rates; derived from ``positions`` when not given.
    angular_velocities : array_like, shape (T, 3), optional
        Known world-frame angular velocities [rad/s], ``dR/dt = [w]x R``; derived when not given.

    Notes
    -----
    Arrays are stored read-only.  A sampler may set a known quantity after construction
    (``traj.positions = p``); it is checked against ``t`` like the constructor's arguments.
    """

    def __init__(self, t, positions=None, orientations=None, position_columns=None, name: str = "", *,
                 velocities=None, accelerations=None, angular_velocities=None):
        self._t = read_only(t)
        if self._t.ndim != 1:
            raise field_error(ParameterError, "t", self._t.shape, "times must be a 1-D array")
        self._columns = () if position_columns is None else tuple(position_columns)
        self._positions = self._orientations = None
        self._velocities = self._accelerations = self._angular_velocities = None
        self.name = str(name)
        for field, value in (("positions", positions), ("orientations", orientations),
                             ("velocities", velocities), ("accelerations", accelerations),
                             ("angular_velocities", angular_velocities)):
            if value is not None:
                self._store(field, value)

    def _assign(self, field: str, value) -> None:
        """An assignment after construction (``traj.positions = p``)."""
        if field == "position_columns":
            self._columns = tuple(value)
        else:
            self._store(field, value)

    def _store(self, field: str, value) -> None:
        """Keep ``value`` as ``field`` after the shape checks every trajectory gets."""
        a = None if value is None else read_only(value)
        if a is not None:
            if field == "positions" and a.ndim == 1:
                a = a[:, None]
            shape = {"orientations": (3, 3), "angular_velocities": (3,)}.get(field)
            if len(a) != len(self._t) or (a.ndim != 2 if shape is None else a.shape[1:] != shape):
                tail = "D" if shape is None else ", ".join(map(str, shape))
                raise field_error(self._error, field, a.shape, f"must be ({len(self._t)}, {tail})")
            if field == "positions" and not self._columns:
                self._columns = AXES[:a.shape[1]]
            elif field == "positions" and len(self._columns) != a.shape[1]:
                raise field_error(self._error, "positions", f"{a.shape[1]} columns",
                                  f"position_columns names {len(self._columns)}")
        setattr(self, "_" + field, a)

    # --- samples --------------------------------------------------------------------------
    @property
    def t(self) -> np.ndarray:
        """``(T,)`` times [s]."""
        return self._t

    @property
    def positions(self) -> np.ndarray | None:
        """``(T, D)`` positions of :attr:`position_columns`, or ``None``."""
        return self._positions

    @positions.setter
    def positions(self, value) -> None:
        self._assign("positions", value)

    @property
    def orientations(self) -> np.ndarray | None:
        """``(T, 3, 3)`` rotation matrices, or ``None``."""
        return self._orientations

    @orientations.setter
    def orientations(self, value) -> None:
        self._assign("orientations", value)

    @property
    def position_columns(self) -> tuple[str, ...]:
        """The axes the position columns hold, e.g. ``("x", "z")``."""
        return self._columns

    @position_columns.setter
    def position_columns(self, value) -> None:
        self._assign("position_columns", value)

    @property
    def n_samples(self) -> int:
        return int(self._t.size)

    @property
    def duration(self) -> float:
        return float(self._t[-1] - self._t[0])

    def __len__(self) -> int:
        return self.n_samples

    # --- rates: known, else derived -------------------------------------------------------
    @property
    def velocities(self) -> np.ndarray | None:
        """``(T, D)`` position velocities: the known ones, else central differences."""
        if self._velocities is None and self._positions is not None:
            return derivatives.time_derivatives(self._t, self._positions)[0]
        return self._velocities

    @velocities.setter
    def velocities(self, value) -> None:
        self._assign("velocities", value)

    @property
    def accelerations(self) -> np.ndarray | None:
        """``(T, D)`` position accelerations: the known ones, else differences of the velocities."""
        if self._accelerations is None and self._positions is not None:
            return derivatives.time_derivatives(self._t, self._positions)[1]
        return self._accelerations

    @accelerations.setter
    def accelerations(self, value) -> None:
        self._assign("accelerations", value)

    @property
    def angular_velocities(self) -> np.ndarray | None:
        """``(T, 3)`` world-frame angular velocities: the known ones, else from successive rotations."""
        if self._angular_velocities is None and self._orientations is not None:
            return derivatives.angular_velocity(self._t, self._orientations)[0]
        return self._angular_velocities

    @angular_velocities.setter
    def angular_velocities(self, value) -> None:
        self._assign("angular_velocities", value)

    def differentiated(self, smooth: float | None = None) -> PoseTrajectory:
        """The same samples with all rates estimated from them (:mod:`.derivatives`).

        Parameters
        ----------
        smooth : float, optional
            A Savitzky-Golay window [s] applied before each difference (for spiky recordings).

        Returns
        -------
        PoseTrajectory
            Of this trajectory's class, with ``velocities``, ``accelerations`` and
            ``angular_velocities`` set where positions / orientations exist.
        """
        rates = {}
        if self._positions is not None:
            rates["velocities"], rates["accelerations"] = derivatives.time_derivatives(
                self._t, self._positions, smooth=smooth)
        if self._orientations is not None:
            rates["angular_velocities"] = derivatives.angular_velocity(
                self._t, self._orientations, smooth=smooth)[0]
        return self._like(self._t, self._positions, self._orientations, **rates)

    # --- other forms of the orientations --------------------------------------------------
    @property
    def quaternions(self) -> np.ndarray | None:
        """``(T, 4)`` unit quaternions ``(w, x, y, z)`` with continuous signs (``q_i . q_{i-1} >= 0``)."""
        return None if self._orientations is None else rotations.quaternion_path(self._orientations)

    @property
    def euler_zyx(self) -> np.ndarray | None:
        """``(T, 3)`` Euler ZYX angles ``(alpha, beta, gamma)`` [rad] (A.7-A.9), each unwrapped over time."""
        return None if self._orientations is None else rotations.euler_zyx_path(self._orientations)

    @property
    def poses(self) -> np.ndarray | None:
        """``(T, 4, 4)`` homogeneous transforms (positions ``x, y, z`` and orientations), or ``None``."""
        if self._positions is None or self._orientations is None:
            return None
        if self._columns != AXES:
            raise field_error(ParameterError, "position_columns", ",".join(self._columns),
                              "poses need the positions x, y, z")
        X = np.zeros((self.n_samples, 4, 4))
        X[:, :3, :3], X[:, :3, 3], X[:, 3, 3] = self._orientations, self._positions, 1.0
        return X

    # --- other constructors ---------------------------------------------------------------
    @classmethod
    def from_poses(cls, t, poses, name: str = "") -> PoseTrajectory:
        """From ``(T, 4, 4)`` homogeneous transforms."""
        X = np.asarray(poses, dtype=float)
        return cls(t, X[:, :3, 3], X[:, :3, :3], name=name)

    @classmethod
    def from_quaternions(cls, t, positions=None, quaternions=None, position_columns=None, name=""):
        """Orientations given as unit quaternions ``(w, x, y, z)`` (normalised; zero norm is an error)."""
        r = None
        if quaternions is not None:
            q = cls._numbers(quaternions, "quaternions")
            if q.ndim != 2:
                raise field_error(cls._error, "quaternions", q.shape, "must be (T, 4)")
            r = rotations.quat_to_matrix(rotations.check_quaternions(q, "quaternions"))
        return cls(t, positions, r, position_columns, name)

    @classmethod
    def from_euler_zyx(cls, t, positions=None, angles=None, position_columns=None, name=""):
        """Orientations given as Euler ZYX angles ``(alpha, beta, gamma)``, ``R = Rz Ry Rx`` (A.5)."""
        r = None
        if angles is not None:
            a = cls._numbers(angles, "angles")
            if a.ndim != 2 or a.shape[1] != 3:
                raise field_error(cls._error, "angles", a.shape, "must be (T, 3)")
            cls._check_finite(a, "angles")
            from scipy.spatial.transform import Rotation  # on first use (decisions: start-up)

            r = Rotation.from_euler("ZYX", a).as_matrix()
        return cls(t, positions, r, position_columns, name)

    _error = ParameterError  # the error type of this class's input checks

    @classmethod
    def _numbers(cls, a, field: str) -> np.ndarray:
        """``a`` as a float array (the class's error naming ``field`` when it is not numbers)."""
        try:
            return np.asarray(a, dtype=float)
        except (TypeError, ValueError) as exc:
            raise field_error(cls._error, field, a, f"must be an array of numbers ({exc})") from None

    @classmethod
    def _check_finite(cls, a: np.ndarray, field: str) -> None:
        """The class's error naming the first non-finite entry of ``a`` (``field[i,j]``)."""
        bad = np.argwhere(~np.isfinite(a))
        if bad.size:
            idx = tuple(int(i) for i in bad[0])
            raise field_error(cls._error, f"{field}[{','.join(map(str, idx))}]", float(a[idx]),
                              "values must be finite (no NaN/inf)")

    # --- other time grids -----------------------------------------------------------------
    def resampled(self, n_samples: int | None = None, dt: float | None = None) -> PoseTrajectory:
        """The same movement on a uniform time grid from ``t[0]`` to ``t[-1]``.

        Positions by a cubic spline (``scipy.interpolate.CubicSpline``, not-a-knot), orientations
        by spherical linear interpolation (``scipy.spatial.transform.Slerp``), which stays on SO(3);
        the rates are derived again on the new grid.

        Parameters
        ----------
        n_samples : int, optional
            The new count (at least 3).
        dt : float, optional
            The new step [s], rounded to the nearest count covering the duration.  Neither keeps
            the current count.

        Returns
        -------
        PoseTrajectory
            Of this trajectory's class, with the same first and last times.
        """
        if n_samples is not None and dt is not None:
            raise ParameterError(f"n_samples={n_samples}, dt={dt}: give one of them, not both")
        if dt is not None:
            if not np.isfinite(dt) or dt <= 0:
                raise field_error(ParameterError, "dt", dt, "must be positive")
            n_samples = round(self.duration / dt) + 1
        n = self.n_samples if n_samples is None else n_samples
        if int(n) != n or n < 3:
            raise field_error(ParameterError, "n_samples", n_samples, "must be an integer >= 3")
        from scipy.interpolate import CubicSpline  # on first use (decisions: start-up)
        from scipy.spatial.transform import Rotation, Slerp

        t_new = np.linspace(self._t[0], self._t[-1], int(n))
        p = None if self._positions is None else CubicSpline(self._t, self._positions, axis=0)(t_new)
        r = None
        if self._orientations is not None:
            r = Slerp(self._t, Rotation.from_matrix(self._orientations))(t_new).as_matrix()
        return self._like(t_new, p, r)

    def decimated(self, dt: float) -> PoseTrajectory:
        """Every sample nearest a step ``dt`` from ``t[0]``, without interpolation (a log at the
        thesis's 50 ms): the first sample at or after each grid time, timed on the grid."""
        ts = np.arange(self._t[0], self._t[-1] + 1e-9, dt)
        k = np.clip(np.searchsorted(self._t, ts - 1e-9), 0, self.n_samples - 1)
        return self._like(ts, None if self._positions is None else self._positions[k],
                          None if self._orientations is None else self._orientations[k])

    def _like(self, t, positions, orientations, **rates) -> PoseTrajectory:
        """A trajectory of this class with this one's columns and name."""
        return type(self)(t, positions, orientations, self._columns if positions is not None else None,
                          self.name, **rates)

    def __repr__(self) -> str:
        parts = [f"{self.n_samples} samples over {self.duration:.3g} s" if self.n_samples else "no samples"]
        if self._positions is not None:
            parts.append("positions " + ",".join(self._columns))
        if self._orientations is not None:
            parts.append("orientations")
        known = [f for f in _RATES if getattr(self, "_" + f) is not None]
        if known:
            parts.append("known " + ", ".join(known))
        label = f" {self.name!r}" if self.name else ""
        return f"{type(self).__name__}{label}({'; '.join(parts)})"
