"""The sequenced segment DMPs in a moved scene with a box on their way, open loop and coupled.

``PYTHONPATH=. python tests/benchmarks/segment_obstacles.py [--cases reach:corners:0 ...]`` records
each task's demonstration (seed 0, default scene), draws the case's perturbation (a moved cube or
target: the runs are the sequenced segment DMPs), puts a box where the obstacle set would
(``perturbations._obstacle``) on the free travel of the plan that ``execute`` reports through
``on_plan`` (stopped there, before its simulation), and runs the case without (``avoid=False``) and with the obstacle coupling.  Prints
one row per case: the box, each run's outcome and smallest robot-box clearance.
"""

import argparse
import dataclasses
import sys
from types import SimpleNamespace

import numpy as np

from drake_dmp.errors import ParameterError
from drake_dmp.station.scenario import load_scenario
from drake_dmp.tasks import perturbations
from drake_dmp.tasks.demonstrator import record
from drake_dmp.tasks.execution import execute, learn
from drake_dmp.tasks.scene import scene_geometry, task_scene

CASES = ("reach:corners:0", "reach:corners:1", "reach:corners:2", "pick-place:placement:0",
         "pick-place:placement:1", "pick-place:placement:2")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cases", nargs="+", default=list(CASES), metavar="TASK:SET:SEED")
    args = p.parse_args(argv)
    scenario = load_scenario()
    learned = {}
    print(f"{'case':26} {'box x, y, sx, sy, sz [m]':34} {'open loop':28} {'coupled':28}")
    for case in args.cases:
        task, set_name, seed = case.split(":")
        seed = int(seed)
        if task not in learned:
            rec = record(task, scenario, 0)
            learned[task] = rec, learn(rec.demo, task)
        rec, model = learned[task]
        geometry = scene_geometry(task_scene(task, scenario))
        pert = perturbations.draw(set_name, task, seed, geometry, side=-1.0)
        box = _box_on(task, rec, scenario, pert, seed, _plan(task, rec, model, scenario, pert))
        if box is None:
            print(f"{case:26} no spot for a box on the plan's free travel")
            continue
        cells = []
        for avoid in (False, True):
            out = execute(task, scenario, model, rec.demo, dataclasses.replace(pert, obstacles=(box,)),
                          segments=rec.segments, avoid=avoid)
            verdict = "success" if out.success else out.reason.split(":")[0]
            cells.append(f"{verdict} {1000 * out.min_clearance:+.1f} mm")
        print(f"{case:26} {', '.join(f'{v:.3f}' for v in box):34} {cells[0]:28} {cells[1]:28}", flush=True)
    return 0


class _Planned(Exception):
    """Raised by the ``on_plan`` hook once ``execute`` has planned: the plan without its run."""


def _plan(task, rec, model, scenario, pert) -> np.ndarray:
    """The positions ``execute`` plans for ``pert`` (its sequenced segments), without simulating them."""
    def stop(positions):
        raise _Planned(np.asarray(positions))

    try:
        execute(task, scenario, model, rec.demo, pert, segments=rec.segments, avoid=False, on_plan=stop)
    except _Planned as planned:
        return planned.args[0]
    raise RuntimeError(f"{task}: execute ran without reporting its plan")


def _box_on(task, rec, scenario, pert, seed, plan):
    """The obstacle set's box (``perturbations._obstacle``) on the free travel of ``plan``, the
    positions of ``pert``'s sequenced plan (None: no spot)."""
    t = np.linspace(0.0, float(rec.demo.duration), len(plan))  # the plan's samples span the segments
    travel = perturbations.travel_path(SimpleNamespace(positions=plan, t=t), rec.segments)
    geometry = scene_geometry(task_scene(task, scenario))
    if pert.cubes_xy:
        geometry = geometry.with_cubes(pert.cubes_xy)
    if pert.target_xy is not None:
        geometry = geometry.with_target(pert.target_xy)
    try:
        return perturbations._obstacle(np.random.default_rng([seed, 99]), task, geometry, travel)
    except ParameterError:  # the plan passes nowhere a box may stand
        return None


if __name__ == "__main__":
    sys.exit(main())
