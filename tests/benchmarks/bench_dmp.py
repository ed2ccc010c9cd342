"""Sections ``translation`` and ``pose``: fit and 500-sample rollout, ours against the peers.

Each row: library, variant (integrator/path), ``n`` basis functions, median fit time, median
rollout time, RMS and end error.  Diagram rows time the Diagram build alone (``build_s``) and
``simulate_dmp(model)`` as a whole (``rollout_s``, which builds its own Diagram: a Drake Diagram
can be added to one parent only, so ``simulate_dmp`` cannot be handed the same Diagram twice) (see :mod:`bench_common` for how errors are measured).  A row
whose library is missing or raises is kept, with the error text, so a table never silently
drops a contender.
"""

from __future__ import annotations

import logging

import bench_common as bc
import bench_ours as ours
import bench_peers as peers

log = logging.getLogger("drake_dmp.bench")


def _row(section, library, variant, n, **kw):
    return {"section": section, "library": library, "variant": variant, "n": n, **kw}


def _measure(section, library, variant, n, fit_fn, roll_fn, err_fn, repeats, time_fit=True,
             fit_key="fit_s"):
    """Time ``fit_fn()`` (if ``time_fit``) and ``roll_fn(model)``; ``err_fn(result)`` gives the errors."""
    row = _row(section, library, variant, n)
    try:
        if time_fit:
            fit_t, model = bc.time_calls(fit_fn, repeats)
            row[fit_key] = fit_t.median
            row[fit_key.replace("_s", "_iqr")] = fit_t.spread
        else:
            model = fit_fn()
        roll_t, out = bc.time_calls(lambda: roll_fn(model), repeats)
        row["rollout_s"] = roll_t.median
        row["rollout_iqr"] = roll_t.spread
        row.update(err_fn(out))
    except Exception as exc:  # noqa: BLE001 - a failing contender is reported, not hidden
        log.warning("%s %s %s n=%d failed: %s", section, library, variant, n, exc)
        row["error"] = f"{type(exc).__name__}: {exc}"
    log.info("%s", {k: v for k, v in row.items() if not k.endswith("iqr")})
    return row


def translation(repeats: int, basis_counts=(100, 800)) -> list[dict]:
    demo = bc.translation_demo()
    t, y = demo.t, demo.positions
    T = float(t[-1])
    rows = []
    err_traj = lambda tr: bc.translation_errors(*ours.traj_positions(tr))
    err_pair = lambda ty: bc.translation_errors(*ty)
    diag_why = ours.diagram_available()
    for n in basis_counts:
        rows.append(_measure("translation", "drake-dmp", "api", n,
                             lambda n=n: ours.fit(t, y, n), lambda m: ours.rollout(m), err_traj, repeats))
        if diag_why is None:
            model = ours.fit(t, y, n)
            for integ in (None, "thesis"):
                stats: dict = {}
                rows.append(_measure(
                    "translation", "drake-dmp", "diagram " + (integ or "default"), n,
                    lambda m=model, i=integ: ours.build_diagram(m, i),
                    lambda _d, m=model, i=integ, s=stats: ours.simulate(m, integrator=i, stats=s),
                    err_traj, repeats,
                    fit_key="build_s"))
                rows[-1]["integrator_stats"] = {k: v for k, v in stats.items() if k != "wall_seconds"}
        else:
            rows.append(_row("translation", "drake-dmp", "diagram", n, error=diag_why))
        rows.append(_measure("translation", "pydmps", "0.2 euler", n,
                             lambda n=n: peers.pydmps_fit(t, y, n),
                             lambda m: peers.pydmps_rollout(m, T), err_pair, repeats))
        steps = peers.mp_steps()
        for step in steps:
            first = step == steps[0]  # fit timed once; it does not depend on the integrator
            rows.append(_measure("translation", "movement_primitives", step, n,
                                 lambda n=n: peers.mp_fit(t, y, n),
                                 lambda m, s=step: peers.mp_rollout(m, s), err_pair, repeats,
                                 time_fit=first))
    return rows


def pose(repeats: int, basis_counts=(100, 800)) -> list[dict]:
    demo = bc.pose_demo()
    t, y, r, q = demo.t, demo.positions, demo.rotations, demo.quaternions

    def err_ours(tr):
        tt, p = ours.traj_positions(tr)
        return {**bc.translation_errors(tt, p), **bc.rotation_errors(tt, ours.traj_rotations(tr))}

    def err_mp(out):
        tt, p, qq = out
        return {**bc.translation_errors(tt, p), **bc.rotation_errors(tt, bc.quats_to_matrices(qq))}

    rows = []
    diag_why = ours.diagram_available()
    for n in basis_counts:
        for kind in ("quaternion", "matrix"):
            rows.append(_measure("pose", "drake-dmp", f"api {kind}", n,
                                 lambda k=kind, n=n: ours.fit(t, y, n, r, orientation=k),
                                 lambda m: ours.rollout(m), err_ours, repeats))
        if diag_why is None:
            model = ours.fit(t, y, n, r, orientation="quaternion")
            stats = {}
            rows.append(_measure("pose", "drake-dmp", "diagram default", n,
                                 lambda m=model: ours.build_diagram(m),
                                 lambda _d, m=model, s=stats: ours.simulate(m, stats=s), err_ours, repeats,
                                 fit_key="build_s"))
            rows[-1]["integrator_stats"] = {k: v for k, v in stats.items() if k != "wall_seconds"}
        else:
            rows.append(_row("pose", "drake-dmp", "diagram", n, error=diag_why))
        rows.append(_measure("pose", "movement_primitives", "CartesianDMP (its defaults)", n,
                             lambda n=n: peers.mp_cartesian_fit(t, y, q, n),
                             peers.mp_cartesian_rollout, err_mp, repeats))
    return rows
