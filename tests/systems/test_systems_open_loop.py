"""The open-loop exact step (one C++ AffineSystem fed the precomputed forcing) against the
builder's DmpDiagram, and the runs simulate_dmp keeps: a kept run gives what a fresh build gives."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import drake_dmp
from drake_dmp.demonstrations.types import Demonstration
from drake_dmp.systems import simulate
from drake_dmp.systems.builder import build_dmp_diagram
from drake_dmp.systems.open_loop import covers
from drake_dmp.systems.simulate import clear_cache, simulate_dmp


def options(model, shift: float = 1.0):
    out = {"duration": 1.5, "samples": 301, "goal": model.translation.goal + shift * np.array([0.2, -0.1, 0.3]),
           "start": model.translation.start + shift * np.array([0.05, 0.0, -0.02]),
           "start_velocity": shift * np.array([0.1, -0.2, 0.0])}
    if model.orientation is not None:
        out["goal_orientation"] = Rotation.from_rotvec(shift * np.array([0.2, -0.3, 0.1])).as_matrix() @ model.orientation.goal
        out["start_angular_velocity"] = shift * np.array([0.0, 0.3, -0.1])
    return out


def assert_same(a, b, tol: float = 1e-9):
    assert np.allclose(a.t, b.t, rtol=0, atol=1e-12)
    for name in ("positions", "velocities", "accelerations", "orientations", "angular_velocities", "phase"):
        x, y = getattr(a, name), getattr(b, name)
        assert (x is None) == (y is None), name
        if x is not None:
            assert np.abs(np.asarray(x) - np.asarray(y)).max() < tol, name


def stepped(model, o, **build):
    """The builder's exact DmpDiagram, sampled by stepping (the Diagram a station would hold)."""
    o = dict(o)
    duration, samples = o.pop("duration"), o.pop("samples")
    diagram = build_dmp_diagram(model, duration=duration, time_step=duration / (samples - 1), step="exact", **o, **build)
    return simulate_dmp(diagram, duration, samples, integrator="exact")


def test_open_loop_is_the_builders_exact_diagram(fitted):
    """Translation and a log_quaternion orientation from a new start, goal and velocities: the
    open-loop run samples what the DmpDiagram does (outputs, derived acceleration and phase)."""
    model = fitted("log_quaternion")
    o = options(model)
    assert covers(model, {}) and not covers(model, {"goal_port": True}) and not covers(fitted("axes"), {})
    clear_cache()
    assert_same(simulate_dmp(model, integrator="exact", **o), stepped(model, o))
    at_rest = {k: v for k, v in o.items() if "velocity" not in k}
    ref = model.rollout(method="rk", **at_rest)
    assert np.abs(simulate_dmp(model, integrator="exact", **at_rest).positions - ref.positions).max() < 1e-6


def test_kept_runs_give_fresh_results(fitted, random_model, pose_demo):
    """Two models and two starts through the kept runs, in turns, equal fresh builds; a model changed
    in place is simulated anew; the variants with inputs are kept too, the oldest runs dropped."""
    models = [fitted("log_quaternion"), random_model(4, kind="log_quaternion")]
    cases = [(m, options(m, shift), build) for m in models for shift in (0.0, 1.0)
             for build in ({}, {"phase_stop_gain": 1.0})]
    translation = drake_dmp.fit(Demonstration(pose_demo.t, pose_demo.positions), n_basis=30)
    cases += [(translation, options(translation, shift), {"phase_stop_gain": 1.0, "goal_port": True})
              for shift in (0.0, 1.0)]
    clear_cache()
    fresh = [stepped(m, o, **b) for m, o, b in cases]
    for _ in range(2):
        for (m, o, b), ref in zip(cases, fresh):
            assert_same(simulate_dmp(m, integrator="exact", **o, **b), ref)
    assert len(simulate._RUNS) == min(len(cases), simulate.CACHED_RUNS)
    model = random_model(5, kind="log_quaternion")
    o = options(model)
    first = simulate_dmp(model, integrator="exact", **o)
    model.translation.weights[:] *= 0.5
    changed = simulate_dmp(model, integrator="exact", **o)
    assert np.abs(changed.positions - first.positions).max() > 1e-3
    assert_same(changed, stepped(model, o))


def test_kept_thesis_runs_reset_their_statistics(fitted):
    model = fitted("axes")
    clear_cache()
    counts = []
    for _ in range(2):
        stats = {}
        simulate_dmp(model, 1.0, 101, integrator="thesis", stats=stats)
        counts.append(stats["discrete_updates"])
    assert counts[0] == counts[1] == 100
    with pytest.raises(TypeError):
        simulate_dmp(model, integrator="exact", no_such_option=1)
