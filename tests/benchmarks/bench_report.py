"""The printed tables and the goal checks from the measured results.

Ratios are *ours / peer* measured side by side in the same run: below 1 means drake-dmp is
faster, ``0.10`` means ten times faster.  The reference "ours" of a peer row is the Python-API
row of the same section and basis count (``api`` for translation, ``api quaternion`` for pose,
the same representation as CartesianDMP).
"""

from __future__ import annotations

import math

TRANSLATION_PEERS = ("pydmps", "movement_primitives")


def _ms(v):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v * 1e3:9.2f}"


def _sci(v):
    return "-" if v is None else f"{v:8.1e}"


def _ratio(a, b):
    if a is None or b is None or not b or math.isnan(a) or math.isnan(b):
        return None
    return a / b


def _ours(rows, section, n, duration=None):
    want = "api" if section == "translation" else "api quaternion"
    for r in rows:
        if (r["section"] == section and r["n"] == n and r["library"] == "drake-dmp" and r["variant"] == want
                and r.get("duration") == duration):
            return r
    return None


def dmp_table(rows) -> str:
    head = (f"{'section':11} {'library':19} {'variant':31} {'n':>4} {'fit ms':>9} {'roll ms':>9} "
            f"{'RMS':>8} {'end':>8} {'rotRMS':>8} {'rotEnd':>8} {'fit o/p':>7} {'roll o/p':>8}")
    lines = [head, "-" * len(head)]
    for r in rows:
        if "error" in r:
            lines.append(f"{r['section']:11} {r['library']:19} {r['variant']:31} {r['n']:>4}  "
                         f"not measured: {r['error'][:70]}")
            continue
        fit = r.get("fit_s", r.get("build_s"))
        fit_txt = _ms(fit) if "fit_s" in r else (_ms(fit) + "b" if fit is not None else "-")
        fr = rr = ""
        if r["library"] != "drake-dmp":
            o = _ours(rows, r["section"], r["n"], r.get("duration"))
            if o is not None and "error" not in o:
                f = _ratio(o.get("fit_s"), r.get("fit_s"))
                g = _ratio(o.get("rollout_s"), r.get("rollout_s"))
                fr = f"{f:7.3f}" if f is not None else ""
                rr = f"{g:8.3f}" if g is not None else ""
        lines.append(f"{r['section']:11} {r['library']:19} {r['variant']:31} {r['n']:>4} {fit_txt:>9} "
                     f"{_ms(r.get('rollout_s')):>9} {_sci(r.get('rms')):>8} {_sci(r.get('end')):>8} "
                     f"{_sci(r.get('rot_rms')):>8} {_sci(r.get('rot_end')):>8} {fr:>7} {rr:>8}")
    lines.append("fit ms of diagram rows (suffix b) is the Diagram build time; errors in m and rad.")
    for r in rows:
        st = r.get("integrator_stats")
        if st and "error" not in r:
            evals, steps, upd = st.get("derivative_evaluations", 0), st.get("steps", 0), st.get("discrete_updates", 0)
            per = r["rollout_s"] / max(evals or upd, 1)
            lines.append(f"  {r['section']} {r['variant']} n={r['n']}: {evals} derivative evaluations, {steps} steps, "
                         f"{upd} discrete updates ({per * 1e6:.0f} us of wall time each)")
    return "\n".join(lines)


def _peer_rows(rows, section, n, libraries, duration=None):
    return [r for r in rows if r["section"] == section and r["n"] == n and r["library"] in libraries
            and "error" not in r and r.get("duration") == duration]


def _durations(rows) -> list:
    return list(dict.fromkeys(r.get("duration") for r in rows))


def _on(duration) -> str:
    return "" if duration is None else f", T={duration:g} s"


def _translation_goals(rows, dur) -> list[dict]:
    out = []
    o = _ours(rows, "translation", 800, dur)
    for lib, target in (("movement_primitives", 0.1), ("pydmps", 1 / 3)):
        peer = next((r for r in _peer_rows(rows, "translation", 800, (lib,), dur) if "fit_s" in r), None)
        val = _ratio(o and o.get("fit_s"), peer and peer.get("fit_s")) if o and "error" not in o else None
        out.append({"goal": f"fit n=800{_on(dur)} vs {lib}", "target": f"ours/peer <= {target:.3f}",
                    "value": val, "met": None if val is None else val <= target})
    for n in sorted({r["n"] for r in rows if r.get("duration") == dur}):
        o = _ours(rows, "translation", n, dur)
        peers = _peer_rows(rows, "translation", n, TRANSLATION_PEERS, dur)
        name = f"translational rollout n={n}{_on(dur)}"
        if not o or "error" in o or not peers:
            out.append({"goal": name, "target": "<= 0.5 fastest, RMS <= best", "value": None, "met": None})
            continue
        fastest = min(peers, key=lambda r: r["rollout_s"])
        best = min(peers, key=lambda r: r["rms"])
        val = o["rollout_s"] / fastest["rollout_s"]
        rms_ok = o["rms"] <= best["rms"]
        out.append({"goal": name, "target": "time/fastest <= 0.5 and RMS <= best",
                    "value": val, "met": val <= 0.5 and rms_ok,
                    "note": (f"fastest {fastest['library']} {fastest['variant']}; RMS ours {o['rms']:.1e} "
                             f"vs best {best['rms']:.1e} ({best['library']} {best['variant']})")})
    return out


def _diagram_goals(rows, section: str, dur) -> list[dict]:
    """The DMP Diagram's exact step against ``model.rollout`` (the api row) measured side by side:
    <= 3x with nothing connected, <= 10x with the inputs live, 1e-6 m / rad from the continuous solution."""
    out = []
    for n in sorted({r["n"] for r in rows if r.get("duration") == dur}):
        api = next((r for r in rows if r["section"] == section and r["n"] == n and r.get("duration") == dur
                    and r["library"] == "drake-dmp" and r["variant"].startswith("api") and "error" not in r), None)
        for variant, target in [(v + cold, t) for v, t in (("diagram exact", 3.0), ("diagram exact live", 10.0),
                                                           ("diagram exact phase-stop", 10.0))
                                for cold in (" cold", "")]:
            row = next((r for r in rows if r["section"] == section and r["n"] == n and r.get("duration") == dur
                        and r["variant"] == variant), None)
            if row is None or api is None:
                continue
            val = _ratio(row.get("rollout_s"), api.get("rollout_s")) if "error" not in row else None
            err = max(row.get("max_vs_rk", float("inf")), row.get("rot_max_vs_rk", 0.0)) if val is not None else None
            note = "" if err is None else f"max error vs the continuous solution {err:.1e} (goal <= 1e-6)"
            stats = row.get("integrator_stats") or {}
            steps = stats.get("discrete_updates", 0) * stats.get("steps_per_update", 1)
            if val is not None and steps:  # what the time is made of: the Simulator's steps
                what = "incl. the build" if variant.endswith(" cold") else "of the kept run"
                note += f"; {row['rollout_s'] / steps * 1e6:.0f} us per step {what}, api {api['rollout_s'] * 1e3:.2f} ms"
            out.append({"goal": f"{section} {variant} n={n}{_on(dur)} vs {api['variant']}",
                        "target": f"time/api <= {target:.0f}, error <= 1e-6", "value": val,
                        "met": None if val is None else bool(val <= target and err <= 1e-6), "note": note})
    return out


def goals(results) -> list[dict]:
    """Each goal: name, target, measured value, met (True/False/None when not measured), note."""
    out = []
    rows = results.get("translation", [])
    for dur in _durations(rows) or [None]:
        out += _translation_goals(rows, dur)
        out += _diagram_goals(rows, "translation", dur)
    prow = results.get("pose", [])
    for dur in _durations(prow):
        out += _diagram_goals([r for r in prow if "quaternion" not in r["variant"] or "log" in r["variant"]],
                              "pose", dur)
        for n in sorted({r["n"] for r in prow if r.get("duration") == dur}):
            o = _ours(prow, "pose", n, dur)
            peer = next(iter(_peer_rows(prow, "pose", n, ("movement_primitives",), dur)), None)
            val = _ratio(o and o.get("rollout_s"), peer and peer.get("rollout_s")) if o and "error" not in o else None
            note = ""
            if val is not None:
                note = f"rot RMS ours (quaternion) {o['rot_rms']:.1e} vs CartesianDMP {peer['rot_rms']:.1e} rad"
                log_q = next((r for r in prow if r["library"] == "drake-dmp" and r["variant"] == "api log_quaternion"
                              and r["n"] == n and r.get("duration") == dur and "error" not in r), None)
                if log_q is not None:
                    note += (f"; log_quaternion {log_q['rot_rms']:.1e} rad in "
                             f"{log_q['rollout_s'] / peer['rollout_s']:.3f} of its time")
            out.append({"goal": f"pose rollout n={n}{_on(dur)} vs CartesianDMP", "target": "ours/peer <= 0.100",
                        "value": val, "met": None if val is None else val <= 0.1, "note": note})
    for task in results.get("tasks", {}).get("tasks", []):
        rtf = task.get("rtf")
        out.append({"goal": f"station {task['task']} real-time factor", "target": ">= 3.0",
                    "value": rtf, "met": None if rtf is None else rtf >= 3.0, "note": task.get("note", "")})
        out.append({"goal": f"station {task['task']} real-time factor (speed goal)", "target": ">= 8.0",
                    "value": rtf, "met": None if rtf is None else rtf >= 8.0})
        frac, limit = task.get("of_limit"), task.get("limit_rtf")
        out.append({"goal": f"station {task['task']} of the station-limit", "target": ">= 0.70",
                    "value": frac, "met": None if frac is None else frac >= 0.7,
                    "note": "" if limit is None else f"plant alone replaying the run: {limit:.2f}x real time"})
    sweep = results.get("sweep")
    if sweep is not None:
        sp = sweep.get("speedup")
        out.append({"goal": "sweep 2 workers vs 1", "target": "speedup >= 1.8", "value": sp,
                    "met": None if sp is None else sp >= 1.8, "note": sweep.get("note", "")})
    return out


def goals_table(goal_rows) -> str:
    lines = [f"{'goal':46} {'target':38} {'value':>8}  status", "-" * 106]
    for g in goal_rows:
        v = "-" if g["value"] is None else f"{g['value']:8.3f}"
        status = {True: "MET", False: "NOT MET", None: "not measured"}[g["met"]]
        lines.append(f"{g['goal']:46} {g['target']:38} {v:>8}  {status}")
        if g.get("note"):
            lines.append(f"{'':48}{g['note']}")
    return "\n".join(lines)


def scaling_table(sc) -> str:
    lines = ["basis count (500 samples):",
             f"  {'n':>5} {'fit ms':>9} {'roll ms':>9} {'pydmps fit':>11} {'mp fit':>9}"]
    for r in sc["by_basis"]:
        lines.append(f"  {r['n']:>5} {_ms(r['fit_s'])} {_ms(r['rollout_s'])} {_ms(r['pydmps_fit_s']):>11} "
                     f"{_ms(r['mp_fit_s'])}")
    lines += ["sample count (n = 100; fit on T samples, T-sample rollout):",
              f"  {'T':>7} {'fit ms':>9} {'roll ms':>9}"]
    for r in sc["by_samples"]:
        lines.append(f"  {r['samples']:>7} {_ms(r['fit_s'])} {_ms(r['rollout_s'])}")
    ex = sc["exponents"]
    lines.append("growth exponents k (time ~ size^k): " + ", ".join(f"{k} {v:.2f}" for k, v in ex.items()))
    return "\n".join(lines)


def memory_line(m) -> str:
    return (f"peak memory of fit n={m['n']} on {m['samples']} samples: {m['peak_bytes'] / 2**20:.1f} MiB "
            f"({m['peak_over_input']:.1f}x the demo's arrays; a dense T x n activation matrix would be "
            f"{m['dense_activation_bytes'] / 2**20:.0f} MiB)")
