"""Section ``obstacles``: spheres on the demonstrated path, our coupling terms against movement_primitives'.

Demonstrations (3-D): the thesis's three functions (3.1.1, 500 samples over 1 s) and ten LASA
shapes (every third of the 30, the first demonstration of each, 1000 samples, metres, the set's
times) lifted to 3-D by ``z = 0.25 * range * sin(pi t / T)``.  Obstacles: :data:`CASES` spheres per
demonstration, each centred on a point of the demonstrated path drawn at 15-85 % of its samples
(seeded), radius 2-10 % of the motion's range (its largest extent along an axis), one sphere per
rollout.  Without a coupling every rollout passes through its sphere's centre.

Every library learns the demonstration with the same gains and basis count (:mod:`bench_peers`)
and rolls it out from the demonstrated start to the demonstrated goal with the same sample count.
Contenders: our four terms (``model.rollout(obstacles=..., coupling=...)``, default gains);
movement_primitives' ``DMP.open_loop(coupling_term=CouplingTermObstacleAvoidance3D(centre))``
(its default integrator) with its default gains (``gamma = 1000, beta = 20 / pi``) and with the
gains of :data:`PEER_GRID` that do best on the first case of each demonstration (most
collision-free, then the smallest end error).

Columns: the fraction of rollouts whose samples all stay outside the sphere, the minimum
clearance (signed distance to the sphere's surface over the rollout, in radii: worst case and
median), the path length relative to the demonstration's (median), the end error (distance of
the last sample from the demonstrated goal, median and worst, mm) and the wall time of one
rollout (median, ms).
"""

from __future__ import annotations

import logging
import math
import time

import bench_peers as peers
import numpy as np

log = logging.getLogger("drake_dmp.bench")
N_BASIS = 100
CASES = 3  # spheres (one rollout each) per demonstration
THESIS = ("linear", "sine", "nonlinear")
LASA_STRIDE = 3  # every third LASA shape: ten of the 30
RADIUS = (0.02, 0.10)  # of the motion's range
ALONG = (0.15, 0.85)  # where on the path (fraction of the samples)
LIFT = 0.25  # z amplitude of a lifted LASA shape, in ranges
PEER_GRID = tuple((gamma, beta) for gamma in (3000.0, 10000.0) for beta in (10.0 / math.pi, 5.0 / math.pi))
OURS = ("distance", "park", "steering", "volumetric")


def demonstrations() -> list:
    """The 13 demonstrations, 3-D."""
    from drake_dmp.demonstrations import Demonstration
    from drake_dmp.demonstrations import lasa as data
    from drake_dmp.demonstrations.thesis import thesis_demo

    demos = [thesis_demo(name) for name in THESIS]
    for shape in data.shapes()[::LASA_STRIDE]:
        d = data.load(shape)[0]
        span = float(np.ptp(d.positions, axis=0).max())
        z = LIFT * span * np.sin(np.pi * d.t / d.t[-1])
        demos.append(Demonstration(d.t, np.column_stack([d.positions, z]), name=d.name))
    return demos


def spheres(demo, index: int) -> list[tuple[np.ndarray, float]]:
    """:data:`CASES` ``(centre, radius)`` on the path of ``demo`` (seeded by ``index``)."""
    rng = np.random.default_rng(1000 + index)
    span = float(np.ptp(demo.positions, axis=0).max())
    n = demo.n_samples
    out = []
    for _ in range(CASES):
        k = int(rng.integers(int(ALONG[0] * n), int(ALONG[1] * n)))
        out.append((demo.positions[k].copy(), float(rng.uniform(*RADIUS)) * span))
    return out


def _path_length(p) -> float:
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


def _measure(run, demo, center, radius) -> dict:
    t0 = time.perf_counter()
    p = np.asarray(run(center, radius), dtype=float)
    wall = time.perf_counter() - t0
    if not np.all(np.isfinite(p)):  # a rollout that blew up: counted as colliding, never reaching
        return {"free": False, "clearance": -np.inf, "time_s": wall, "length": np.inf, "end": np.inf,
                "finite": False}
    clearance = float((np.linalg.norm(p - center, axis=1) - radius).min())
    return {"free": clearance > 0.0, "clearance": clearance / radius, "time_s": wall,
            "length": _path_length(p) / _path_length(demo.positions),
            "end": float(np.linalg.norm(p[-1] - demo.positions[-1])), "finite": True}


def _ours(model, demo, term):
    return lambda center, radius: model.rollout(samples=demo.n_samples, obstacles=[(*center, radius)],
                                                coupling=term).positions


def _peer(dmp, demo, gamma, beta):
    from movement_primitives.dmp import CouplingTermObstacleAvoidance3D

    def run(center, radius):  # a point obstacle: the term has no radius
        _, y = dmp.open_loop(coupling_term=CouplingTermObstacleAvoidance3D(center, gamma=gamma, beta=beta))
        return y[:demo.n_samples]

    return run


def _summary(library, variant, cases, note="") -> dict:
    clear = np.array([c["clearance"] for c in cases])
    return {"section": "obstacles", "library": library, "variant": variant, "rollouts": len(cases),
            "collision_free": float(np.mean([c["free"] for c in cases])),
            "clearance_min": float(clear.min()), "clearance_median": float(np.median(clear)),
            "length_median": float(np.median([c["length"] for c in cases])),
            "end_median": float(np.median([c["end"] for c in cases])),
            "end_max": float(np.max([c["end"] for c in cases])),
            "time_s": float(np.median([c["time_s"] for c in cases])),
            "finite": int(sum(c["finite"] for c in cases)), "note": note}


def _tune(peer_dmps, demos, cases) -> tuple[float, float]:
    """The :data:`PEER_GRID` gains doing best on the first case of every demonstration."""
    best = None
    for gamma, beta in PEER_GRID:
        runs = [_measure(_peer(dmp, d, gamma, beta), d, *c[0]) for dmp, d, c in zip(peer_dmps, demos, cases)]
        score = (np.mean([r["free"] for r in runs]), -np.median([r["end"] for r in runs]))
        log.info("obstacles: peer gamma=%g beta=%.3g: free %.2f end %.2e", gamma, beta, score[0], -score[1])
        if best is None or score > best[0]:
            best = (score, (gamma, beta))
    return best[1]


def obstacles(n_basis: int = N_BASIS) -> dict:
    """The section's rows, its printed table and its goals."""
    import drake_dmp

    demos = demonstrations()
    cases = [spheres(d, i) for i, d in enumerate(demos)]
    models = [drake_dmp.fit(d, n_basis=n_basis) for d in demos]
    peer_dmps = [peers.mp_fit(d.t, d.positions, n_basis, n_samples=d.n_samples) for d in demos]
    contenders = [("drake-dmp", term, lambda m, pd, d, term=term: _ours(m, d, term)) for term in OURS]
    gamma, beta = _tune(peer_dmps, demos, cases)
    contenders += [("movement_primitives", "its defaults", lambda m, pd, d: _peer(pd, d, 1000.0, 20.0 / math.pi)),
                   ("movement_primitives", f"tuned g={gamma:g} b={beta:.2f}",
                    lambda m, pd, d: _peer(pd, d, gamma, beta))]
    rows = []
    for library, variant, make in contenders:
        try:
            runs = [_measure(make(m, pd, d), d, *c) for m, pd, d, cs in zip(models, peer_dmps, demos, cases)
                    for c in cs]
            rows.append(_summary(library, variant, runs))
        except Exception as exc:  # noqa: BLE001 - a failing contender keeps its row, with the error
            log.warning("obstacles %s %s failed: %s", library, variant, exc)
            rows.append({"section": "obstacles", "library": library, "variant": variant,
                         "error": f"{type(exc).__name__}: {exc}"})
    return {"rows": rows, "table": table(rows, len(demos)), "goals": goals(rows)}


def table(rows, n_demos: int) -> str:
    title = (f"Obstacle avoidance: {n_demos} demonstrations x {CASES} spheres on the path (radius "
             f"{RADIUS[0]:.0%}-{RADIUS[1]:.0%} of the range), n = {N_BASIS}:")
    header = (f"{'library':20s} {'variant':22s} {'free':>6s} {'clear min':>10s} {'clear med':>10s} "
              f"{'len/demo':>9s} {'end mm':>9s} {'end max':>9s} {'ms/roll':>9s}")
    lines = [title, header]
    lines.append("-" * len(lines[-1]))
    for r in rows:
        head = f"{r['library']:20s} {r['variant']:22s}"
        if "error" in r:
            lines.append(f"{head}  no row: {r['error']}")
            continue
        lines.append(f"{head} {r['collision_free']:6.0%} {r['clearance_min']:10.3f} {r['clearance_median']:10.3f} "
                     f"{r['length_median']:9.3f} {1e3 * r['end_median']:9.4f} {1e3 * r['end_max']:9.3f} "
                     f"{1e3 * r['time_s']:9.1f}")
    lines.append("clearance in radii of the sphere (negative: inside); movement_primitives' term takes the "
                 "sphere's centre as a point obstacle")
    for r in rows:
        if "error" not in r and r["finite"] < r["rollouts"]:
            lines.append(f"{r['library']} {r['variant']}: {r['rollouts'] - r['finite']} of {r['rollouts']} rollouts "
                         "not finite (counted as colliding, end error infinite)")
    return "\n".join(lines)


def goals(rows) -> list[dict]:
    """100 % collision-free, end error <= the peer's, >= 5x faster, for our default term."""
    from drake_dmp.dmp.rollout import DEFAULT_COUPLING

    ours = next((r for r in rows if r["library"] == "drake-dmp" and r["variant"] == DEFAULT_COUPLING
                 and "error" not in r), None)
    peer = [r for r in rows if r["library"] == "movement_primitives" and "error" not in r]
    out = [{"goal": f"obstacles: collision-free ({DEFAULT_COUPLING})", "target": "= 100 %",
            "value": None if ours is None else ours["collision_free"],
            "met": None if ours is None else ours["collision_free"] == 1.0}]
    if ours is None or not peer:
        return out + [{"goal": "obstacles: end error vs peer", "target": "<= 1", "value": None, "met": None},
                      {"goal": "obstacles: speed vs peer", "target": ">= 5x", "value": None, "met": None}]
    best_end = min(peer, key=lambda r: r["end_median"])
    fastest = min(peer, key=lambda r: r["time_s"])
    end_ratio = ours["end_median"] / best_end["end_median"]
    speed = fastest["time_s"] / ours["time_s"]
    out.append({"goal": "obstacles: median end error ours/peer", "target": "<= 1.000", "value": end_ratio,
                "met": end_ratio <= 1.0, "note": f"peer row with the smallest: {best_end['variant']}"})
    out.append({"goal": "obstacles: time per rollout peer/ours", "target": ">= 5.000", "value": speed,
                "met": speed >= 5.0, "note": f"peer's fastest row: {fastest['variant']}"})
    return out
