"""Section ``profile``: where our fit and rollout spend their time (cProfile, top lines)."""

from __future__ import annotations

import cProfile
import io
import pstats

import bench_common as bc
import bench_ours as ours


def _top(fn, calls: int, lines: int) -> str:
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(calls):
        fn()
    prof.disable()
    buf = io.StringIO()
    stats = pstats.Stats(prof, stream=buf).strip_dirs().sort_stats("tottime")
    stats.print_stats(lines)
    text = buf.getvalue()
    start = text.find("   ncalls")
    return text[start:] if start >= 0 else text


def profile(calls: int = 20, lines: int = 12, n_basis: int = 800) -> dict:
    demo = bc.translation_demo()
    pose = bc.pose_demo()
    model = ours.fit(demo.t, demo.positions, n_basis)
    pmodel = ours.fit(pose.t, pose.positions, n_basis, pose.rotations)
    out = {
        f"fit n={n_basis} x{calls}": _top(lambda: ours.fit(demo.t, demo.positions, n_basis), calls, lines),
        f"rollout n={n_basis} x{calls}": _top(lambda: ours.rollout(model), calls, lines),
        f"pose rollout n={n_basis} x{calls}": _top(lambda: ours.rollout(pmodel), calls, lines),
    }
    if ours.diagram_available() is None:  # the Drake path: where a Python LeafSystem's time goes
        pquat = ours.fit(pose.t, pose.positions, 100, pose.rotations)
        out["diagram pose rollout n=100 (RK3) x2"] = _top(lambda: ours.simulate(pquat), 2, lines)
    return out
