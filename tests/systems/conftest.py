"""Models for the Drake-systems tests: hand-made ones with random weights, and fits of the thesis demos."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_dmp.dmp.model import Basis, DmpModel, Gains, OrientationDmp, TranslationDmp


def _random_model(seed: int = 0, duration: float = 1.0, n_basis: int = 15, kind: str = "matrix",
                 weight_scale: float = 20.0) -> DmpModel:
    """A model with random weights (translation 3-D + orientation), as a fit could produce."""
    rng = np.random.default_rng(seed)
    gains = Gains()
    basis = Basis.make(n_basis, gains.alpha_x, 5.0)
    translation = TranslationDmp(("x", "y", "z"), gains, basis, rng.normal(size=(n_basis, 3)) * weight_scale,
                                 rng.normal(size=3), rng.normal(size=3), "per_axis", np.zeros(3, bool))
    r0 = Rotation.from_rotvec(rng.normal(size=3)).as_matrix()
    rg = Rotation.from_rotvec(rng.normal(size=3) * 0.6).as_matrix() @ r0
    orientation = OrientationDmp(kind, gains, basis, rng.normal(size=(n_basis, 3)) * weight_scale / 4,
                                 r0, rg, "per_axis", np.zeros(3, bool))
    return DmpModel(duration, 5.0, 51, translation, orientation)


@pytest.fixture(scope="session")
def random_model():
    """``random_model(seed, duration=..., n_basis=..., kind=...)``: see :func:`_random_model`."""
    return _random_model


@pytest.fixture(scope="session")
def pose_demo():
    """The thesis's 'nonlinear' position and 'euler_nonlinear' orientation demos (3.1.1), joined."""
    from drake_dmp.demonstrations.thesis import thesis_demo
    from drake_dmp.demonstrations.types import Demonstration

    position = thesis_demo("nonlinear", n_samples=200)
    orientation = thesis_demo("euler_nonlinear", n_samples=200)
    return Demonstration(position.t, position.positions, orientation.orientations, position.position_columns)


@pytest.fixture(scope="session")
def fitted(pose_demo):
    """``fitted(kind, preset)``: a fit of the pose demo, cached per session."""
    import drake_dmp

    cache = {}

    def get(kind: str = "matrix", preset: str = "default"):
        if (kind, preset) not in cache:
            cache[kind, preset] = drake_dmp.fit(pose_demo, n_basis=50, rotation_basis=50,
                                                orientation=kind, preset=preset)
        return cache[kind, preset]

    return get
