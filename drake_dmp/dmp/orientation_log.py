"""Rollout of the ``"log_quaternion"`` orientation kind (Koutras & Doulgeri 2020).

Ude et al. 2014 (our ``"quaternion"`` kind) put the spring on the quaternion error
``gamma = 2 log(q_g * conj(q))`` but integrate the angular velocity:
``tau^2 omega' = alpha_y_dot (alpha_y gamma - tau omega) + F`` with ``gamma' = -J_r(gamma)^-1 omega``.
That is not a linear second-order system in ``gamma``: across the axis, ``J_r^-1`` has the
eigenvalue ``(th/2) cot(th/2)`` (with a rotating part), which is negative once ``|gamma| > pi``, so
there the spring pushes the rotation *away* from the goal and any model error grows.
Koutras & Doulgeri (CoRL 2019, PMLR 100 "A correct formulation for the orientation dynamic
movement primitives for robot control in the Cartesian space") write the DMP on the log error
itself, a linear system exactly like the translation's (2.3/2.12)::

    tau^2 y'' = alpha_y_dot (alpha_y (0 - y) - tau y') + F(x),   y = -gamma

and recover the motion as ``R = exp([y]x) R_g`` (``q = exp(y / 2) * q_g``) and
``omega = -J_r(gamma) gamma'`` (:func:`.so3.omega_from_log_error_rate`).  So the rollout is
:func:`.translation.translation_rollout` on ``y`` (its methods "exact", "thesis", "rk"), with the
same forcing, scaling ``D`` of 2.15 and goal sign (:func:`.so3.goal_quaternion`) as the
quaternion kind; the learner's targets are 2.16 on ``y`` with ``y' = J_r(gamma)^-1 omega`` from the
demonstration's ``omega``.  The Drake Diagram builds it the same way: a TransformationSystem on ``y`` and a stateless
:class:`drake_dmp.systems.log_rotation.LogQuaternionCombiner` (no goal input port yet).
"""

from __future__ import annotations

import numpy as np

from . import so3
from .translation import DEFAULT_INTEGRATION, Integration, translation_rollout


def log_quaternion_rollout(o, t, tau, state, integration: Integration = DEFAULT_INTEGRATION):
    """``(R (T,3,3), omega (T,3))`` of a ``"log_quaternion"`` :class:`.primitives.OrientationDmp`.

    ``state`` is ``(R_0, R_g, omega_0)``.  The orientation methods map onto the translation's:
    "etd", "rk4" and the default are its "exact" step on ``y`` (the system is linear: nothing to
    extrapolate), "thesis" and "rk" themselves.
    """
    r0, rg, w0 = state
    y0, v0 = log_state(o, r0, rg, w0)
    view = o.log_view()
    method = "exact" if integration.method in (None, "etd", "rk4") else integration.method
    y, v, _ = translation_rollout(view, t, tau, (y0, np.zeros(3), v0), view.scaling_terms(y0, np.zeros(3)),
                                  Integration(method, integration.substeps, integration.fine_forcing))
    return log_motion(rg, y, v)


def log_motion(rg, y, v) -> tuple[np.ndarray, np.ndarray]:
    """``(R, omega)`` of log states ``y``, ``v = y'`` (``(T, 3)`` each) towards the goal ``rg``:
    ``R = exp([y]x) R_g``, ``omega = -J_r(gamma) gamma'`` with ``gamma = -y``."""
    from scipy.spatial.transform import Rotation  # on first use (decisions: start-up)

    return Rotation.from_rotvec(y).as_matrix() @ rg, so3.omega_from_log_error_rate(-y, -v)


def log_state(o, r0, rg, w0) -> tuple[np.ndarray, np.ndarray]:
    """The start ``(y_0, y'_0)`` of a movement from ``r0`` (turning at ``w0``) to ``rg``."""
    gamma0 = o.displacement(r0, rg)
    return -gamma0, -so3.log_error_rate(gamma0, np.asarray(w0, dtype=float))
