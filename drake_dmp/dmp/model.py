"""The learned model: a translation and/or an orientation primitive on one time base.

``model.rollout(...)`` regenerates the motion (:mod:`.rollout`); ``model.save(path)`` and
:func:`load` write and read the versioned JSON file (:mod:`.model_file`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

from . import model_file
from .primitives import (  # noqa: F401 (the model's parts, importable from here too)
    ORIENTATION_KINDS,
    QUATERNION_KINDS,
    Basis,
    Gains,
    OrientationDmp,
    TranslationDmp,
)
from .rollout import Movement, RolloutOptions, Trajectory, rollout


@dataclass(eq=False)  # holds arrays: compare with to_dict() or numpy
class DmpModel:
    """A learned DMP: translation and/or orientation parts sharing one time base.

    Parameters
    ----------
    duration : float
        The demonstrated duration ``T`` [s].
    phase_horizon : float
        The canonical time ``H`` the duration maps onto (``tau = T / H``, :mod:`.phase`).
    n_samples : int
        The demonstrated sample count (the default of ``rollout(samples=...)``).
    translation : TranslationDmp, optional
        Positions over any number of axes.
    orientation : OrientationDmp, optional
        Orientations; its ``kind`` is one of :data:`ORIENTATION_KINDS`.
    preset, settings, regression
        How the model was fitted (``fit``'s preset, its settings, the weights' regression).
    """

    duration: float
    phase_horizon: float
    n_samples: int
    translation: TranslationDmp | None = None
    orientation: OrientationDmp | None = None
    preset: str = "default"
    settings: dict = field(default_factory=dict)
    regression: str = "lwr"  # .lwr.REGRESSIONS; files without the field: "lwr"

    def rollout(self, start=None, goal=None, start_orientation=None, goal_orientation=None,
                duration=None, samples=None, method=None, options: RolloutOptions | None = None,
                obstacles=None, coupling=None) -> Trajectory:
        """Regenerate the motion; every argument defaults to the demonstration's own value.

        Parameters
        ----------
        start, goal : array_like, optional
            Start and goal positions, one value per translation axis [m].
        start_orientation, goal_orientation : array_like, optional
            A 3x3 rotation matrix or a unit quaternion ``(w, x, y, z)``.
        duration : float, optional
            The movement's duration [s]; the motion is scaled in time.
        samples : int, optional
            Output samples, evenly spaced over ``[0, duration]``.
        method : str, optional
            One of :data:`.rollout.METHODS` (``None``: "exact" translation, "etd" orientation).
        options : RolloutOptions, optional
            Start velocities (default: at rest), substeps, obstacles and coupling gains.
        obstacles : sequence, optional
            Spheres to avoid: :class:`~drake_dmp.dmp.coupling.Sphere` or ``(x, y, z, r)`` in the
            model's units (replaces ``options.obstacles``).
        coupling : str, optional
            The coupling term, one of :data:`~drake_dmp.dmp.coupling.COUPLINGS` (default
            ``"distance"``; replaces ``options.coupling``).

        Returns
        -------
        Trajectory
        """
        if obstacles is not None or coupling is not None:
            options = options or RolloutOptions()
            options = replace(options, obstacles=options.obstacles if obstacles is None else tuple(obstacles),
                              coupling=options.coupling if coupling is None else coupling)
        return rollout(self, Movement(start, goal, start_orientation, goal_orientation, duration, samples),
                       method, options)

    def tau(self, duration: float | None = None) -> float:
        """The temporal scale ``tau = T / H`` of a movement lasting ``duration`` (default: demonstrated)."""
        return float(self.duration if duration is None else duration) / self.phase_horizon

    def to_dict(self) -> dict:
        """The model as the JSON object of :mod:`.model_file`."""
        return model_file.model_to_dict(self)

    @classmethod
    def from_dict(cls, data) -> DmpModel:
        """The model of a JSON object; :class:`~drake_dmp.errors.ModelFileError` names a bad field."""
        return cls(**model_file.model_fields(data))

    def save(self, path) -> Path:
        """Write the model as JSON, atomically.

        Parameters
        ----------
        path : str or Path

        Returns
        -------
        Path
            ``path``.
        """
        return model_file.write_json(self.to_dict(), path)


def load(path) -> DmpModel:
    """Read a model written by :meth:`DmpModel.save`.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    DmpModel

    Raises
    ------
    ModelFileError
        Naming the field when the file is not JSON, is corrupt, incomplete or of another format version.
    """
    return DmpModel.from_dict(model_file.read_json(path))
