"""Obstacle coupling terms: accelerations added to the position DMP's transformation system.

Every term is a pure function of the DMP's state ``(y, v)`` (position [m], velocity [m/s]) and
the obstacles, returning the acceleration ``c`` [m/s^2] that is *added* to ``dv/dt`` of
:func:`.dynamics.transformation_acceleration` (``dv/dt = a(y, v, F) + c``).  The numpy rollout
(:mod:`.translation`), the Drake transformation systems (their ``coupling_acceleration`` input)
and the station's obstacle system call these same functions.

* :func:`signed_distance_coupling`: any geometry, from signed distances and their gradients;
* :func:`park_coupling`: dynamic potential field of point obstacles (Park et al. 2008);
* :func:`steering_coupling`: steering angle, 3-D (Hoffmann et al. 2009);
* :func:`volumetric_coupling`: superquadric isopotential, velocity-dependent (Ginesi et al. 2019).

Convergence to the goal is kept the way the papers keep it: every term vanishes at rest
(``v = 0``), so the goal stays the only equilibrium once the forcing has decayed, and every
term is bounded (``max_acceleration``).  :func:`signed_distance_coupling` moreover never does
positive work (``v . c <= 0``): the transformation system's energy
``alpha_y_dot alpha_y |g - y|^2 / (2 tau^2) + |v|^2 / 2`` cannot grow through it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, field_error

COUPLINGS = ("distance", "park", "steering", "volumetric")  # rollout(coupling=...)


@dataclass(frozen=True)
class Sphere:
    """A spherical obstacle: ``center`` (3,) [m] and ``radius`` [m] (> 0)."""

    center: tuple
    radius: float

    def __post_init__(self):
        center = np.asarray(self.center, dtype=float).reshape(-1)
        if center.size != 3 or not np.all(np.isfinite(center)):
            raise field_error(ParameterError, "center", self.center, "must be 3 finite numbers")
        radius = float(self.radius)
        if not (np.isfinite(radius) and radius > 0.0):
            raise field_error(ParameterError, "radius", self.radius, "must be positive and finite")
        object.__setattr__(self, "center", tuple(center.tolist()))
        object.__setattr__(self, "radius", radius)


def sphere_arrays(spheres) -> tuple[np.ndarray, np.ndarray]:
    """``(centers (K, 3), radii (K,))`` of a sequence of :class:`Sphere` (or ``(x, y, z, r)``)."""
    spheres = [s if isinstance(s, Sphere) else Sphere(tuple(s)[:3], tuple(s)[3]) for s in spheres]
    centers = np.array([s.center for s in spheres], dtype=float).reshape(-1, 3)
    return centers, np.array([s.radius for s in spheres], dtype=float)


def sphere_distances(position, centers, radii) -> tuple[np.ndarray, np.ndarray]:
    """Signed distances ``(K,)`` [m] of a point to ``K`` spheres and their unit gradients ``(K, 3)``.

    Parameters
    ----------
    position : array_like, shape (3,)
        The point [m].
    centers : ndarray, shape (K, 3)
    radii : ndarray, shape (K,)

    Returns
    -------
    distance : ndarray, shape (K,)
        ``|p - c| - r``: negative inside.
    gradient : ndarray, shape (K, 3)
        ``(p - c) / |p - c|``, pointing away from each sphere (``+z`` at a centre).
    """
    rel = np.asarray(position, dtype=float) - centers
    norm = np.sqrt(np.einsum("ij,ij->i", rel, rel))
    gradient = np.zeros_like(rel)
    gradient[:, 2] = 1.0
    inside = norm > 0.0
    gradient[inside] = rel[inside] / norm[inside, None]
    return norm - radii, gradient


def _perpendicular(unit: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to the unit vector ``unit`` (deterministic)."""
    axis = np.zeros(3)
    axis[int(np.argmin(np.abs(unit)))] = 1.0
    out = np.cross(unit, axis)
    return out / np.linalg.norm(out)


def _bounded(c: np.ndarray, max_acceleration: float) -> np.ndarray:
    norm = float(np.linalg.norm(c))
    return c * (max_acceleration / norm) if norm > max_acceleration else c


def signed_distance_coupling(distance, gradient, velocity, *, influence: float = 0.05, braking: float = 3.0,
                             steering: float = 3.0, min_distance: float = 1e-4,
                             max_acceleration: float = 500.0) -> np.ndarray:
    """Coupling acceleration [m/s^2] from the signed distances to ``K`` obstacle geometries.

    For each pair closer than ``influence`` and approaching (``s = -v . n > 0``, ``n`` the
    gradient), ``c_k = w_k s |v| (braking n + steering p)`` with ``w_k = 1 / d - 1 / influence``
    (``d`` clamped to ``min_distance``) and ``p`` the unit vector perpendicular to ``v`` in the
    plane of ``v`` and ``n``, on ``n``'s side (any perpendicular when head-on).  The braking part
    removes the approach speed before contact (its stopping distance shrinks with ``d``), the
    steering part turns the motion around the obstacle without changing its speed.

    Goal convergence: ``c`` vanishes at rest, beyond ``influence`` and while moving away, never
    does positive work (``v . c = -braking sum_k w_k s_k^2 |v| <= 0``) and is bounded by
    ``max_acceleration``, so the damped spring of the transformation system still converges to
    the goal (a goal farther than ``influence`` from every obstacle is unchanged).

    Parameters
    ----------
    distance : array_like, shape (K,)
        Signed distances [m] between the tool and each geometry (negative: penetrating).
    gradient : array_like, shape (K, 3)
        Unit gradients of each distance w.r.t. the tool position, pointing away from the obstacle.
    velocity : array_like, shape (3,)
        The DMP's position velocity ``v`` [m/s].
    influence : float
        Distance [m] beyond which a pair contributes nothing.
    braking, steering : float
        Dimensionless gains of the two parts.
    min_distance : float
        Distances are clamped to this [m] (the weight stays finite in contact).
    max_acceleration : float
        Bound on ``|c|`` [m/s^2].

    Returns
    -------
    ndarray, shape (3,)
        The acceleration to add to the position DMP's ``dv/dt``.
    """
    d = np.asarray(distance, dtype=float).reshape(-1)
    n = np.asarray(gradient, dtype=float).reshape(-1, 3)
    v = np.asarray(velocity, dtype=float).reshape(3)
    speed = float(np.sqrt(v @ v))
    if d.size == 0 or speed == 0.0:
        return np.zeros(3)
    approach = -(n @ v)
    active = (d < influence) & (approach > 0.0)
    if not active.any():
        return np.zeros(3)
    d, n, approach = d[active], n[active], approach[active]
    weight = (1.0 / np.maximum(d, min_distance) - 1.0 / influence) * approach * speed
    direction = v / speed
    p = n + approach[:, None] / speed * direction  # n minus its component along v
    norm = np.sqrt(np.einsum("ij,ij->i", p, p))
    head_on = norm < 1e-9
    if head_on.any():
        p[head_on] = _perpendicular(direction)
        norm[head_on] = 1.0
    c = weight @ (braking * n + steering * p / norm[:, None])
    return _bounded(c, max_acceleration)
