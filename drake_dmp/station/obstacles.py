"""The scene's geometry in the DMP's loop: obstacle coupling and clearance, from SceneGraph's distance queries.

* :class:`ObstacleCoupling` - every control step, the signed distance and its gradient between the
  tool (hand and fingers of one arm) and each obstacle geometry, fed to
  :func:`drake_dmp.dmp.coupling.signed_distance_coupling` with the DMP's velocity; its output is
  the DMP's ``dmp.coupling_acceleration``.  Which geometries are obstacles may change with time
  (a schedule: the cubes a task's segment does not move, besides the scenario's obstacles).
* :class:`ClearanceMonitor` - samples the smallest signed distance between any robot geometry and
  the scenario's obstacles (the run's ``min_clearance``) and the robot bodies touching them.

Both use ``QueryObject.ComputeSignedDistancePairClosestPoints(id_A, id_B)`` per (tool, obstacle)
pair: it gives the distance of exactly the pairs asked for, whatever their distance and collision
filters, and its ``nhat_BA_W`` (A the tool, B the obstacle) is the gradient of the distance with
respect to a translation of the tool, for any convex primitive on both sides (decisions:
"Obstacle distances by pair queries").
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import QueryObject

from ..dmp.coupling import signed_distance_coupling
from ..systems.collectable import LeafSystem
from .contacts import body_label


def tool_bodies(side: str) -> tuple[str, ...]:
    """Names of the bodies of arm ``side``'s tool: the gripper base (hand) and the four finger links."""
    s = side[0]
    return (f"{side}_gripper_base", *(f"{s}_gripper_{f}_finger{tip}" for f in ("l", "r") for tip in ("", "_tip")))


def body_geometries(plant, names, model_instance) -> list:
    """The collision geometries of the named bodies of ``model_instance``."""
    out = []
    for name in names:
        out += list(plant.GetCollisionGeometriesForBody(plant.GetBodyByName(name, model_instance)))
    return out


def robot_geometries(plant, model_instance) -> list:
    """Every collision geometry of ``model_instance`` (Baxter)."""
    return [g for b in plant.GetBodyIndices(model_instance)
            for g in plant.GetCollisionGeometriesForBody(plant.get_body(b))]


def closest(query: QueryObject, tools, obstacles):
    """``(distances (K,), gradients (K, 3))``: per obstacle geometry, the smallest signed distance to
    any of ``tools`` and its unit gradient w.r.t. the tool's position (pointing away from it)."""
    d = np.full(len(obstacles), np.inf)
    n = np.zeros((len(obstacles), 3))
    for k, b in enumerate(obstacles):
        for a in tools:
            pair = query.ComputeSignedDistancePairClosestPoints(a, b)
            if pair.distance < d[k]:
                d[k], n[k] = pair.distance, pair.nhat_BA_W
    return d, n


class ObstacleCoupling(LeafSystem):
    """The acceleration that keeps a DMP's tool clear of the scene's obstacles.

    Input ``query_object`` (SceneGraph) and ``dmp.velocity`` (3); output ``coupling_acceleration``
    (3) [m/s^2], held between periodic discrete updates every ``period`` seconds (the control
    step): the controller samples the DMP at that rate, a discrete state breaks the algebraic loop
    DMP velocity -> coupling -> DMP, and the distance queries run once per step instead of at every
    derivative evaluation of the plant's and the DMP's integrators.

    Parameters
    ----------
    tools
        GeometryIds of the tool (A side of each pair).
    schedule
        ``[(t_end, groups), ...]`` in time order, ``groups`` a list of ``(obstacle GeometryIds,
        gains)``: up to ``t_end`` the output is the sum over the groups of
        :func:`~drake_dmp.dmp.coupling.signed_distance_coupling` with that group's keyword
        ``gains``; the last entry holds after its end.
    period
        The update period [s].
    """

    def __init__(self, tools, schedule, period: float):
        super().__init__()
        self._tools = list(tools)
        self._ends = np.array([float(t) for t, _ in schedule])
        self._groups = [[(list(ids), dict(gains)) for ids, gains in groups if len(ids)] for _, groups in schedule]
        self._query = self.DeclareAbstractInputPort("query_object", AbstractValue.Make(QueryObject()))
        self._velocity = self.DeclareVectorInputPort("dmp.velocity", 3)
        state = self.DeclareDiscreteState(3)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareStateOutputPort("coupling_acceleration", state)
        self.set_name("obstacle_coupling")

    def groups_at(self, t: float) -> list:
        """The ``(obstacle GeometryIds, gains)`` groups in force at time ``t``."""
        k = min(int(np.searchsorted(self._ends, t, side="left")), len(self._groups) - 1)
        return self._groups[k] if self._groups else []

    def _update(self, context, state):
        acc = np.zeros(3)
        groups = self.groups_at(context.get_time())
        if groups:
            query = self._query.Eval(context)
            v = np.asarray(self._velocity.Eval(context), dtype=float)
            for ids, gains in groups:
                d, n = closest(query, self._tools, ids)
                acc += signed_distance_coupling(d, n, v, **gains)
        state.get_mutable_vector().SetFromVector(acc)


class ClearanceMonitor(LeafSystem):
    """Samples every ``period`` seconds the smallest signed distance between the robot's
    geometries and the obstacles', and the (robot body, obstacle body) label pairs at distance <= 0.

    ``samples`` holds ``(t, clearance)``; :attr:`min_clearance` is their minimum (None before a
    sample).  A re-initialised simulator's repeated time replaces the last sample.
    """

    def __init__(self, plant, robot, obstacles, period: float):
        super().__init__()
        self._plant, self._robot, self._obstacles = plant, list(robot), list(obstacles)
        self._query = self.DeclareAbstractInputPort("query_object", AbstractValue.Make(QueryObject()))
        self.DeclarePeriodicPublishEvent(period, 0.0, self._sample)
        self.set_name("clearance_monitor")
        self.clear()

    def clear(self) -> None:
        self.samples: list[tuple[float, float]] = []
        self.touching: set[tuple[str, str]] = set()

    @property
    def min_clearance(self) -> float | None:
        return min(d for _, d in self.samples) if self.samples else None

    def _sample(self, context):
        query = self._query.Eval(context)
        inspector = query.inspector()
        best = np.inf
        for b in self._obstacles:
            for a in self._robot:
                pair = query.ComputeSignedDistancePairClosestPoints(a, b)
                best = min(best, pair.distance)
                if pair.distance <= 0.0:
                    self.touching.add(tuple(sorted(self._label(inspector, g) for g in (a, b))))
        t = context.get_time()
        if self.samples and t <= self.samples[-1][0]:
            self.samples.pop()
        self.samples.append((t, float(best)))

    def _label(self, inspector, geometry_id) -> str:
        return body_label(self._plant, self._plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id)))


def add_clearance_monitor(builder, station, period: float | None = None) -> ClearanceMonitor | None:
    """A :class:`ClearanceMonitor` of Baxter against the station's obstacles (None without obstacles),
    sampled at the scenario's logging rate unless ``period`` is given."""
    obstacles = list(station.scene.obstacle_geometries.values())
    if not obstacles:
        return None
    period = 1.0 / station.scenario.logging.rate_hz if period is None else period
    monitor = builder.AddSystem(ClearanceMonitor(station.plant, robot_geometries(station.plant, station.baxter.model_instance),
                                                 obstacles, period))
    builder.Connect(station.output_port("query_object"), monitor.get_input_port())
    station.systems["clearance_monitor"] = monitor
    return monitor
