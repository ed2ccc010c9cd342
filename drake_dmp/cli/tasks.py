"""``drake-dmp simulate``, ``demo`` and ``validate``: the Baxter tasks from the command line.

``simulate`` runs one task once (exit 1 on failure), ``demo`` records, learns and replays push-one
with every artefact, ``validate`` sweeps tasks x perturbation sets x seeds.
"""

from __future__ import annotations

import json
import logging
import shutil
import sys
import time
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from ..fileio import plain
from ._args import bounded_count, floats

log = logging.getLogger(__name__)
TASKS = ("reach", "push-one", "push-two", "pick-place")
DEMO_START_OFFSET = (0.015, -0.01, 0.01, 0.0, 0.0, np.radians(4.0))  # the demo's modified start
WORKER_BYTES = 400e6  # a sweep worker process: Python, pydrake and one station simulation
CASE_BYTES = 4e3  # a sweep case and its result row; a seed is up to 4 tasks x 5 sets of them

WHOLE_DMP_HELP = ("run a push task from a perturbed start (--start-offset) as the thesis does, one DMP of the "
                  "whole demonstration, instead of the segment DMPs re-targeted at the scene's waypoints")

#: ``demo``'s video: width, height (pixels) and frame rate, small enough to add little to its runtime
#: (decisions: "Videos of a run").
DEMO_VIDEO = (480, 360, 12.0)


def to_json(obj, **kw) -> str:
    """Strict JSON (RFC 8259 has no NaN): non-finite floats become null, NumPy values plain."""
    return json.dumps(plain(obj), allow_nan=False, **kw)


def _say(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def _source(args, scenario, task):
    """(model, demonstration-like, segments) from --model / --demo, or a recorded scripted demo."""
    from ..demonstrations.io import load_demonstration
    from ..dmp.model import load
    from ..tasks.demonstrator import load_segments, record
    from ..tasks.execution import learn

    if args.model:
        model = load(args.model)
        return model, model.rollout(), None
    if args.demo:
        demo = load_demonstration(args.demo)
        return learn(demo, task), demo, load_segments(args.demo + ".segments.json")
    rec = record(task, scenario, args.seed)
    return learn(rec.demo, task), rec.demo, rec.segments


def simulate_command(args) -> int:
    from ..station.scenario import apply_overrides, box_obstacles, load_scenario, obstacle_overrides
    from ..tasks.execution import check_cubes_xy, execute
    from ..tasks.perturbations import Perturbation
    from ..tasks.scene import scene_geometry, task_scene

    t0 = time.perf_counter()
    scenario = load_scenario(args.scenario)
    check_cubes_xy(args.task, scene_geometry(task_scene(args.task, scenario)), args.cube_xy or ())
    boxes = tuple(tuple(b) for b in (args.obstacle or ()))
    if boxes:  # a box off the table or on a cube is refused before any recording
        apply_overrides(task_scene(args.task, scenario), obstacle_overrides(scenario, box_obstacles(boxes)),
                        source="--obstacle")
    camera = _video_camera(args)
    model, demo, segments = _source(args, scenario, args.task)
    pert = Perturbation("cli", args.seed, start_offset=tuple(args.start_offset or (0.0,) * 6),
                        cubes_xy=tuple(tuple(c) for c in (args.cube_xy or ())),
                        target_xy=tuple(args.target_xy) if args.target_xy else None, obstacles=boxes)
    meshcat, plans = _meshcat(args, np.asarray(demo.positions), pert), []
    with _video(args.video, camera) as video:
        out = execute(args.task, scenario, model, demo, pert, meshcat=meshcat, html=args.html, segments=segments,
                      coupling=args.phase_stop, video=video, avoid=not args.no_avoid, whole_dmp=args.whole_dmp,
                      on_plan=None if meshcat is None else _plan_shower(args, meshcat, demo, pert, plans))
    if video is not None:
        _say(f"wrote {video.path} ({video.frames} frames, {video.camera.width}x{video.camera.height} "
             f"at {video.camera.fps:g} fps)")
    if meshcat is not None:
        from ..reports.views import dress_run

        # the caption has the outcome now; a recorded run's path grows with the motion in the replay
        dressed = dress_run(meshcat, out, np.asarray(demo.positions), pert, planned=plans[-1] if plans else None,
                            recorded=bool(args.html))
    if args.html:
        from ..reports.replay import write_html

        write_html(meshcat, args.html, **dressed)
    if args.figures:
        for f in _figures(args.task, model, demo, demo, out, Path(args.figures), "this run"):
            _say(f"wrote {f}")
    result = out.as_json()
    if video is not None:
        c = video.camera
        result["video"] = {"path": str(video.path), "frames": video.frames, "width": c.width, "height": c.height,
                           "fps": c.fps}
    result["total_wall_seconds"] = time.perf_counter() - t0
    if args.json:
        print(to_json(result))
    else:
        print(f"{args.task}: {'success' if out.success else 'FAILURE'} {out.reason}".rstrip())
        for name, err in result["cube_errors"].items():
            print(f"  {name}: {1000 * err:.1f} mm from its slot in the target area")
        if out.reach is not None:
            print(f"  endpoint {1000 * out.reach.position_error:.1f} mm from grasp-ready, "
                  f"tool axis {out.reach.pointing_error_deg:.1f} deg from vertical")
        if out.min_clearance is not None:
            print(f"  closest approach of the robot to an obstacle {1000 * out.min_clearance:.1f} mm")
        print(f"  simulated {out.sim_seconds:.1f} s in {out.wall_seconds:.1f} s")
    if args.meshcat and sys.stdin.isatty():
        input(f"the run stays on {meshcat.web_url()}; press Enter to exit ")
    return 0 if out.success else 1


def _meshcat(args, demonstration, perturbation):
    """The Meshcat of ``--meshcat`` (live: its address is printed, the caption and the demonstration's
    path shown before the run) and/or ``--html`` (recorded); None without either."""
    if not (args.meshcat or args.html):
        return None
    from ..reports.replay import new_meshcat

    meshcat = new_meshcat()
    if args.meshcat:
        from ..reports.views import announce_run

        _say(f"watch the run at {meshcat.web_url()}")
        announce_run(meshcat, args.task, demonstration, perturbation)
    return meshcat


def _plan_shower(args, meshcat, demo, perturbation, plans):
    """``execute``'s ``on_plan``: keep the DMP's planned path (for the replay) and, live, show it
    before the run next to the demonstration's."""
    def show(planned):
        plans.append(planned)
        if args.meshcat:
            from ..reports.views import announce_run

            announce_run(meshcat, args.task, np.asarray(demo.positions), perturbation, planned)
    return show


def _video_camera(args):
    """The ``--video`` camera (its options and path checked before any work), or None."""
    if not args.video:
        return None
    from ..reports.video import check_video_path
    from ..station.video_camera import VideoCamera

    check_video_path(args.video)
    return VideoCamera(*args.video_size, fps=args.video_fps)


def _video(path, camera):
    """A video writer of ``camera`` into ``path`` (a context manager), or a null context."""
    import contextlib

    if camera is None:
        return contextlib.nullcontext()
    from ..reports.video import VideoWriter

    return VideoWriter(path, camera)


def video_size(text: str) -> tuple[int, int]:
    """``WIDTHxHEIGHT`` in pixels (argparse type of ``--video-size``)."""
    import argparse

    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not WIDTHxHEIGHT (e.g. 640x480)") from None
    return width, height


def _figures(task, model, demo, demo_run, res, folder: Path, what: str) -> list[Path]:
    """The thesis's figures of one run into ``folder``: ``paths.png`` (3-D path, x/y/z, Euler angles,
    rotation entries: demonstration vs DMP from the executed start) and ``monitor.png`` (the
    real-time monitor: executed coordinates, velocities and Euler angles, demonstration vs DMP run)."""
    from ..reports import task_figures

    executed = res.log.endpoint
    traj = model.rollout(start=executed.positions[0], start_orientation=executed.orientations[0],
                         samples=len(demo.t))
    return [task_figures.plot_paths(demo, traj, folder / "paths.png", f"{task}: demonstration vs DMP ({what})"),
            task_figures.plot_monitor(demo_run, executed, folder / "monitor.png",
                                      f"{task}: real-time monitor (executed, from the simulation logs)")]


def demo_command(args) -> int:
    """Record push-one, learn, replay (and film) from a modified start; figures, replays, video,
    diagrams into --out.  The video is MP4 when ffmpeg is installed, else GIF."""
    from ..demonstrations.io import save_demonstration
    from ..reports.replay import new_meshcat, write_diagram, write_html
    from ..reports.video import VideoWriter
    from ..reports.views import draw_paths, dress_run
    from ..station.scenario import load_scenario
    from ..station.video_camera import VideoCamera
    from ..station.visualization import show_caption
    from ..tasks.demonstrator import record, save_segments
    from ..tasks.execution import execute, learn
    from ..tasks.perturbations import Perturbation

    task = "push-one"
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    scenario = load_scenario("default")
    t0 = time.perf_counter()
    _say(f"[1/5] recording a scripted {task} demonstration (seed {args.seed}) on the default scene ...")
    mc = new_meshcat()
    rec = record(task, scenario, args.seed, meshcat=mc, recording=True)
    title = f"{task}: scripted demonstration (seed {args.seed})"
    legend = draw_paths(mc, demonstration=np.asarray(rec.demo.positions))
    show_caption(mc, title, legend=legend)
    files = [save_demonstration(rec.demo, out / "demonstration.csv"),
             write_html(mc, out / "demonstration.html", title=title, legend=legend)]
    save_segments(rec.segments, out / "demonstration.csv.segments.json")  # simulate --demo reads it
    files.append(out / "demonstration.csv.segments.json")
    _say(f"      {rec.demo.n_samples} samples over {rec.demo.duration:.1f} s")
    _say("[2/5] learning the DMP ...")
    model = learn(rec.demo, task)
    files.append(model.save(out / "model.json"))
    _say("[3/5] replaying it on Baxter from a modified start (and filming it) ...")
    mc2, plans = new_meshcat(), []
    pert = Perturbation("start", args.seed, start_offset=DEMO_START_OFFSET)
    with VideoWriter(out / "dmp_execution.mp4" if shutil.which("ffmpeg") else out / "dmp_execution.gif",
                     VideoCamera(*DEMO_VIDEO)) as video:
        res = execute(task, scenario, model, rec.demo, pert, meshcat=mc2, html=True, video=video, on_plan=plans.append)
    dressed = dress_run(mc2, res, np.asarray(rec.demo.positions), pert, planned=plans[-1] if plans else None,
                        recorded=True)
    files.append(write_html(mc2, out / "dmp_execution.html", **dressed))
    files.append(video.path)
    result = res.as_json()
    (out / "outcome.json").write_text(to_json(result, indent=2))
    files.append(out / "outcome.json")
    _say("[4/5] figures ...")
    files += _figures(task, model, rec.demo, rec.log.endpoint, res, out / "figures", "modified start")
    _say("[5/5] diagrams ...")
    files += write_diagram(res.diagram, out / "diagrams" / "push_one_dmp_station.dot")
    verdict = "succeeded" if res.success else f"FAILED ({res.reason})"
    err = result["cube_error_max"]
    print(f"drake-dmp demo: {task} {verdict}; cube error "
          f"{'n/a' if err is None else f'{1000 * err:.1f} mm'}; total {time.perf_counter() - t0:.0f} s")
    print(f"outputs in {out.resolve()}:")
    for f in files:
        print(f"  {Path(f).resolve()}")
    return 0 if res.success else 1


def validate_command(args) -> int:
    """Start a sweep in ``--out`` (or continue the one in ``--resume``), run its pending cases, summarize."""
    from ..reports.sweep_figures import plot_sweep
    from ..tasks.sweep_store import RESULTS, SUMMARY, SweepParams, prepare, reopen, run_pending
    from ..tasks.validate import markdown, summarize

    if args.resume:
        out = Path(args.resume)
        if args.out is not None and Path(args.out) != out:
            raise ParameterError(f"--out={args.out}: contradicts --resume={args.resume} (a resumed sweep "
                                 "writes into its own directory)")
        cases = reopen(out, {"tasks": args.tasks, "sets": args.sets, "seeds": args.seeds,
                             "phase_stop": args.phase_stop or None, "avoid": False if args.no_avoid else None,
                             "whole_dmp": args.whole_dmp or None})
    else:
        out = Path(args.out or "validation")
        params = SweepParams(tuple(args.tasks or TASKS), tuple(args.sets) if args.sets else None,
                             3 if args.seeds is None else args.seeds, args.phase_stop, avoid=not args.no_avoid,
                             whole_dmp=args.whole_dmp)
        cases = prepare(out, params, say=_say)
    rows = run_pending(out, cases, workers=args.workers, scheduler=args.scheduler, say=_say)
    print(markdown(summarize(rows)))
    figure = plot_sweep(rows, out / "sweep.png")
    print(f"results: {(out / RESULTS).resolve()}, {(out / SUMMARY).resolve()}, {figure.resolve()}")
    return 0


def add_parsers(sub) -> None:
    """The ``simulate``, ``demo`` and ``validate`` sub-commands."""
    s = sub.add_parser("simulate", help="run a task on the simulated Baxter; exit 0 on success, 1 on failure")
    s.add_argument("task", choices=TASKS)
    s.add_argument("--scenario", default=None, metavar="FILE")
    src = s.add_mutually_exclusive_group()
    src.add_argument("--demo", default=None, metavar="FILE")
    src.add_argument("--model", default=None, metavar="FILE")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--cube-xy", type=floats(2), action="append", default=None, metavar="X,Y")
    s.add_argument("--target-xy", type=floats(2), default=None, metavar="X,Y")
    s.add_argument("--start-offset", type=floats(3, 6), default=None, metavar="DX,DY,DZ[,DROLL,DPITCH,DYAW]")
    s.add_argument("--obstacle", type=floats(5), action="append", default=None, metavar="X,Y,SX,SY,SZ",
                   help="a box standing on the table at X,Y with extents SX,SY,SZ [m] (repeatable)")
    s.add_argument("--no-avoid", action="store_true",
                   help="no obstacle coupling (the DMP ignores obstacles and the other cubes)")
    s.add_argument("--html", default=None, metavar="FILE", help="write a Meshcat replay")
    s.add_argument("--meshcat", action="store_true",
                   help="show the run live in Meshcat (its address is printed), captioned, with the paths")
    s.add_argument("--figures", default=None, metavar="DIR",
                   help="write the thesis's figures of this run (paths.png, monitor.png) into DIR")
    s.add_argument("--video", default=None, metavar="FILE.mp4|FILE.gif",
                   help="film the run with a fixed camera (Drake's VTK renderer) into an MP4 (ffmpeg) or GIF")
    s.add_argument("--video-size", type=video_size, default=(640, 480), metavar="WxH", help="default 640x480")
    s.add_argument("--video-fps", type=float, default=15.0, metavar="FPS", help="default 15")
    s.add_argument("--json", action="store_true", help="print one JSON object with the outcome")
    s.add_argument("--phase-stop", action="store_true",
                   help="couple the tracking error into the DMP's phase (Ijspeert et al. 2013 phase stopping)")
    s.add_argument("--whole-dmp", action="store_true", help=WHOLE_DMP_HELP)
    s.set_defaults(handler=simulate_command)

    d = sub.add_parser("demo", help="the main job: record, learn and replay push-one on the default scene")
    d.add_argument("--out", default="drake_dmp_demo", metavar="DIR")
    d.add_argument("--seed", type=int, default=0)
    d.set_defaults(handler=demo_command)

    v = sub.add_parser("validate", help="sweep tasks x perturbations x seeds in parallel")
    v.add_argument("--tasks", nargs="+", choices=TASKS, default=None, help="default: all")
    v.add_argument("--workers", type=bounded_count(WORKER_BYTES, "worker process"), default=None)
    v.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="Dask scheduler, e.g. tcp://host:8786 (default: local processes)")
    v.add_argument("--seeds", type=bounded_count(20 * CASE_BYTES, "seed of up to 20 cases"), default=None,
                   help="seeds per random set (default: 3)")
    v.add_argument("--sets", nargs="+", default=None, metavar="SET", help="perturbation sets (default: all)")
    v.add_argument("--out", default=None, metavar="DIR", help="the sweep's directory (default: validation)")
    v.add_argument("--resume", default=None, metavar="DIR",
                   help="continue the sweep in DIR: run only the cases not yet in DIR/results.csv")
    v.add_argument("--phase-stop", action="store_true", help="run every case with phase stopping (see simulate)")
    v.add_argument("--no-avoid", action="store_true", help="run every case without obstacle coupling (see simulate)")
    v.add_argument("--whole-dmp", action="store_true", help="run every case with --whole-dmp (see simulate)")
    v.set_defaults(handler=validate_command)
