"""Build a learned DMP into a Drake Diagram.

:class:`DmpDiagram` (made by :func:`build_dmp_diagram`) wires, per part of the model::

    canonical ──phase──▶ forcing ──forcing──▶ transformation ──▶ position/velocity ─┐
                  goal ─┘          goal ──────┘                                     ├─▶ pose ──▶ dmp.pose
    canonical ──phase──▶ forcing ──forcing──▶ rotational transformation ──▶ R, w ───┘            dmp.spatial_velocity

Every system is named (``translation.forcing``, ``orientation.transformation`` ...).  Exported
ports (dotted names):

* outputs ``dmp.pose`` (``RigidTransform`` X_WE), ``dmp.spatial_velocity`` (``SpatialVelocity``
  V_WE), ``dmp.phase``; with a translation part ``dmp.position``, ``dmp.velocity``,
  ``dmp.acceleration``; with an orientation part ``dmp.quaternion`` (w, x, y, z),
  ``dmp.rotation_matrix`` (9, row-major), ``dmp.euler_zyx``, ``dmp.angular_velocity``; with a
  ``log_quaternion`` orientation also its state ``dmp.orientation_log`` (``y = -gamma``) and
  ``dmp.orientation_log_rate``;
* inputs ``dmp.temporal_scale`` (tau; unconnected: ``duration / phase_horizon``), ``dmp.coupling``
  (tracking error for phase stopping; unconnected: none), with a translation part
  ``dmp.coupling_acceleration`` (D, [m/s^2] added to the position's ``dv/dt``, e.g.
  :func:`drake_dmp.dmp.coupling.signed_distance_coupling`; unconnected: zero; the position and
  velocity outputs do not feed through from it) and, with ``goal_port=True``,
  ``dmp.goal`` and ``dmp.goal_orientation`` (quaternion) so the goal may change while running
  (unconnected: the goal given to the builder).

With ``step="exact"`` (and a ``time_step``) the linear parts are C++ systems (:mod:`.exact`):
there is no ``dmp.temporal_scale`` input (tau is the built one), ``dmp.coupling`` exists only with
phase stopping on, ``dmp.coupling_acceleration`` is held over each step, and the matrix /
quaternion orientations are refused.  Each linear part also exports ``dmp.<part>.step``
(``dmp.translation.step``, ``dmp.orientation.log.step`` ...): its transformation system's input,
which starts with the state ``(y, v)``; :meth:`DmpDiagram.step_motion` maps its samples.

:func:`drake_dmp.systems.simulate.simulate_dmp` runs such a Diagram in Drake's ``Simulator``.
"""

from __future__ import annotations

import dataclasses as dc
import logging

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RotationMatrix
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, Multiplexer, VectorLogSink

from ..dmp import so3
from ..dmp.dynamics import forcing
from ..dmp.orientation_log import log_state
from ..dmp.phase import tau_for
from ..dmp.rollout import as_rotation, euler_rates_from_omega
from ..errors import ParameterError, field_error
from . import exact
from .canonical import CanonicalSystem
from .collectable import Diagram
from .common import STEP_FRACTIONS, TransformationDynamics
from .forcing import ForcingTerm
from .goals import EulerGoal, euler_near
from .log_rotation import LogQuaternionCombiner
from .pose import PoseAssembler
from .rotation import EulerAxesCombiner, RotationalTransformationSystem
from .transformation import OptionalInput, TransformationSystem

log = logging.getLogger(__name__)


@dc.dataclass(frozen=True)
class DmpDiagramOptions:
    """Where a :class:`DmpDiagram` starts and ends, how long it runs and how it is wired.

    ``None`` for a start, goal or ``duration`` means the demonstration's (stored in the model).
    """

    start: object = None                   # position of the model's columns
    goal: object = None
    start_orientation: object = None       # 3x3 rotation matrix or (w, x, y, z) quaternion
    goal_orientation: object = None
    start_velocity: object = None          # default: at rest
    start_angular_velocity: object = None
    duration: float | None = None          # rescales time: tau = duration / phase_horizon
    goal_port: bool = False                # export dmp.goal / dmp.goal_orientation inputs
    time_step: float | None = None         # None: continuous; dt: a fixed-step update (see `step`)
    step: str = "thesis"                   # with time_step: "thesis" (2.13) or "exact" (.exact)
    phase_stop_gain: float = 0.0           # alpha_e of phase stopping (0: off)
    coupling_size: int = 3                 # size of the dmp.coupling input
    fixed_position: tuple = (0.0, 0.0, 0.0)  # pose position of the columns the model lacks
    log_period: float | None = None        # log sampled_outputs() into log_sink every this many s
    name: str = "dmp"


class DmpDiagram(Diagram):
    """A learned DMP as a Diagram; see the module doc for its ports.

    Attributes kept for :func:`~drake_dmp.systems.simulate.simulate_dmp` and users: ``model``,
    ``duration``, ``tau``, ``time_step``, ``position_columns``, ``systems`` (name -> subsystem),
    ``step_ports`` (exact step: a linear part's name -> its exported ``dmp.<part>.step`` output,
    see :meth:`step_motion`), ``log_sink`` / ``log_sizes`` (with ``log_period``: the
    ``VectorLogSink`` of :meth:`sampled_outputs` and their sizes; else ``None`` / empty).
    """

    def __init__(self, model, options: DmpDiagramOptions | None = None):
        super().__init__()
        if model.translation is None and model.orientation is None:
            raise field_error(ParameterError, "model", model, "has neither translation nor orientation")
        o = DmpDiagramOptions() if options is None else options
        self.model = model
        self.duration = float(model.duration if o.duration is None else o.duration)
        if not (np.isfinite(self.duration) and self.duration > 0):
            raise field_error(ParameterError, "duration", o.duration, "must be positive")
        self.tau = tau_for(self.duration, model.phase_horizon)
        self.time_step = o.time_step
        self.step = _step_mode(o)
        self.position_columns = () if model.translation is None else tuple(model.translation.columns)
        self.systems: dict[str, object] = {}
        self.step_ports: dict[str, str] = {}
        self._b = DiagramBuilder()
        self._exports: dict[str, object] = {}
        self._inputs: set[str] = set()
        self._canonical: dict[float, dict] = {}  # alpha_x -> {"phase": port, ...} (see _phase)
        self._phase_stop = (float(o.phase_stop_gain), int(o.coupling_size))
        self._goal_input = bool(o.goal_port)
        self._step_phases = self._goal_input and _reads_step_phases(model)
        self._goal_ports: dict[str, list] = {}
        b = self._b
        pose = self._add("pose", PoseAssembler(self.position_columns, model.orientation is not None,
                                               o.fixed_position))
        if model.translation is not None:
            position, velocity, acceleration = self._add_translation(
                "translation", model.translation, o.start, o.goal, o.start_velocity, o.goal_port)
            b.Connect(position, pose.position_port)
            b.Connect(velocity, pose.velocity_port)
            self._export(position, "dmp.position")
            self._export(velocity, "dmp.velocity")
            self._export(acceleration, "dmp.acceleration")
        if model.orientation is not None:
            rot = self._add_orientation(model.orientation, o.start_orientation, o.goal_orientation,
                                        o.start_angular_velocity, o.goal_port)
            b.Connect(rot.orientation_port, pose.orientation_port)
            b.Connect(rot.angular_velocity_port, pose.angular_velocity_port)
            self._export(rot.orientation_port, "dmp.quaternion")
            self._export(rot.rotation_matrix_port, "dmp.rotation_matrix")
            self._export(rot.euler_zyx_port, "dmp.euler_zyx")
            self._export(rot.angular_velocity_port, "dmp.angular_velocity")
        self._export(pose.pose_port, "dmp.pose")
        self._export(pose.spatial_velocity_port, "dmp.spatial_velocity")
        self._export(next(iter(self._canonical.values()))["phase"], "dmp.phase")
        self.log_sink, self.log_sizes = None, {}
        if o.log_period is not None:  # the sampled outputs into one sink (one publish per sample)
            # the phase from its canonical system's own output (first entry), not the demultiplexer's
            phase = next(iter(self._canonical.values())).get("source", self._exports["dmp.phase"])
            ports = [phase if name == "dmp.phase" else self._exports[name] for name in self.sampled_outputs()]
            self.log_sizes = {name: port.size() for name, port in zip(self.sampled_outputs(), ports)}
            mux = self._add("log_outputs", Multiplexer(list(self.log_sizes.values())))
            for i, port in enumerate(ports):
                b.Connect(port, mux.get_input_port(i))
            # LogVectorOutput's sink, named before it is added (an unnamed system is named after its
            # demangled C++ type, ~50 us)
            self.log_sink = VectorLogSink(mux.get_output_port().size(), o.log_period)
            self.log_sink.set_name("log[" + ", ".join(self.log_sizes) + "]")
            b.AddSystem(self.log_sink)
            b.Connect(mux.get_output_port(), self.log_sink.get_input_port())
        del self._exports
        b.BuildInto(self)
        self.set_name(o.name)
        del self._b

    def step_motion(self, part: str, samples: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(y, v, a)`` of the linear ``part`` from samples ``(T, m)`` of its ``dmp.<part>.step``
        output: the transformation system's state and input, the input of its acceleration system
        (``y``, ``v`` are its first columns, ``a`` that system's ``D`` and ``y0`` applied to all).
        Sampling this one output costs less than the position, velocity and acceleration outputs
        (their demultiplexer and the acceleration system are not evaluated)."""
        acceleration = self.systems[f"{part}.acceleration"]
        dim = acceleration.y0().size
        return samples[:, :dim], samples[:, dim:2 * dim], samples @ acceleration.D().T + acceleration.y0()

    def sampled_outputs(self) -> list[str]:
        """The outputs :func:`~drake_dmp.systems.simulate.simulate_dmp` samples into a
        ``Trajectory``: in the exact step a linear part's ``dmp.<part>.step`` (mapped after the run,
        :meth:`step_motion`); a ``log_quaternion`` orientation as its log state, mapped to ``(R,
        omega)`` after the run (the combiner's formulas)."""
        steps, orientation = self.step_ports, self.model.orientation is not None
        names = ["dmp.phase"]
        if self.position_columns:
            names += [steps["translation"]] if "translation" in steps else ["dmp.position", "dmp.velocity",
                                                                             "dmp.acceleration"]
        if orientation and "orientation.log" in steps:
            names += [steps["orientation.log"]]
        elif orientation and self.model.orientation.kind == "log_quaternion":
            names += ["dmp.orientation_log", "dmp.orientation_log_rate"]
        elif orientation:
            names += ["dmp.rotation_matrix", "dmp.angular_velocity"]
        return names

    # --- wiring helpers -----------------------------------------------------------------------
    def _export(self, port, name: str) -> None:
        """Export the output ``port`` as ``name`` (kept by name until built, for ``log_period``)."""
        self._b.ExportOutput(port, name)
        self._exports[name] = port

    def _add(self, name: str, system):
        system.set_name(name)
        self._b.AddSystem(system)
        self.systems[name] = system
        return system

    def _dynamics(self, gains) -> TransformationDynamics:
        """A transformation system's gains, with the Diagram's ``tau`` and time mode."""
        return TransformationDynamics(gains.alpha_y_dot, gains.alpha_y, self.tau, self.time_step)

    def _input(self, name: str, port) -> None:
        """Export ``port`` as the diagram input ``name`` (fanning out when it already exists)."""
        if name in self._inputs:
            self._b.ConnectInput(name, port)
        else:
            self._b.ExportInput(port, name)
            self._inputs.add(name)

    def _phase(self, alpha_x: float, port: str = "phase"):
        """A port of the canonical system for ``alpha_x`` (one per distinct gain): ``"phase"`` the
        phase ``x``; in the exact step with a goal input that reads them (:func:`_reads_step_phases`)
        ``"step"`` the phases across the step ``(x_k, x_{k+1/2}, x_{k+1})`` and, with phase
        stopping, ``"later"`` ``(x_{k+1/2}, x_{k+1})``; ``"source"``
        the canonical system's own output where it is split (``x`` its first entry; with phase
        stopping also the forcing tables' input, :func:`.exact.canonical_stopping`)."""
        key = float(alpha_x)
        if key not in self._canonical:
            gain, size = self._phase_stop
            suffix = "" if not self._canonical else f"_{len(self._canonical)}"
            name = f"canonical{suffix}"
            if self.step == "exact" and gain == 0.0 and not self._step_phases:  # the forcing tables read x
                canonical = self._add(name, exact.canonical_linear(self.tau, key, self.time_step))
                self._canonical[key] = {"phase": canonical.get_output_port()}
            elif self.step == "exact" and gain == 0.0:  # C++, linear: x and the phases across the step
                canonical = self._add(name, exact.canonical_linear(self.tau, key, self.time_step, across_step=True))
                split = self._add(f"{name}.phases", Demultiplexer([1, 3]))
                self._b.Connect(canonical.get_output_port(), split.get_input_port())
                self._canonical[key] = {"phase": split.get_output_port(0), "step": split.get_output_port(1),
                                        "source": canonical.get_output_port()}
            elif self.step == "exact":  # C++, the symbolic stopped phase (no temporal scale)
                rates, canonical = exact.canonical_stopping(self.tau, key, gain, size, self.time_step, self.duration,
                                                            phases=self._step_phases)
                self._add(name, canonical)
                self._add(f"{name}.stopping", rates)
                coupling = self._add(f"{name}.coupling", OptionalInput(size))
                self._input("dmp.coupling", coupling.input_port)
                self._b.Connect(coupling.output_port, rates.get_input_port())
                self._b.Connect(rates.get_output_port(), canonical.get_input_port())
                split = self._add(f"{name}.phases", Demultiplexer([1, 4] + ([2] if self._step_phases else [])))
                self._b.Connect(canonical.get_output_port(), split.get_input_port())
                ports = dict(zip(("phase", "tables", "later"),
                                 map(split.get_output_port, range(split.num_output_ports()))))
                self._canonical[key] = {**ports, "source": canonical.get_output_port()}
            else:
                canonical = self._add(name, CanonicalSystem(
                    key, self.tau, alpha_e=gain, coupling_size=size, time_step=self.time_step))
                if self.step != "exact":  # the exact step's matrices hold the built tau
                    self._input("dmp.temporal_scale", canonical.temporal_scale_port)
                self._input("dmp.coupling", canonical.coupling_port)
                self._canonical[key] = {"phase": canonical.phase_port,
                                        "step": getattr(canonical, "phase_step_port", None)}
        ports = self._canonical[key]
        if self.step == "exact" and port in ("step", "later") and not self._step_phases:  # _reads_step_phases
            raise RuntimeError(f"the canonical system was built without the phases across the step ({port!r})")
        if port == "step" and port not in ports:  # the stopped phase's (x_k, x_{k+1/2}, x_{k+1}) for Python
            index = list(self._canonical).index(key)
            stack = self._add(f"canonical{f'_{index}' if index else ''}.step_phases", Multiplexer([1, 2]))
            self._b.Connect(ports["phase"], stack.get_input_port(0))
            self._b.Connect(ports["later"], stack.get_input_port(1))
            ports["step"] = stack.get_output_port()
        return ports[port]

    def _goal(self, exported: bool, ports, input_name: str) -> None:
        """Export ``ports`` as the goal input ``input_name``, or leave them unconnected: each system
        then uses the goal it was constructed with, and the forcing term's cached ``(S, b)`` stays
        valid for the whole simulation."""
        if exported:
            for port in ports:
                self._input(input_name, port)

    def _add_translation(self, prefix: str, dmp, start, goal, start_velocity, goal_port: bool,
                         wire_goal: bool = True):
        """Forcing term and transformation system of one translational DMP (or Euler axis).

        The goal is a named constant or (``goal_port``) the input ``dmp.goal``; with
        ``wire_goal=False`` the caller connects it.
        """
        if self.step == "exact":
            return self._add_exact_translation(prefix, dmp, part_state(prefix, dmp, start, goal, start_velocity),
                                               goal_port, wire_goal)
        y0, g, _ = part_state(prefix, dmp, start, goal, None)
        forcing = self._add(f"{prefix}.forcing", ForcingTerm(
            dmp.weights, dmp.basis.centers, dmp.basis.widths,
            lambda new_goal, y0=y0: dmp.scaling_terms(y0, new_goal), g))
        transformation = self._add(f"{prefix}.transformation", TransformationSystem(
            y0, g, self._dynamics(dmp.gains), start_velocity))
        self._b.Connect(self._phase(dmp.gains.alpha_x), forcing.phase_port)
        self._b.Connect(forcing.forcing_port, transformation.forcing_port)
        self._input("dmp.temporal_scale", transformation.temporal_scale_port)
        if prefix == "translation":
            self._input("dmp.coupling_acceleration", transformation.coupling_port)
        self._goal_ports[prefix] = [forcing.goal_port, transformation.goal_port]
        if wire_goal:
            self._goal(goal_port, self._goal_ports[prefix], "dmp.goal")
        return transformation.position_port, transformation.velocity_port, transformation.acceleration_port

    def _add_exact_translation(self, prefix: str, dmp, state, goal_port: bool, wire_goal: bool):
        """:meth:`_add_translation` in the exact step (:mod:`.exact`): the transformation system a
        C++ ``AffineSystem`` fed the forcing across each step by C++ tables of the phase (scaled by
        the goal input in C++ when the scaling is affine in it) or, for a rotodilation goal input, a
        ``ForcingTerm`` of the step's phases that appends the goal in use; the position part also
        takes ``dmp.coupling_acceleration`` (zero while unconnected).  With phase stopping the
        step's start forcing is the previous step's end forcing, held in the transformation
        system's state (unscaled when a goal input scales it)."""
        y0, g, v0 = state
        dim = y0.size
        gains = dmp.gains
        coupled = prefix == "translation"
        scaling = lambda new_goal, y0=y0: dmp.scaling_terms(y0, new_goal)
        terms = exact.affine_scaling(scaling, g) if goal_port else None
        held = self._phase_stop[0] != 0.0 and (terms is not None or not goal_port)
        scaled = held and goal_port  # the held start unscaled, the goal's scaling fed the state
        start = forcing(1.0, dmp.weights, dmp.basis.centers, dmp.basis.widths,
                        *((np.eye(dim), np.zeros(dim)) if scaled else scaling(g))) if held else None
        transformation = self._add(f"{prefix}.transformation", exact.transformation_affine(
            y0, v0, g, self.tau, gains.alpha_y_dot, gains.alpha_y, self.time_step, goal_port, coupled, start, scaled))
        coupling = None
        if coupled:
            coupling = self._add(f"{prefix}.coupling", OptionalInput(dim))
            self._input("dmp.coupling_acceleration", coupling.input_port)
        state_port = transformation.get_output_port()
        inputs, rest = self._exact_forcing(prefix, dmp, y0, g, goal_port, terms, coupling, state_port)
        if rest:  # the state, the forcing and the coupling stacked: the transformation's input
            mux = self._add(f"{prefix}.inputs", Multiplexer([port.size() for port in rest]))
            for i, port in enumerate(rest):
                self._b.Connect(port, mux.get_input_port(i))
            inputs = mux.get_output_port()
        self._b.Connect(inputs, transformation.get_input_port())
        acceleration = self._add(f"{prefix}.acceleration", exact.acceleration_affine(
            g, self.tau, gains.alpha_y_dot, gains.alpha_y, goal_port, coupled, dim if scaled else 0))
        self._b.Connect(inputs, acceleration.get_input_port())
        size = state_port.size()
        outputs = self._add(f"{prefix}.outputs", Demultiplexer([dim] * (size // dim)))
        self._b.Connect(transformation.get_output_port(), outputs.get_input_port())
        self.step_ports[prefix] = f"dmp.{prefix}.step"
        self._export(inputs, self.step_ports[prefix])
        if wire_goal:
            self._goal(goal_port, self._goal_ports[prefix], "dmp.goal")
        return outputs.get_output_port(0), outputs.get_output_port(1), acceleration.get_output_port()

    def _exact_forcing(self, prefix: str, dmp, y0, g, goal_port: bool, terms, coupling, state):
        """``(port, [])``: the input of the transformation system and of the acceleration
        (:func:`.exact.transformation_affine`: its ``state`` port, the forcing across the step, the
        goal in use with ``goal_port``, the coupling acceleration of ``coupling``, an
        ``OptionalInput``), when the goal's product (:func:`.exact.goal_forcing`) stacks it; else
        ``(None, ports)``, the ports to stack.  The part's goal ports go into
        ``self._goal_ports``."""
        dim = y0.size
        gains = dmp.gains
        scaling = lambda new_goal, y0=y0: dmp.scaling_terms(y0, new_goal)
        stopping = self._phase_stop[0] != 0.0
        couplings = [] if coupling is None else [coupling.output_port]
        self._goal_ports[prefix] = []
        if goal_port and terms is None:  # a goal the forcing is not affine in: Python, once per step
            forcing_term = self._add(f"{prefix}.forcing", ForcingTerm(
                dmp.weights, dmp.basis.centers, dmp.basis.widths, scaling, g, phases=len(STEP_FRACTIONS),
                with_goal=True))
            self._b.Connect(self._phase(gains.alpha_x, "step"), forcing_term.phase_port)
            self._goal_ports[prefix] = [forcing_term.goal_port]
            return None, [state, forcing_term.forcing_port] + couplings
        unscaled = (np.eye(dim), np.zeros(dim))
        table_scaling = unscaled if goal_port else scaling(g)
        if stopping:  # the step's middle and end from C++ tables of the stopped phase, its start held
            source = self._phase(gains.alpha_x, "source")
            tables = exact.phase_table(dmp, table_scaling, self.tau, self.duration, self.time_step, source.size(),
                                       exact.STOPPED_TABLE_INPUTS)
            lookups = [state]
            for where, table in zip(("middle", "end"), tables):
                self._add(f"{prefix}.forcing.{where}", table)
                self._b.Connect(source, table.get_input_port())
                lookups.append(table.get_output_port())
            if not goal_port:
                return None, lookups + couplings
            phases = []  # read only by an offset b(g)
            if exact.offsets(terms):
                phases = [self._phase(gains.alpha_x, "phase"), self._phase(gains.alpha_x, "later")]
        else:
            table = self._add(f"{prefix}.forcing", exact.forcing_table(
                dmp, table_scaling, self.tau, self.duration, self.time_step))
            self._b.Connect(self._phase(gains.alpha_x), table.get_input_port())
            if not goal_port:
                return None, [state, table.get_output_port()] + couplings
            lookups, phases = [state, table.get_output_port()], []
            if exact.offsets(terms):
                phases = [self._phase(gains.alpha_x, "step")]
        goal = self._add(f"{prefix}.goal", OptionalInput(dim, g))
        self._goal_ports[prefix] = [goal.input_port]
        matrix, product = exact.goal_forcing(terms, dim, bool(couplings), held=stopping)
        self._add(f"{prefix}.goal_scaling", product)
        self._add(f"{prefix}.goal_scaling.matrix", matrix)
        self._b.Connect(goal.output_port, matrix.get_input_port())
        self._b.Connect(matrix.get_output_port(), product.get_input_port_A())
        ports = lookups + phases + [goal.output_port] + couplings
        stack = self._add(f"{prefix}.goal_scaling_inputs", Multiplexer([port.size() for port in ports]))
        for i, port in enumerate(ports):
            self._b.Connect(port, stack.get_input_port(i))
        self._b.Connect(stack.get_output_port(), product.get_input_port_w_in())
        return product.get_output_port_w_out(), []

    def _add_orientation(self, dmp, start, goal, start_angular_velocity, goal_port):
        r0, rg = orientation_ends(dmp, start, goal)
        if dmp.kind == "axes":
            return self._add_axes(dmp, r0, rg, start_angular_velocity, goal_port)
        if dmp.kind == "log_quaternion":
            return self._add_log_quaternion(dmp, r0, rg, start_angular_velocity, goal_port)
        if dmp.kind not in ("matrix", "quaternion"):
            raise field_error(ParameterError, "orientation.kind", dmp.kind, "has no Drake system")
        if self.step == "exact":  # nonlinear on SO(3): no exact linear step
            raise field_error(ParameterError, "step", self.step,
                              f"is not available for orientation.kind '{dmp.kind}' (use 'thesis', the continuous "
                              "mode, or the kinds 'log_quaternion' / 'axes')")
        q_goal = RotationMatrix(rg).ToQuaternion().wxyz()

        def scaling(q):  # the given goal matrix itself, not its round trip through a quaternion
            return dmp.scaling_terms(r0, rg if np.array_equal(q, q_goal) else RotationMatrix(Quaternion(q / np.linalg.norm(q))).matrix())

        forcing = self._add("orientation.forcing", ForcingTerm(
            dmp.weights, dmp.basis.centers, dmp.basis.widths, scaling, q_goal))
        error = "quaternion" if dmp.kind == "quaternion" else "matrix"
        rot = self._add("orientation.transformation", RotationalTransformationSystem(
            r0, rg, self._dynamics(dmp.gains), start_angular_velocity, error, turn=dmp.turn()))
        self._b.Connect(self._phase(dmp.gains.alpha_x), forcing.phase_port)
        self._b.Connect(forcing.forcing_port, rot.forcing_port)
        self._input("dmp.temporal_scale", rot.temporal_scale_port)
        self._goal(goal_port, (forcing.goal_port, rot.goal_port), "dmp.goal_orientation")
        return rot

    def _add_log_quaternion(self, dmp, r0, rg, start_angular_velocity, goal_port):
        """Koutras & Doulgeri's DMP: a translational DMP on ``y = -gamma`` and the combiner."""
        if goal_port:  # y is measured from the goal: a moving goal would need y re-expressed
            raise field_error(ParameterError, "goal_port", goal_port,
                              "is not available for orientation.kind 'log_quaternion' (use 'quaternion')")
        y0, g, v0 = log_part_state(dmp, r0, rg, start_angular_velocity)
        position, velocity, _ = self._add_translation("orientation.log", dmp.log_view(), y0, g, v0, False)
        combiner = self._add("orientation.combiner", LogQuaternionCombiner(rg))
        self._b.Connect(position, combiner.log_port)
        self._b.Connect(velocity, combiner.log_rate_port)
        self._export(position, "dmp.orientation_log")
        self._export(velocity, "dmp.orientation_log_rate")
        return combiner

    def _add_axes(self, dmp, r0, rg, start_angular_velocity, goal_port):
        """Thesis 2.1.4 per-axis variant: three 1-D DMPs on unwrapped Euler ZYX angles.

        Start and goal angles are read as :mod:`drake_dmp.dmp.rollout` reads them: the start on
        the demonstrated start's branch, the goal on the branch of start + demonstrated change.
        """
        omega0 = np.zeros(3) if start_angular_velocity is None else _vector(
            "start_angular_velocity", np.zeros(3), start_angular_velocity)
        angles0 = euler_near(r0, [a.start[0] for a in dmp.axes])
        reference = angles0 + np.array([a.goal[0] - a.start[0] for a in dmp.axes])
        goals = euler_near(rg, reference)
        rates0 = euler_rates_from_omega(so3.matrix_to_euler_zyx(r0), omega0)
        split = None
        if goal_port:
            converter = self._add("orientation.goal_euler", EulerGoal(reference))
            self._input("dmp.goal_orientation", converter.quaternion_port)
            split = self._add("orientation.goal_split", Demultiplexer(3))
            self._b.Connect(converter.euler_port, split.get_input_port())
        angle_mux = self._add("orientation.angles", Multiplexer([1, 1, 1]))
        rate_mux = self._add("orientation.rates", Multiplexer([1, 1, 1]))
        for i, (axis, label) in enumerate(zip(dmp.axes, ("alpha", "beta", "gamma"))):
            prefix = f"orientation.{label}"
            position, velocity, _ = self._add_translation(
                prefix, axis, [angles0[i]], [goals[i]], [rates0[i]], goal_port, wire_goal=not goal_port)
            self._b.Connect(position, angle_mux.get_input_port(i))
            self._b.Connect(velocity, rate_mux.get_input_port(i))
            if split is not None:
                for port in self._goal_ports[prefix]:
                    self._b.Connect(split.get_output_port(i), port)
        combiner = self._add("orientation.combiner", EulerAxesCombiner())
        self._b.Connect(angle_mux.get_output_port(), combiner.angles_port)
        self._b.Connect(rate_mux.get_output_port(), combiner.rates_port)
        return combiner


def part_state(prefix: str, dmp, start, goal, start_velocity) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(y0, g, v0)`` of a linear part named ``prefix``: the given start, goal and velocity (checked,
    the errors naming the fields) or the demonstration's start and goal, at rest."""
    y0 = _vector("start" if prefix == "translation" else f"{prefix}.start", dmp.start, start)
    g = _vector("goal" if prefix == "translation" else f"{prefix}.goal", dmp.goal, goal)
    v0 = np.zeros(y0.size) if start_velocity is None else _vector(f"{prefix}.start_velocity", np.zeros(y0.size),
                                                                  start_velocity)
    return y0, g, v0


def orientation_ends(dmp, start, goal) -> tuple[np.ndarray, np.ndarray]:
    """The start and goal rotation matrices of an orientation part: given (matrix or quaternion) or
    the demonstration's."""
    r0 = dmp.start if start is None else as_rotation(start, "start_orientation")
    rg = dmp.goal if goal is None else as_rotation(goal, "goal_orientation")
    return r0, rg


def log_part_state(dmp, r0, rg, start_angular_velocity) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(y0, 0, y0')`` of a ``log_quaternion`` orientation's linear part ``y = -gamma`` (goal 0),
    :func:`drake_dmp.dmp.orientation_log.log_state` of the start, goal and angular velocity."""
    omega0 = np.zeros(3) if start_angular_velocity is None else _vector(
        "start_angular_velocity", np.zeros(3), start_angular_velocity)
    y0, v0 = log_state(dmp, r0, rg, omega0)
    return y0, np.zeros(3), v0


def _reads_step_phases(model) -> bool:
    """Whether a goal input's exact step may read the phases across the step: a linear part whose
    scaling is not ``per_axis`` (``goal_shift`` has an offset ``b(g)``, :func:`.exact.offsets`;
    ``rotodilation`` is not affine in the goal, its ``ForcingTerm`` reads them).  ``per_axis``'s
    ``b`` is zero (:func:`drake_dmp.dmp.dynamics.scaling_terms`), so its Diagram builds the
    canonical system without them: one system and two phase expressions fewer per step."""
    orientation = model.orientation
    parts = [model.translation] + list(getattr(orientation, "axes", None) or ())
    return any(part is not None and getattr(part, "scaling", None) != "per_axis" for part in parts)


def _step_mode(o: DmpDiagramOptions) -> str:
    """The checked fixed-step scheme of ``o`` (``"thesis"`` or ``"exact"``; ``None`` when continuous)."""
    if o.step not in ("thesis", "exact"):
        raise field_error(ParameterError, "step", o.step, "must be 'thesis' or 'exact'")
    return None if o.time_step is None else o.step


def _vector(field: str, default, value) -> np.ndarray:
    default = np.asarray(default, dtype=float)
    if value is None:
        return default
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.shape != default.shape or not np.all(np.isfinite(arr)):
        raise field_error(ParameterError, field, value, f"must be {default.size} finite numbers")
    return arr


def build_dmp_diagram(model, start=None, goal=None, start_orientation=None, goal_orientation=None,
                      duration=None, goal_port: bool = False, **options) -> DmpDiagram:
    """The Diagram of a learned model, from a given start to a given goal.

    Parameters
    ----------
    model : DmpModel
        The learned model (``drake_dmp.fit`` or ``drake_dmp.load``).
    start, goal : array_like, optional
        Positions of the model's columns; default: the demonstration's.
    start_orientation, goal_orientation : array_like, optional
        3x3 rotation matrix or (w, x, y, z) quaternion; default: the demonstration's.
    duration : float, optional
        Seconds the motion takes (``tau = duration / phase_horizon``); default: the demonstration's.
    goal_port : bool
        Export the inputs ``dmp.goal`` and ``dmp.goal_orientation``, so the goal may move.
    **options
        The other fields of :class:`DmpDiagramOptions` (``time_step``, ``phase_stop_gain``, ...).

    Returns
    -------
    DmpDiagram
        The Diagram, its ports named as in the module doc.
    """
    return DmpDiagram(model, DmpDiagramOptions(start=start, goal=goal, start_orientation=start_orientation,
                                               goal_orientation=goal_orientation, duration=duration,
                                               goal_port=goal_port, **options))


__all__ = ["DmpDiagram", "DmpDiagramOptions", "build_dmp_diagram"]
