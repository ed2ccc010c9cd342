"""Checks that the benchmark harness measures what it says (run on demand, with the [bench] extra):

    python -m pytest -o addopts="" tests/benchmarks/test_harness.py -q

(the default test run ignores ``tests/benchmarks``).  Budget: ~10 s.
"""

from __future__ import annotations

import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_common as bc
import bench_peers as peers
import bench_scaling

vec3 = st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3)


@settings(max_examples=60, deadline=None)
@given(vec3, vec3)
def test_rotation_angle_matches_scipy(a, b):
    ra, rb = Rotation.from_rotvec(a), Rotation.from_rotvec(b)
    want = (ra.inv() * rb).magnitude()
    got = bc.rotation_angles(ra.as_matrix()[None], rb.as_matrix()[None])[0]
    assert got == pytest.approx(want, abs=1e-7)


@settings(max_examples=30, deadline=None)
@given(st.floats(0.3, 3.0), st.floats(1e-3, 1e3))
def test_growth_exponent_recovers_power_law(k, scale):
    sizes = np.array([50, 100, 200, 400, 800])
    assert bench_scaling.growth_exponent(sizes, scale * sizes**k) == pytest.approx(k, rel=1e-9)


def test_translation_errors_of_the_demo_itself_are_zero():
    demo = bc.translation_demo()
    err = bc.translation_errors(demo.t, demo.positions)
    assert err["rms"] < 1e-15 and err["end"] < 1e-15 and err["samples"] == bc.N_SAMPLES


def test_errors_measure_a_known_offset():
    demo = bc.translation_demo()
    err = bc.translation_errors(demo.t, demo.positions + [0.003, 0.0, 0.004])
    assert err["rms"] == pytest.approx(0.005) and err["end"] == pytest.approx(0.005)


def test_pydmps_samples_belong_to_the_times_we_assign():
    """pydmps records the state after each step: its sample k is at (k + 1) dt, not k dt."""
    demo = bc.translation_demo()
    dmp = peers.pydmps_fit(demo.t, demo.positions, 100)
    t, y = peers.pydmps_rollout(dmp, bc.DURATION)
    assert len(y) == bc.N_SAMPLES and t[-1] == pytest.approx(bc.DURATION)
    ours = bc.translation_errors(t, y)["rms"]
    shifted = bc.translation_errors(t - t[0], y)["rms"]
    assert ours < shifted


def test_movement_primitives_gives_exactly_the_samples_asked_for():
    demo = bc.translation_demo()
    dmp = peers.mp_fit(demo.t, demo.positions, 50)
    t, y = peers.mp_rollout(dmp, "rk4-cython")
    assert len(t) == len(y) == bc.N_SAMPLES
    assert t[0] == 0.0 and t[-1] == pytest.approx(bc.DURATION, abs=1e-9)


def test_timing_takes_the_median_of_the_repeats():
    calls = []
    timing, result = bc.time_calls(lambda: calls.append(1) or len(calls), repeats=5, warmup=2)
    assert len(timing.times) == 5 and result == 7 and timing.median > 0


def test_bench_command_finds_the_harness_and_explains_when_it_cannot(tmp_path):
    from drake_dmp.cli import bench

    assert bench.find_harness(Path(__file__).resolve().parents[2]).name == "run.py"
    assert bench.harness_argv(SimpleNamespace(json="x.json", quick=True, only=["pose"], repeats=4,
                                              blas_threads=None, durations=["1", "10"], verbose=False)) == [
        "--json", "x.json", "--quick", "--only", "pose", "--repeats", "4", "--durations", "1", "10"]
    real = bench.Path(bench.__file__)
    try:
        bench.__file__ = str(tmp_path / "drake_dmp" / "cli" / "bench.py")  # pretend: installed elsewhere
        with pytest.raises(FileNotFoundError, match="source checkout"):
            bench.find_harness(tmp_path)
    finally:
        bench.__file__ = str(real)


def test_goals_are_checked_per_demonstration_span():
    """Rows of the 1-s and the 10-s demo never mix: each span gets its own goal lines."""
    import bench_report as rep

    def row(lib, variant, dur, rollout, rms, fit=None):
        r = {"section": "translation", "library": lib, "variant": variant, "n": 100, "duration": dur,
             "rollout_s": rollout, "rms": rms}
        return r if fit is None else {**r, "fit_s": fit}

    rows = [row("drake-dmp", "api", 1.0, 0.002, 1e-4, 0.001), row("pydmps", "0.2 euler", 1.0, 0.01, 1e-3, 0.01),
            row("drake-dmp", "api", 10.0, 0.002, 1e-2, 0.001), row("pydmps", "0.2 euler", 10.0, 0.01, 1e-3, 0.01)]
    got = {g["goal"]: g["met"] for g in rep.goals({"translation": rows})}
    assert got["translational rollout n=100, T=1 s"] is True
    assert got["translational rollout n=100, T=10 s"] is False  # slower-than-best RMS on the 10-s demo


def test_a_bad_duration_is_a_usage_error(capsys):
    import run

    with pytest.raises(SystemExit) as exc:
        run.main(["--durations", "0", "--only", "sweep"])
    assert exc.value.code == 2 and "positive number of seconds" in capsys.readouterr().err


def test_plots_draw_what_was_measured_and_skip_the_rest(tmp_path):
    import bench_plots

    rows = [{"section": "translation", "library": lib, "variant": "v", "n": 100, "duration": 1.0,
             "rollout_s": t, "rms": e} for lib, t, e in (("drake-dmp", 0.002, 4e-4), ("pydmps", 0.009, 1.6e-3))]
    made = bench_plots.write_all({"translation": rows}, tmp_path / "figs")
    assert [p.name for p in made] == ["dmp_speed_accuracy.png"]
    assert made[0].stat().st_size > 10_000  # a rendered PNG, not an empty file
