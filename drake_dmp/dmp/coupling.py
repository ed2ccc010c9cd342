"""Obstacle coupling terms: accelerations added to the position DMP's transformation system.

Every term is a pure function of the DMP's state ``(y, v)`` (position [m], velocity [m/s]) and
the obstacles, returning the acceleration ``c`` [m/s^2] that is *added* to ``dv/dt`` of
:func:`.dynamics.transformation_acceleration` (``dv/dt = a(y, v, F) + c``).  The numpy rollout
(:mod:`.translation`), the Drake transformation systems (their ``coupling_acceleration`` input)
and the station's obstacle system call these same functions.

* :func:`signed_distance_coupling`: any geometry, from signed distances and their gradients;
* :func:`park_coupling`: dynamic potential field of point obstacles (Park et al. 2008, "Movement
  reproduction and obstacle avoidance with dynamic movement primitives and potential fields");
* :func:`steering_coupling`: steering angle, 3-D (Hoffmann et al. 2009, "Biologically-inspired
  dynamical systems for movement generation: automatic real-time goal adaptation and obstacle
  avoidance");
* :func:`volumetric_coupling`: superquadric isopotential, velocity-dependent (Ginesi et al. 2019,
  "Dynamic Movement Primitives: Volumetric Obstacle Avoidance").

Convergence to the goal is kept the way the papers keep it: every term vanishes at rest
(``v = 0``; the volumetric term's optional static part aside), so the goal stays the only equilibrium once the forcing has decayed, and every
term is bounded (``max_acceleration``).  :func:`signed_distance_coupling` moreover never does
positive work (``v . c <= 0``): the transformation system's energy
``alpha_y_dot alpha_y |g - y|^2 / (2 tau^2) + |v|^2 / 2`` cannot grow through it.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, field_error

COUPLINGS = ("distance", "park", "steering", "volumetric")  # rollout(coupling=...)


@dataclass(frozen=True)
class Sphere:
    """A spherical obstacle: ``center`` (3,) [m] and ``radius`` [m] (> 0).

    Parameters
    ----------
    center : array_like, shape (3,)
    radius : float
    """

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
    norm = np.sqrt((rel * rel).sum(axis=1))
    if norm.all():
        return norm - radii, rel / norm[:, None]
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


def _relative(position, velocity, centers):
    """``(v, y - o_k (K, 3), |v|, |y - o_k| (K,))`` of a state and ``K`` point obstacles."""
    v = np.asarray(velocity, dtype=float).reshape(3)
    rel = np.asarray(position, dtype=float) - np.asarray(centers, dtype=float).reshape(-1, 3)
    return v, rel, float(np.sqrt(v @ v)), np.sqrt((rel * rel).sum(axis=1))


def _bounded(c: np.ndarray, max_acceleration: float) -> np.ndarray:
    norm = float(np.linalg.norm(c))
    return c * (max_acceleration / norm) if norm > max_acceleration else c


def signed_distance_coupling(distance, gradient, velocity, *, influence: float = 0.05, braking: float = 3.0,
                             steering: float = 3.0, min_distance: float = 1e-4, max_acceleration: float = 500.0,
                             time_step: float | None = None) -> np.ndarray:
    """Coupling acceleration [m/s^2] from the signed distances to ``K`` obstacle geometries.

    For each pair closer than ``influence`` ``rho`` and approaching (``s = -v . n > 0``, ``n`` the
    gradient), ``c_k = r_k s (braking n + steering p)`` with the rate
    ``r_k = |v| (rho - d)^2 / (rho d^2)`` (``d`` clamped to ``min_distance``) and ``p`` the unit
    vector perpendicular to ``v`` in the plane of ``v`` and ``n``, on ``n``'s side (any
    perpendicular when head-on).  With ``time_step`` (the caller holds ``c`` over steps of that
    length) the rate is ``r / (1 + max(braking, steering) time_step r)``: the held braking then
    removes at most the approach speed in a step, as a backward-Euler step would.  The braking part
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
    influence : float or array_like, shape (K,)
        Distance [m] beyond which a pair contributes nothing (one for all, or one per pair).
    braking, steering : float
        Dimensionless gains of the two parts.
    min_distance : float
        Distances are clamped to this [m] (the weight stays finite in contact).
    max_acceleration : float
        Bound on ``|c|`` [m/s^2].
    time_step : float, optional
        Period [s] over which the caller holds ``c`` (``None``: continuous use).

    Returns
    -------
    ndarray, shape (3,)
        The acceleration to add to the position DMP's ``dv/dt``.
    """
    d = np.asarray(distance, dtype=float).reshape(-1)
    n = np.asarray(gradient, dtype=float).reshape(-1, 3)
    v = np.asarray(velocity, dtype=float).reshape(3)
    approach = -(n @ v)
    reach = np.asarray(influence, dtype=float)
    active = (d < reach) & (approach > 0.0)
    if not active.any():  # also at rest: approach = 0
        return np.zeros(3)
    speed = float(np.sqrt(v @ v))
    if speed == 0.0:  # underflow of a tiny velocity
        return np.zeros(3)
    gap = np.maximum(d, min_distance)
    rate = np.where(active, (reach - gap) ** 2 / (reach * gap**2) * speed, 0.0)  # [1/s] per unit gain
    if time_step is not None:  # the rate a step held over time_step can follow (backward Euler)
        top = max(braking, steering)
        rate = rate / (1.0 + top * time_step * rate)
    weight = rate * approach
    direction = v / speed
    p = n + (approach / speed)[:, None] * direction  # n minus its component along v
    norm = np.sqrt((p * p).sum(axis=1))
    head_on = active & (norm < 1e-9)
    if head_on.any():
        p[head_on] = _perpendicular(direction)
        norm[head_on] = 1.0
    norm[~active] = 1.0
    c = (braking * weight) @ n + (steering * weight / norm) @ p
    return _bounded(c, max_acceleration)


def steering_coupling(position, velocity, centers, *, gamma: float = 1000.0, beta: float = 20.0 / np.pi,
                      decay: float | None = None, max_acceleration: float = 500.0) -> np.ndarray:
    """Steering-angle coupling of point obstacles, in 3-D (Hoffmann et al. 2009).

    ``c = sum_k gamma phi_k exp(-beta phi_k) R_k v``: ``phi_k`` the angle between ``v`` and the
    direction ``o_k - y`` to obstacle ``k``, ``R_k`` the quarter turn about ``r_k = (o_k - y) x v``
    (``R_k v = r_k x v / |r_k|``, away from the obstacle).  It is perpendicular to ``v`` (no work)
    and vanishes at rest; ``decay`` [m] (optional) weights each obstacle by
    ``exp(-|o_k - y| / decay)``, so that far obstacles do not steer (the paper's term does).

    Parameters
    ----------
    position, velocity : array_like, shape (3,)
        The DMP's position ``y`` [m] and velocity ``v`` [m/s].
    centers : array_like, shape (K, 3)
        The obstacles' positions [m].
    gamma : float
        Gain [1/s].
    beta : float
        Angular decay [1/rad].
    decay : float, optional
        Distance decay [m]; ``None``: none (the paper's form).
    max_acceleration : float
        Bound on ``|c|`` [m/s^2].

    Returns
    -------
    ndarray, shape (3,)
        The acceleration [m/s^2] to add to ``dv/dt``.
    """
    v, rel, speed, dist = _relative(position, velocity, centers)
    to = -rel
    keep = dist > 0.0
    if speed == 0.0 or not keep.any():
        return np.zeros(3)
    to, dist = to[keep], dist[keep]
    axis = np.cross(to, v)
    norm = np.sqrt(np.einsum("ij,ij->i", axis, axis))
    turn = norm > 1e-12 * dist * speed  # no axis when heading straight at (or away from) it
    if not turn.any():
        return np.zeros(3)
    to, dist, axis, norm = to[turn], dist[turn], axis[turn], norm[turn]
    phi = np.arccos(np.clip(to @ v / (dist * speed), -1.0, 1.0))
    weight = gamma * phi * np.exp(-beta * phi)
    if decay is not None:
        weight = weight * np.exp(-dist / decay)
    c = weight @ (np.cross(axis, v) / norm[:, None])
    return _bounded(c, max_acceleration)


def park_coupling(position, velocity, centers, radii=None, *, gain: float = 1.0, beta: float = 2.0,
                  min_distance: float = 1e-4, max_acceleration: float = 500.0) -> np.ndarray:
    """Dynamic potential field of point (or spherical) obstacles (Park et al. 2008).

    ``U_k = gain (-cos theta_k)^beta |v| / p_k`` while approaching (``theta_k`` the angle between
    ``v`` and ``y - o_k``, past 90 degrees), zero otherwise, with ``p_k`` the distance to the
    obstacle (to its surface for a sphere of radius ``r_k``); ``c = -sum_k grad_y U_k``.  It
    vanishes at rest and while moving away.

    Parameters
    ----------
    position, velocity : array_like, shape (3,)
        The DMP's position ``y`` [m] and velocity ``v`` [m/s].
    centers : array_like, shape (K, 3)
        Obstacle positions [m].
    radii : array_like, shape (K,), optional
        Sphere radii [m] (default: points).
    gain : float
        ``lambda`` of the potential [m^2/s].
    beta : float
        Exponent of the angular factor.
    min_distance : float
        Distances are clamped to this [m].
    max_acceleration : float
        Bound on ``|c|`` [m/s^2].

    Returns
    -------
    ndarray, shape (3,)
        The acceleration [m/s^2] to add to ``dv/dt``.
    """
    v, rel, speed, dist = _relative(position, velocity, centers)
    if speed == 0.0 or not (dist > 0.0).any():
        return np.zeros(3)
    unit_v = v / speed
    safe = np.where(dist > 0.0, dist, 1.0)
    rhat = rel / safe[:, None]
    q = -(rhat @ unit_v)  # -cos(theta): positive while approaching
    active = (q > 0.0) & (dist > 0.0)
    if not active.any():
        return np.zeros(3)
    rhat, q, dist = rhat[active], q[active], dist[active]
    p = dist - (0.0 if radii is None else np.asarray(radii, dtype=float).reshape(-1)[active])
    p = np.maximum(p, min_distance)
    grad_q = -(unit_v + q[:, None] * rhat) / dist[:, None]
    grad_u = gain * speed * (beta * (q**(beta - 1.0) / p)[:, None] * grad_q - (q**beta / p**2)[:, None] * rhat)
    return _bounded(-grad_u.sum(axis=0), max_acceleration)


def volumetric_coupling(position, velocity, centers, semi_axes, *, exponent: int = 1, gain: float = 1.0,
                        beta: float = 2.0, static_gain: float = 0.0, static_decay: float = 1.0,
                        min_potential: float = 1e-3, max_acceleration: float = 500.0) -> np.ndarray:
    """Volumetric obstacles: superquadric isopotentials (Ginesi et al. 2019), velocity-dependent.

    ``C_k(y) = sum_i ((y_i - o_ki) / a_ki)^(2 n) - 1`` is zero on the surface of obstacle ``k``
    (an ellipsoid for ``n = 1``, a rounded box for larger ``n``) and positive outside; the dynamic
    potential ``U_k = gain (-cos theta_k)^beta |v| / C_k``, ``theta_k`` the angle between ``v``
    and ``grad C_k``, acts while approaching; the optional static potential
    ``static_gain exp(-static_decay C_k) / C_k`` acts at rest too (it moves the equilibrium of a
    goal near an obstacle: off by default).  ``c = -sum_k grad_y U_k``.

    Parameters
    ----------
    position, velocity : array_like, shape (3,)
        The DMP's position ``y`` [m] and velocity ``v`` [m/s].
    centers, semi_axes : array_like, shape (K, 3)
        Centres [m] and semi-axes ``a`` [m] of the axis-aligned superquadrics.
    exponent : int
        ``n`` (1: ellipsoid).
    gain : float
        ``lambda`` of the dynamic potential [m/s].
    beta : float
        Exponent of its angular factor.
    static_gain, static_decay : float
        ``A`` [m^2/s^2] and ``eta`` of the static potential (``A = 0``: none).
    min_potential : float
        ``C`` is clamped to this (the terms stay finite on the surface).
    max_acceleration : float
        Bound on ``|c|`` [m/s^2].

    Returns
    -------
    ndarray, shape (3,)
        The acceleration [m/s^2] to add to ``dv/dt``.
    """
    v = np.asarray(velocity, dtype=float).reshape(3)
    a = np.asarray(semi_axes, dtype=float).reshape(-1, 3)
    s = (np.asarray(position, dtype=float) - np.asarray(centers, dtype=float).reshape(-1, 3)) / a
    m = 2 * int(exponent)
    pot = np.maximum((s**m).sum(axis=1) - 1.0, min_potential)
    g = m * s**(m - 1) / a                       # grad C, (K, 3)
    h = m * (m - 1) * s**(m - 2) / a**2          # its (diagonal) Hessian
    c = np.zeros(3)
    if static_gain:
        e = np.exp(-static_decay * pot)
        c += ((static_gain * e * (static_decay / pot + 1.0 / pot**2))[:, None] * g).sum(axis=0)
    speed = float(np.sqrt(v @ v))
    if speed > 0.0:
        gnorm = np.sqrt(np.einsum("ij,ij->i", g, g))
        ok = gnorm > 0.0
        q = np.where(ok, -(g @ v) / (np.where(ok, gnorm, 1.0) * speed), 0.0)
        act = ok & (q > 0.0)
        if act.any():
            g, h, gnorm, q, pot = g[act], h[act], gnorm[act], q[act], pot[act]
            grad_q = -(h * v / speed + q[:, None] * h * g / gnorm[:, None]) / gnorm[:, None]
            grad_u = gain * speed * (beta * (q**(beta - 1.0) / pot)[:, None] * grad_q
                                     - (q**beta / pot**2)[:, None] * g)
            c -= grad_u.sum(axis=0)
    return _bounded(c, max_acceleration)


_TERMS = {"distance": signed_distance_coupling, "park": park_coupling, "steering": steering_coupling,
          "volumetric": volumetric_coupling}


@dataclass(frozen=True)
class SphereCoupling:
    """One coupling term (:data:`COUPLINGS`) of a set of spheres, as the numpy rollout calls it.

    ``gains``: keyword arguments of the term's function.  ``"distance"`` runs
    :func:`signed_distance_coupling` on :func:`sphere_distances` (the function the Drake systems
    call), with each sphere's ``influence`` its radius unless ``gains`` sets it;
    ``"volumetric"`` treats each sphere as the ellipsoid of equal semi-axes.
    """

    centers: np.ndarray
    radii: np.ndarray
    term: str = "distance"
    gains: dict | None = None

    def __post_init__(self):
        if self.term not in COUPLINGS:
            raise field_error(ParameterError, "coupling", self.term, f"must be one of {COUPLINGS}")
        gains = dict(self.gains or {})
        known = [name for name, p in inspect.signature(_TERMS[self.term]).parameters.items()
                 if p.kind is p.KEYWORD_ONLY]
        unknown = sorted(set(gains) - set(known))
        if unknown:
            raise field_error(ParameterError, "coupling_gains", unknown, f"the {self.term} term's gains are {known}")
        if self.term == "distance":
            gains.setdefault("influence", self.radii)
        object.__setattr__(self, "gains", gains)

    def acceleration(self, position, velocity, time_step: float | None = None) -> np.ndarray:
        """The term's coupling acceleration ``(3,)`` at ``(y, v)``, held over ``time_step`` [s]
        by the caller (the distance term's ``time_step``; the others do not use it)."""
        if self.term == "distance":
            return signed_distance_coupling(*sphere_distances(position, self.centers, self.radii), velocity,
                                            **{"time_step": time_step, **self.gains})
        if self.term == "park":
            return park_coupling(position, velocity, self.centers, self.radii, **self.gains)
        if self.term == "steering":
            return steering_coupling(position, velocity, self.centers, **self.gains)
        return volumetric_coupling(position, velocity, self.centers,
                                   np.repeat(self.radii[:, None], 3, axis=1), **self.gains)

    def near(self, positions, velocities) -> np.ndarray:
        """``(T,)``: where (states ``(T, 3)`` each) the term may be nonzero; elsewhere it is zero
        (the distance term: within a sphere's influence and approaching it)."""
        positions = np.asarray(positions, dtype=float).reshape(-1, 3)
        if self.term != "distance":
            return np.ones(len(positions), dtype=bool)
        rel = positions[:, None, :] - self.centers[None]
        norm = np.sqrt(np.einsum("tkj,tkj->tk", rel, rel))
        approaching = np.einsum("tkj,tj->tk", rel, np.asarray(velocities, dtype=float).reshape(-1, 3)) < 0.0
        return (approaching & (norm - self.radii < np.asarray(self.gains["influence"], dtype=float))).any(axis=1)
