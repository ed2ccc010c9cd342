"""Section ``lasa``: real handwriting (the LASA set, extra ``[lasa]``), ours against the peers.

Every library learns each of the 30 shapes from the same arrays (one demonstration: the shape's
first, 1000 samples, metres; the set's own times), with the same gains and basis count, and
rolls out 1000 samples from that demonstration's start to its goal over its duration.  Each
output sample is compared with the demonstration linearly interpolated at the time the library
gives it (pydmps' grid is shifted by one step, see :mod:`bench_peers`).  Errors: RMS of the 2-D
distance and the end error (distance of the last sample from the demonstrated goal), each
averaged over the 30 shapes; the worst shape's RMS too.

"Seven": one model from all seven demonstrations of a shape (our stacked regression, thesis
2.9), rolled out from each demonstration's start to its goal and compared with it; the errors are
averaged over the seven, then over the shapes.  pydmps 0.2 (``imitate_path``) and
movement_primitives (``DMP.imitate``) learn from one trajectory only, so they have no such row.
"""

from __future__ import annotations

import logging
import time

import bench_peers as peers
import numpy as np

log = logging.getLogger("drake_dmp.bench")
N_BASIS = 100


def _errors(t_out, p_out, demo) -> tuple[float, float]:
    t_out, p_out = np.asarray(t_out, dtype=float), np.asarray(p_out, dtype=float)
    ref = np.stack([np.interp(t_out, demo.t, demo.positions[:, k]) for k in range(demo.positions.shape[1])], 1)
    rms = float(np.sqrt(np.mean(np.sum((p_out - ref) ** 2, axis=1))))
    return rms, float(np.linalg.norm(p_out[-1] - demo.positions[-1]))


def _ours_one(demo, n):
    import drake_dmp

    model = drake_dmp.fit(demo, n_basis=n)
    traj = model.rollout(samples=demo.n_samples)
    return [_errors(traj.t, traj.positions, demo)]


def _ours_seven(demos, n):
    import drake_dmp

    model = drake_dmp.fit(demos, n_basis=n)
    out = []
    for d in demos:
        traj = model.rollout(start=d.positions[0], goal=d.positions[-1], duration=d.duration, samples=d.n_samples)
        out.append(_errors(traj.t, traj.positions, d))
    return out


def _pydmps_one(demo, n):
    dmp = peers.pydmps_fit(demo.t, demo.positions, n)
    return [_errors(*peers.pydmps_rollout(dmp, demo.duration), demo)]


def _mp_one(demo, n, step):
    dmp = peers.mp_fit(demo.t, demo.positions, n, n_samples=demo.n_samples)
    return [_errors(*peers.mp_rollout(dmp, step, n_samples=demo.n_samples), demo)]


def contenders():
    """(library, variant, demonstrations, function of (the shape's demos, n) -> [(rms, end), ...])."""
    out = [("drake-dmp", "api", "one", lambda ds, n: _ours_one(ds[0], n)),
           ("drake-dmp", "api", "seven", _ours_seven),
           ("pydmps", "0.2 euler", "one", lambda ds, n: _pydmps_one(ds[0], n))]
    out += [("movement_primitives", step, "one", lambda ds, n, s=step: _mp_one(ds[0], n, s))
            for step in peers.mp_steps()[:1]]
    return out


#: The peers' "seven" rows: printed with the reason instead of numbers, so the table shows the gap.
ONE_TRAJECTORY_ONLY = (("pydmps", "0.2 euler", "DMPs_discrete.imitate_path learns from one trajectory"),
                       ("movement_primitives", "rk4-cython", "DMP.imitate learns from one trajectory"))


def lasa(n_basis: int = N_BASIS) -> list[dict]:
    from drake_dmp.demonstrations import lasa as data

    shapes = data.shapes()
    sets = {s: data.load(s) for s in shapes}
    rows = []
    for library, variant, which, fn in contenders():
        row = {"section": "lasa", "library": library, "variant": variant, "demos": which, "n": n_basis}
        try:
            t0 = time.perf_counter()
            per_shape = np.array([np.mean(fn(sets[s], n_basis), axis=0) for s in shapes])
            row.update(rms=float(per_shape[:, 0].mean()), end=float(per_shape[:, 1].mean()),
                       rms_worst=float(per_shape[:, 0].max()),
                       worst_shape=shapes[int(np.argmax(per_shape[:, 0]))], shapes=len(shapes),
                       wall_s=time.perf_counter() - t0)
        except Exception as exc:  # noqa: BLE001 - a failing contender keeps its row, with the error
            log.warning("lasa %s %s failed: %s", library, variant, exc)
            row["error"] = f"{type(exc).__name__}: {exc}"
        rows.append(row)
    rows += [{"section": "lasa", "library": library, "variant": variant, "demos": "seven", "n": n_basis,
              "error": why} for library, variant, why in ONE_TRAJECTORY_ONLY]
    return rows


def table(rows) -> str:
    """The section's rows as a fixed-width table, errors in millimetres."""
    header = (f"{'library':20s} {'variant':12s} {'demos':6s} {'n':>4s} {'RMS mm':>9s} {'end mm':>9s} "
              f"{'worst RMS mm':>13s}  worst shape")
    lines = [header, "-" * len(header)]
    for r in rows:
        head = f"{r['library']:20s} {r['variant']:12s} {r['demos']:6s} {r['n']:4d}"
        if "error" in r:
            lines.append(f"{head}  no row: {r['error']}")
        else:
            lines.append(f"{head} {1e3 * r['rms']:9.4f} {1e3 * r['end']:9.4f} {1e3 * r['rms_worst']:13.4f}  "
                         f"{r['worst_shape']}")
    return "\n".join(lines)
