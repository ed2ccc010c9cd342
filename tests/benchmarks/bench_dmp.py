"""Sections ``translation`` and ``pose``: fit and 500-sample rollout, ours against the peers.

Each row: library, variant (integrator/path), ``n`` basis functions, median fit time, median
rollout time, RMS and end error (see :mod:`bench_common` for how errors are measured).

Side by side: all contenders of one section and basis count are timed *round-robin* (repeat 1
of every contender, then repeat 2 ...), so a burst of load from other jobs on the shared machine
hits all of them alike instead of spoiling one contender's whole series.

Diagram rows time the Diagram build alone (``build_s``) and ``simulate_dmp(model)`` as a whole
(``rollout_s``; it builds its own Diagram, because a Drake Diagram can be added to one parent
only, so ``simulate_dmp`` cannot be handed the same Diagram twice).  The exact step's rows come
twice: ``... cold`` clears ``simulate_dmp``'s kept runs before each call (build, Simulator and
run: a model's first rollout), the plain row repeats the call (the kept run, reset and run again).  A contender whose library
is missing or raises keeps its row, with the error text: a table never silently drops one.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import bench_common as bc
import bench_ours as ours
import bench_peers as peers

log = logging.getLogger("drake_dmp.bench")


@dataclass
class Contender:
    section: str
    library: str
    variant: str
    n: int
    fit: object            # () -> model (or Diagram)
    roll: object           # (model) -> output
    errors: object         # (output) -> dict of errors
    time_fit: bool = True
    fit_key: str = "fit_s"
    stats: dict | None = None
    row: dict = field(default_factory=dict)
    model: object = None
    fit_t: bc.Timing = field(default_factory=bc.Timing)
    roll_t: bc.Timing = field(default_factory=bc.Timing)

    def __post_init__(self):
        self.row = {"section": self.section, "library": self.library, "variant": self.variant, "n": self.n}

    def fail(self, exc):
        log.warning("%s %s %s n=%d failed: %s", self.section, self.library, self.variant, self.n, exc)
        self.row["error"] = f"{type(exc).__name__}: {exc}"


def _timed(c: Contender, fn, timing: bc.Timing):
    try:
        t, out = bc.time_calls(fn, 1, warmup=0)
        timing.times += t.times
        return out
    except Exception as exc:  # noqa: BLE001 - a failing contender is reported, not hidden
        c.fail(exc)
        return None


def run_round_robin(contenders: list[Contender], repeats: int) -> list[dict]:
    """Warm up each contender, then time fits and rollouts round-robin; return the rows."""
    live = []
    for c in contenders:
        try:
            c.model = c.fit()  # warm-up (and the model the rollouts use)
            out = c.roll(c.model)
            c.row.update(c.errors(out))
            live.append(c)
        except Exception as exc:  # noqa: BLE001
            c.fail(exc)
    for _ in range(repeats):
        for c in [c for c in live if c.time_fit and "error" not in c.row]:
            _timed(c, c.fit, c.fit_t)
    for _ in range(repeats):
        for c in [c for c in live if "error" not in c.row]:
            _timed(c, lambda c=c: c.roll(c.model), c.roll_t)
    for c in live:
        if "error" in c.row:
            continue
        if c.time_fit:
            c.row[c.fit_key], c.row[c.fit_key.replace("_s", "_iqr")] = c.fit_t.median, c.fit_t.spread
        c.row["rollout_s"], c.row["rollout_iqr"] = c.roll_t.median, c.roll_t.spread
        if c.stats is not None:
            c.row["integrator_stats"] = {k: v for k, v in c.stats.items() if k != "wall_time"}
        log.info("%s", {k: v for k, v in c.row.items() if not k.endswith("iqr")})
    return [c.row for c in contenders]


def _err_traj(tr):
    return bc.translation_errors(*ours.traj_positions(tr))


def _err_pair(ty):
    return bc.translation_errors(*ty)


#: The exact fixed step's variants (``simulate_dmp(integrator="exact", **options)``): all C++; the goal
#: input (Python forcing per step); phase stopping (Python phase and forcing); both inputs live.
EXACT_VARIANTS = {"exact": {}, "exact goal": {"goal_port": True}, "exact phase-stop": {"phase_stop_gain": 1.0},
                  "exact live": {"goal_port": True, "phase_stop_gain": 1.0}}


def _simulate(model, integrator, stats, options, cold: bool = False):
    from drake_dmp.systems.simulate import clear_cache, simulate_dmp

    if cold:  # the first call for this model and options: builds the Diagram and its Simulator
        clear_cache()
    kw = {} if integrator is None else {"integrator": integrator}
    return simulate_dmp(model, bc.DURATION, bc.N_SAMPLES, stats=stats, **kw, **options)


def _diagram_contenders(section, n, model, integrators, err_fn, exact=()):
    """Diagram rows: ``integrators`` (None: the default RK3) and the :data:`EXACT_VARIANTS` named in
    ``exact`` (build time not timed: ``simulate_dmp`` builds its own Diagram, timed in ``rollout_s``)."""
    why = ours.diagram_available()
    if why is not None:
        c = Contender(section, "drake-dmp", "diagram", n, None, None, None)
        c.row["error"] = why
        return [c]
    out = []
    for integ in integrators:
        stats: dict = {}
        out.append(Contender(section, "drake-dmp", "diagram " + (integ or "default"), n,
                             lambda m=model, i=integ: ours.build_diagram(m, i),
                             lambda _d, m=model, i=integ, s=stats: ours.simulate(m, integrator=i, stats=s),
                             err_fn, fit_key="build_s", stats=stats))
    continuous = {}
    for name in exact:
        for cold in (True, False):
            stats = {}
            out.append(Contender(section, "drake-dmp", "diagram " + name + (" cold" if cold else ""), n,
                                 lambda m=model: m,
                                 lambda m, s=stats, o=EXACT_VARIANTS[name], c=cold: _simulate(m, "exact", s, o, c),
                                 lambda tr, m=model: {**err_fn(tr), **_vs_continuous(m, tr, continuous)},
                                 time_fit=False, stats=stats))
    return out


def _vs_continuous(model, traj, cache: dict) -> dict:
    """``max_vs_rk`` (m) and ``rot_max_vs_rk`` (rad): the largest deviation from the continuous solution
    (the numpy rollout's solve_ivp reference on the same samples)."""
    if "ref" not in cache:
        cache["ref"] = model.rollout(duration=bc.DURATION, samples=bc.N_SAMPLES, method="rk")
    ref = cache["ref"]
    out = {"max_vs_rk": float(abs(traj.positions - ref.positions).max())}
    if ref.orientations is not None:
        out["rot_max_vs_rk"] = float(bc.rotation_angles(ref.orientations, traj.orientations).max())
    return out


def translation(repeats: int, basis_counts=(100, 800)) -> list[dict]:
    demo = bc.translation_demo()
    t, y = demo.t, demo.positions
    rows = []
    for n in basis_counts:
        group = [Contender("translation", "drake-dmp", "api", n, lambda n=n: ours.fit(t, y, n), ours.rollout,
                           _err_traj)]
        try:
            group += _diagram_contenders("translation", n, ours.fit(t, y, n), (None, "thesis"), _err_traj,
                                         exact=tuple(EXACT_VARIANTS))
        except Exception as exc:  # noqa: BLE001 - our fit failing is shown in the api row already
            log.warning("no Diagram rows: %s", exc)
        group.append(Contender("translation", "pydmps", "0.2 euler", n, lambda n=n: peers.pydmps_fit(t, y, n),
                               lambda m: peers.pydmps_rollout(m, float(t[-1])), _err_pair))
        steps = peers.mp_steps()
        for step in steps:  # the fit does not depend on the integrator: timed once
            group.append(Contender("translation", "movement_primitives", step, n,
                                   lambda n=n: peers.mp_fit(t, y, n),
                                   lambda m, s=step: peers.mp_rollout(m, s), _err_pair,
                                   time_fit=step == steps[0]))
        rows += run_round_robin(group, repeats)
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
    for n in basis_counts:
        group = [Contender("pose", "drake-dmp", f"api {kind}", n,
                           lambda k=kind, n=n: ours.fit(t, y, n, r, orientation=k), ours.rollout, err_ours)
                 for kind in ("quaternion", "log_quaternion", "matrix")]
        try:
            group += _diagram_contenders("pose", n, ours.fit(t, y, n, r, orientation="quaternion"), (None,),
                                         err_ours)
            # the exact step serves the linear orientation kinds: log_quaternion (nothing live)
            group += _diagram_contenders("pose", n, ours.fit(t, y, n, r, orientation="log_quaternion"), (),
                                         err_ours, exact=("exact", "exact phase-stop"))
        except Exception as exc:  # noqa: BLE001
            log.warning("no Diagram rows: %s", exc)
        group.append(Contender("pose", "movement_primitives", "CartesianDMP (its defaults)", n,
                               lambda n=n: peers.mp_cartesian_fit(t, y, q, n), peers.mp_cartesian_rollout, err_mp))
        rows += run_round_robin(group, repeats)
    return rows
