"""Station logs: endpoint poses, joint positions and velocities, cube poses at a fixed rate.

A :class:`StationLogger` samples Baxter's and the cubes' states on a periodic publish event
(``logging.rate_hz``, first sample at t = 0) and keeps the samples in memory; :meth:`StationLogger.log` returns a
:class:`StationLog`: the endpoint of each side and each cube as a
:class:`~drake_dmp.dmp.trajectory.PoseTrajectory`, Baxter's joint positions and velocities as
arrays, and :meth:`StationLog.to_csv` writes them with poses as position (m) and quaternion
(w, x, y, z, ``w >= 0``).  :meth:`StationLog.arm_q` gives the 7 angles of one arm.  With
``contacts_every=k`` the logger also collects, every k-th sample, the pairs in contact (labels of
:mod:`drake_dmp.station.contacts`) into :attr:`StationLog.contacts`.  This is the one sampler of
a station run: a caller builds its diagram with :func:`add_station_logger`, simulates, and reads
``logger.log()``.
"""

from __future__ import annotations

import dataclasses as dc
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import QueryObject
from pydrake.multibody.plant import ContactResults

from ..dmp.rotations import matrix_to_quat, quat_to_matrix
from ..dmp.trajectory import PoseTrajectory
from ..systems.collectable import LeafSystem
from .contacts import contact_pairs
from .facts import SIDES

POSE_COLUMNS = ("x", "y", "z", "qw", "qx", "qy", "qz")
CUBE_STATE = 13  # a free body's [qw, qx, qy, qz, x, y, z, w_WB, v_WB]


def pose_rows(motion: PoseTrajectory) -> np.ndarray:
    """``(n, 7)`` rows ``[x, y, z, qw, qx, qy, qz]`` of a logged motion (``qw >= 0``, as Drake's
    ``RotationMatrix.ToQuaternion``)."""
    return np.hstack([motion.positions, matrix_to_quat(motion.orientations).reshape(-1, 4)])


def _motion(t: np.ndarray, X: np.ndarray, name: str) -> PoseTrajectory:
    """The motion of the ``(n, 3, 4)`` sampled poses ``[R | p]``."""
    return PoseTrajectory(t, X[:, :, 3], X[:, :, :3], name=name)


@dc.dataclass
class StationLog:
    """Samples of one run (rows = times)."""

    t: np.ndarray
    endpoints: dict[str, PoseTrajectory]  # side -> the endpoint's motion X_WE
    q: np.ndarray                         # (n, nq) Baxter joint positions
    v: np.ndarray                         # (n, nv) Baxter joint velocities
    cubes: dict[str, PoseTrajectory]      # cube name -> its motion X_WC
    joint_names: tuple[str, ...] = ()
    contacts: set = dc.field(default_factory=set)   # label pairs seen in contact (contacts_every > 0)

    def motion(self, name: str) -> PoseTrajectory:
        """The motion of an endpoint (``"left"``/``"right"``) or a cube (its name)."""
        return self.endpoints[name] if name in self.endpoints else self.cubes[name]

    def poses(self, name: str) -> np.ndarray:
        """(n, 4, 4) pose matrices of an endpoint or a cube (:meth:`motion`)."""
        return self.motion(name).poses

    def arm_q(self, side: str) -> np.ndarray:
        """(n, 7) angles s0 ... w2 of arm ``side``."""
        idx = [self.joint_names.index(f"{side}_{j}") for j in ("s0", "s1", "e0", "e1", "w0", "w1", "w2")]
        return self.q[:, idx]

    def columns(self) -> list[str]:
        cols = ["t"]
        cols += [f"{s}_E_{c}" for s in self.endpoints for c in POSE_COLUMNS]
        cols += [f"q_{n}" for n in self.joint_names] + [f"v_{n}" for n in self.joint_names]
        cols += [f"cube_{n}_{c}" for n in self.cubes for c in POSE_COLUMNS]
        return cols

    def table(self) -> np.ndarray:
        ends = [pose_rows(m) for m in self.endpoints.values()]
        cubes = [pose_rows(m) for m in self.cubes.values()]
        return np.hstack([self.t[:, None]] + ends + [self.q, self.v] + cubes)

    def to_csv(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savetxt(path, self.table(), delimiter=",", header=",".join(self.columns()), comments="", fmt="%.9g")
        return path


class StationLogger(LeafSystem):
    """Samples Baxter's state and the cubes' floating positions every ``1/rate_hz`` seconds.

    The samples are plain vectors (the plant's state outputs); :meth:`log` turns them into poses:
    the endpoints by FK of ``ctrl_plant`` (as the station's ``baxter.<side>.X_WE``), the cubes
    from their ``(qw, qx, qy, qz, x, y, z)``.
    """

    def __init__(self, ctrl_plant, gripper_frames: dict, cube_names, rate_hz: float, joint_names=(), plant=None,
                 contacts_every: int = 0):
        super().__init__()
        self._ctrl_plant, self._frames = ctrl_plant, dict(gripper_frames)
        self._sides, self._cubes = tuple(self._frames), tuple(cube_names)
        self._nq = ctrl_plant.num_positions()
        self._nx = self._nq + ctrl_plant.num_velocities()
        self._joint_names = tuple(joint_names)
        self._plant, self._contacts_every = plant, int(contacts_every)
        if self._contacts_every > 0:
            self._contact_port = self.DeclareAbstractInputPort("contact_results", AbstractValue.Make(ContactResults()))
            self._query_port = self.DeclareAbstractInputPort("query_object", AbstractValue.Make(QueryObject()))
        self._state_port = self.DeclareVectorInputPort("baxter.state", self._nx)
        self._cube_ports = [self.DeclareVectorInputPort(f"cube.{c}.state", CUBE_STATE) for c in self._cubes]
        self.DeclarePeriodicPublishEvent(1.0 / rate_hz, 0.0, self._sample)
        self.clear()

    def clear(self) -> None:
        self._rows: list[tuple] = []
        self._contacts: set = set()

    def _sample(self, context):
        t = context.get_time()
        x = np.array(self._state_port.Eval(context))
        cubes = [np.array(port.Eval(context)[:7]) for port in self._cube_ports]
        if self._rows and t <= self._rows[-1][0]:
            self._rows.pop()  # a re-initialised simulator publishes t again
        self._rows.append((t, x, cubes))
        if self._contacts_every > 0 and (len(self._rows) - 1) % self._contacts_every == 0:
            inspector = self._query_port.Eval(context).inspector()
            self._contacts |= contact_pairs(self._plant, self._contact_port.Eval(context), inspector)

    def _endpoints(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """``(n, 3, 4)`` endpoint poses per side of the ``(n, nq)`` positions."""
        context = self._ctrl_plant.CreateDefaultContext()
        out = {s: np.empty((len(q), 3, 4)) for s in self._sides}
        for k, qk in enumerate(q):
            self._ctrl_plant.SetPositions(context, qk)
            for s, frame in self._frames.items():
                out[s][k] = frame.CalcPoseInWorld(context).GetAsMatrix34()
        return out

    def log(self) -> StationLog:
        n, nq = len(self._rows), self._nq
        t = np.array([r[0] for r in self._rows])
        x = np.array([r[1] for r in self._rows]).reshape(n, self._nx)
        ends = {s: _motion(t, X, s) for s, X in self._endpoints(x[:, :nq]).items()}
        cubes = {}
        for i, c in enumerate(self._cubes):
            q = np.array([r[2][i] for r in self._rows]).reshape(n, 7)
            X = np.concatenate([quat_to_matrix(q[:, :4]).reshape(n, 3, 3), q[:, 4:, None]], axis=2)
            cubes[c] = _motion(t, X, c)
        return StationLog(t, ends, x[:, :nq], x[:, nq:], cubes, self._joint_names, set(self._contacts))


def baxter_position_names(ctrl_plant) -> tuple[str, ...]:
    """Names of Baxter's positions in state order, from the controller plant (Baxter alone)."""
    names = [""] * ctrl_plant.num_positions()
    for j in ctrl_plant.GetJointIndices():
        joint = ctrl_plant.get_joint(j)
        if joint.num_positions() == 1:
            names[joint.position_start()] = joint.name()
    return tuple(names)


def add_station_logger(builder, station, rate_hz: float | None = None, contacts_every: int = 0,
                       name: str = "station_logger") -> StationLogger:
    """Wire a :class:`StationLogger` to a station in ``builder`` (both sides, every cube).

    ``contacts_every=k`` (> 0) also records the contact pairs every k-th sample.
    """
    rate = station.scenario.logging.rate_hz if rate_hz is None else rate_hz
    cubes = [c.name for c in station.scenario.cubes]
    frames = {s: station.controller_baxter.gripper_frame(s) for s in SIDES}
    logger = builder.AddNamedSystem(name, StationLogger(
        station.controller_plant, frames, cubes, rate, baxter_position_names(station.controller_plant), station.plant,
        contacts_every))
    if contacts_every > 0:
        builder.Connect(station.output_port("contact_results"), logger.GetInputPort("contact_results"))
        builder.Connect(station.output_port("query_object"), logger.GetInputPort("query_object"))
    builder.Connect(station.output_port("baxter.state"), logger.GetInputPort("baxter.state"))
    for c in cubes:
        instance = station.scene.cube_bodies[c].model_instance()
        builder.Connect(station.plant.get_state_output_port(instance), logger.GetInputPort(f"cube.{c}.state"))
    station.systems[name] = logger
    return logger
