"""Adapters for the peer libraries, each used the way its documentation shows.

Measured releases (see the JSON's ``machine`` block for exact versions):

* **pydmps 0.2 from PyPI** (DeWolf).  Not its repository master, which differs (derivatives
  with ``np.gradient``, a goal guard, ``tau`` handling).  ``DMPs_discrete`` normalises every
  movement to a run time of 1 s: with ``dt = 1 / 500`` it learns and rolls out 500 steps.
  Its rollout records the state *after* each step, so output ``k`` belongs to time
  ``(k + 1) dt`` (times ``T / 1 s``); we compare it there.  ``ay``/``by`` must be arrays
  (``ay[d]`` is indexed), so the thesis gains are passed as length-3 arrays.
* **movement_primitives** (Fabisch) ``DMP`` and ``CartesianDMP`` with ``execution_time = T``
  and ``dt = T / 499``.  ``open_loop`` builds its grid with ``np.arange(0, T + dt, dt)``, which
  holds one sample more than asked for whenever rounding lets ``T + dt`` in; we keep the first
  500 samples and their own times.  Integrators: the default ``rk4-cython`` (one RK4 step per
  output step) and ``euler-cython`` / ``euler`` (Euler substeps of ``int_dt = 1 ms``).  Its
  canonical system and basis (``alpha_z`` so that the phase reaches 0.01 at ``T``, overlap 0.8)
  are its own defaults; only the gains are set to the thesis's.

No shim is needed on Python 3.11 / numpy 2.x for these releases (checked when written); if a
future numpy removes an alias they use, :func:`numpy_compat` puts it back for this process only.
"""

from __future__ import annotations

import importlib

import numpy as np
from bench_common import GAINS, N_SAMPLES


def numpy_compat() -> list[str]:
    """Restore numpy aliases removed in 2.x that old peers might use; return what was added."""
    added = []
    for alias, value in (("float", float), ("int", int), ("bool", bool), ("NaN", np.nan),
                         ("Inf", np.inf)):
        if alias not in np.__dict__:
            setattr(np, alias, value)
            added.append(alias)
    return added


def available() -> dict[str, str | None]:
    """Which peers import; value None if fine, else the import error text."""
    out = {}
    for mod in ("pydmps", "movement_primitives.dmp", "pytransform3d"):
        try:
            importlib.import_module(mod)
            out[mod.split(".")[0]] = None
        except Exception as exc:  # noqa: BLE001 - any import failure means "not usable"
            out[mod.split(".")[0]] = f"{type(exc).__name__}: {exc}"
    return out


# --- pydmps 0.2 -------------------------------------------------------------------------------

def pydmps_fit(t, y, n_basis: int):
    from pydmps.dmp_discrete import DMPs_discrete

    d = y.shape[1]
    dmp = DMPs_discrete(n_dmps=d, n_bfs=n_basis, dt=1.0 / len(t),
                        ay=np.full(d, GAINS["alpha_y_dot"]), by=np.full(d, GAINS["alpha_y"]))
    dmp.imitate_path(y_des=np.ascontiguousarray(y.T))
    return dmp


def pydmps_rollout(dmp, duration: float):
    y, _, _ = dmp.rollout()
    t = (np.arange(len(y)) + 1) * dmp.dt * duration / dmp.cs.run_time
    return t, y


# --- movement_primitives ---------------------------------------------------------------------

def mp_fit(t, y, n_basis: int, n_samples: int = N_SAMPLES):
    from movement_primitives.dmp import DMP

    duration = float(t[-1] - t[0])
    dmp = DMP(n_dims=y.shape[1], execution_time=duration, dt=duration / (n_samples - 1),
              n_weights_per_dim=n_basis, alpha_y=GAINS["alpha_y_dot"], beta_y=GAINS["alpha_y"])
    dmp.imitate(t, y)
    return dmp


def mp_rollout(dmp, step_function: str, n_samples: int = N_SAMPLES):
    t, y = dmp.open_loop(step_function=step_function)
    return t[:n_samples], y[:n_samples]


def mp_cartesian_fit(t, y, q, n_basis: int, n_samples: int = N_SAMPLES):
    from movement_primitives.dmp import CartesianDMP

    duration = float(t[-1] - t[0])
    dmp = CartesianDMP(execution_time=duration, dt=duration / (n_samples - 1),
                       n_weights_per_dim=n_basis, alpha_y=GAINS["alpha_y_dot"],
                       beta_y=GAINS["alpha_y"])
    dmp.imitate(t, np.hstack([y, q]))  # pytransform3d quaternions are (w, x, y, z) too
    return dmp


def mp_cartesian_rollout(dmp, n_samples: int = N_SAMPLES):
    t, y = dmp.open_loop()  # its defaults: rk4(-cython) for position, cython quaternion step
    return t[:n_samples], y[:n_samples, :3], y[:n_samples, 3:]


def mp_steps() -> tuple[str, ...]:
    """movement_primitives' integrators to measure: its default first, then its Euler variants.

    The ``*-cython`` ones exist only when its Cython extension was built at install time; without
    them its default is the Python ``rk4``.
    """
    from movement_primitives.dmp._dmp import DEFAULT_DMP_STEP_FUNCTION, DMP_STEP_FUNCTIONS

    euler = [s for s in ("euler-cython", "euler") if s in DMP_STEP_FUNCTIONS]
    return (DEFAULT_DMP_STEP_FUNCTION, *euler)
