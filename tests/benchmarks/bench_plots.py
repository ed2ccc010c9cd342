"""Figures of a benchmark run (``run.py --plots DIR``): what the tables say, to look at.

* ``dmp_speed_accuracy.png``: rollout time against RMS imitation error of every contender, one
  panel per demonstration span and basis count (lower left is better: faster and more accurate);
  the goal's box (half the fastest peer's time, the best peer's RMS) is drawn in each panel;
* ``scaling.png``: fit and rollout time against the basis count (with the peers' fits) and
  against the sample count, log-log, with the fitted growth exponents in the legend;
* ``station.png``: real-time factor of each task (wall clock and per CPU second) against the 3x
  goal, and the sweep's wall time on 1 and 2 workers.

Only the sections that were measured are drawn; a figure without data is not written.
"""

from __future__ import annotations

from pathlib import Path

COLORS = {"drake-dmp": "tab:blue", "pydmps": "tab:orange", "movement_primitives": "tab:green"}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def speed_accuracy(rows, path: Path) -> Path | None:
    rows = [r for r in rows if "error" not in r and r.get("rms") is not None and r.get("rollout_s")]
    order = {"translation": 0, "pose": 1}
    panels = sorted({(r["section"], r.get("duration"), r["n"]) for r in rows},
                    key=lambda k: (order.get(k[0], 2), k[1] or 0, k[2]))
    if not panels:
        return None
    plt = _pyplot()
    cols = 2
    nrows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(6.2 * cols, 4.2 * nrows), squeeze=False)
    for ax, (section, dur, n) in zip(axes.flat, panels):
        these = [r for r in rows if (r["section"], r.get("duration"), r["n"]) == (section, dur, n)]
        key = "rot_rms" if section == "pose" else "rms"
        for r in these:
            err = r.get(key)
            if err is None:
                continue
            ax.scatter(r["rollout_s"] * 1e3, err, color=COLORS.get(r["library"], "gray"), s=36, zorder=3)
            ax.annotate(f"{r['library'].replace('movement_primitives', 'mp')} {r['variant']}",
                        (r["rollout_s"] * 1e3, err), fontsize=7, xytext=(4, 2), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        peers = [r for r in these if r["library"] != "drake-dmp" and r.get(key) is not None]
        if peers:  # the goal region: faster than the limit (and, for translation, at most the best RMS)
            fastest = min(p["rollout_s"] for p in peers) * 1e3
            limit = 0.1 * fastest if section == "pose" else 0.5 * fastest
            (x0, _), (y0, y1) = ax.get_xlim(), ax.get_ylim()
            x0 = min(x0, 0.5 * limit)
            top = min(p[key] for p in peers) if section == "translation" else y1
            ax.fill_between([x0, limit], y0, top, color="tab:green", alpha=0.12, lw=0, zorder=1)
            ax.text(x0 * 1.05, y0 * 1.05, "goal", fontsize=7, color="tab:green", va="bottom")
            ax.set_xlim(x0, None)
            ax.set_ylim(y0, y1)
        ax.set_xlabel("rollout time, median [ms]")
        ax.set_ylabel("rotation RMS [rad]" if section == "pose" else "RMS error [m]")
        span = "" if dur is None else f", t in [0, {dur:g}] s"
        ax.set_title(f"{section}, n = {n}{span}", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def scaling(sc, path: Path) -> Path | None:
    if not sc or not sc.get("by_basis"):
        return None
    plt = _pyplot()
    ex = sc.get("exponents", {})
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    nb = [r["n"] for r in sc["by_basis"]]
    for key, label, color, exp in (("fit_s", "drake-dmp fit", "tab:blue", "fit_vs_basis"),
                                   ("rollout_s", "drake-dmp rollout", "tab:cyan", "rollout_vs_basis"),
                                   ("pydmps_fit_s", "pydmps fit", "tab:orange", "pydmps_fit_vs_basis"),
                                   ("mp_fit_s", "movement_primitives fit", "tab:green", "mp_fit_vs_basis")):
        a.loglog(nb, [r[key] * 1e3 for r in sc["by_basis"]], "o-", color=color,
                 label=f"{label} (k = {ex.get(exp, float('nan')):.2f})")
    a.set_xlabel("basis functions n (500 samples)")
    a.set_ylabel("time, median [ms]")
    a.legend(fontsize=8)
    a.grid(True, which="both", alpha=0.3)
    ns = [r["samples"] for r in sc["by_samples"]]
    b.loglog(ns, [r["fit_s"] * 1e3 for r in sc["by_samples"]], "o-", color="tab:blue",
             label=f"fit (k = {ex.get('fit_vs_samples', float('nan')):.2f})")
    b.loglog(ns, [r["rollout_s"] * 1e3 for r in sc["by_samples"]], "o-", color="tab:cyan",
             label=f"rollout of as many samples (k = {ex.get('rollout_vs_samples', float('nan')):.2f})")
    b.set_xlabel("samples T (n = 100)")
    b.set_ylabel("time, median [ms]")
    b.legend(fontsize=8)
    b.grid(True, which="both", alpha=0.3)
    fig.suptitle("drake-dmp scaling (time ~ size^k)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def station(results, path: Path) -> Path | None:
    tasks = [t for t in results.get("tasks", {}).get("tasks", []) if t.get("rtf") is not None]
    sweep = results.get("sweep")
    if not tasks and not sweep:
        return None
    plt = _pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4), gridspec_kw={"width_ratios": [2, 1]})
    names = [t["task"] for t in tasks]
    x = range(len(names))
    a.bar([i - 0.27 for i in x], [t["rtf"] for t in tasks], 0.27, label="wall clock")
    a.bar(list(x), [t.get("rtf_cpu") or 0.0 for t in tasks], 0.27, label="per CPU second")
    a.bar([i + 0.27 for i in x], [t.get("limit_rtf") or 0.0 for t in tasks], 0.27, color="tab:gray",
          label="station-limit (plant alone, wall)")
    a.axhline(8.0, color="k", ls="--", lw=0.8, label="goal 8x")
    a.set_xticks(list(x), names)
    a.set_ylabel("real-time factor")
    a.legend(fontsize=8)
    a.set_title("task simulations (contact, diff IK, DMP)", fontsize=10)
    if sweep:
        b.bar(["1 worker", "2 workers"], [sweep["wall_1"], sweep["wall_2"]], color=["tab:gray", "tab:blue"])
        b.set_ylabel("sweep wall time [s]")
        b.set_title(f"validation sweep, {sweep['cases']} cases: speedup {sweep['speedup']:.2f}", fontsize=10)
    else:
        b.set_visible(False)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_all(results, folder) -> list[Path]:
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    rows = results.get("translation", []) + results.get("pose", [])
    made = [speed_accuracy(rows, folder / "dmp_speed_accuracy.png"),
            scaling(results.get("scaling"), folder / "scaling.png"),
            station(results, folder / "station.png")]
    return [p for p in made if p is not None]
