"""Sections ``scaling`` and ``memory``: how our fit and rollout grow, and a fit's peak memory.

* against the basis count ``n`` (50 ... 1000) on the 500-sample demonstration: fit and rollout
  (500 samples) of ours, and the fit of both peers for comparison;
* against the sample count ``T`` (100 ... 100 000) with ``n = 100``: fit on a ``T``-sample
  demonstration of the same function and a ``T``-sample rollout (ours only: pydmps' fit
  interpolates sample by sample in Python and movement_primitives forms an ``n x T`` design
  matrix, neither meant for this range);
* the growth exponent ``k`` of ``time ~ size^k`` (least squares on the log-log points);
* ``memory``: the ``tracemalloc`` peak of one fit with ``n = 800`` on 100 000 samples, with the
  arrays of the demonstration already allocated (numpy reports its buffers to tracemalloc).
"""

from __future__ import annotations

import logging
import tracemalloc

import bench_common as bc
import bench_ours as ours
import bench_peers as peers
import numpy as np

log = logging.getLogger("drake_dmp.bench")

BASIS_COUNTS = (50, 100, 200, 400, 800, 1000)
SAMPLE_COUNTS = (100, 1_000, 10_000, 100_000)


def growth_exponent(sizes, times) -> float:
    sizes, times = np.asarray(sizes, float), np.asarray(times, float)
    ok = np.isfinite(times) & (times > 0)
    if ok.sum() < 2:
        return float("nan")
    return float(np.polyfit(np.log(sizes[ok]), np.log(times[ok]), 1)[0])


def _safe(fn, repeats):
    try:
        return bc.time_calls(fn, repeats)[0].median
    except Exception as exc:  # noqa: BLE001 - recorded as NaN with a warning
        log.warning("scaling measurement failed: %s", exc)
        return float("nan")


def scaling(repeats: int) -> dict:
    demo = bc.translation_demo()
    t, y = demo.t, demo.positions
    by_basis = []
    for n in BASIS_COUNTS:
        model = ours.fit(t, y, n)
        row = {"n": n,
               "fit_s": _safe(lambda n=n: ours.fit(t, y, n), repeats),
               "rollout_s": _safe(lambda m=model: ours.rollout(m), repeats),
               "pydmps_fit_s": _safe(lambda n=n: peers.pydmps_fit(t, y, n), max(3, repeats // 4)),
               "mp_fit_s": _safe(lambda n=n: peers.mp_fit(t, y, n), max(3, repeats // 4))}
        log.info("scaling basis %s", row)
        by_basis.append(row)
    by_samples = []
    for count in SAMPLE_COUNTS:
        d = bc.translation_demo(count)
        reps = repeats if count <= 10_000 else max(3, repeats // 4)
        model = ours.fit(d.t, d.positions, 100)
        row = {"samples": count,
               "fit_s": _safe(lambda d=d: ours.fit(d.t, d.positions, 100), reps),
               "rollout_s": _safe(lambda m=model, c=count: ours.rollout(m, c), reps)}
        log.info("scaling samples %s", row)
        by_samples.append(row)
    exps = {
        "fit_vs_basis": growth_exponent(BASIS_COUNTS, [r["fit_s"] for r in by_basis]),
        "rollout_vs_basis": growth_exponent(BASIS_COUNTS, [r["rollout_s"] for r in by_basis]),
        "pydmps_fit_vs_basis": growth_exponent(BASIS_COUNTS, [r["pydmps_fit_s"] for r in by_basis]),
        "mp_fit_vs_basis": growth_exponent(BASIS_COUNTS, [r["mp_fit_s"] for r in by_basis]),
        "fit_vs_samples": growth_exponent(SAMPLE_COUNTS, [r["fit_s"] for r in by_samples]),
        "rollout_vs_samples": growth_exponent(SAMPLE_COUNTS, [r["rollout_s"] for r in by_samples]),
    }
    return {"by_basis": by_basis, "by_samples": by_samples, "exponents": exps}


def memory(n_basis: int = 800, n_samples: int = 100_000) -> dict:
    d = bc.translation_demo(n_samples)
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        ours.fit(d.t, d.positions, n_basis)
        peak = tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
    input_bytes = d.t.nbytes + d.positions.nbytes
    out = {"n": n_basis, "samples": n_samples, "peak_bytes": int(peak),
           "input_bytes": int(input_bytes), "peak_over_input": peak / input_bytes,
           "dense_activation_bytes": n_samples * n_basis * 8}
    log.info("memory %s", out)
    return out
