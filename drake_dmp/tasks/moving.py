"""Goals that move during a run: the DMP's goal input follows a moved cube or target area.

A DMP's goal may change while it runs; the change reaches the transformation system through the
goal filter of Ijspeert et al. (2013), ``dg/dt = alpha_g (g_target - g)``, so a jump of the target
is a smooth, first-order change of the goal and the attractor's acceleration stays bounded.

* :func:`goal_filter` - that filter as a C++ ``AffineSystem`` started at the initial goal;
* :class:`BodyGoal` - the goal target computed from a body's measured pose (the reach goal
  follows the cube the plant simulates);
* :func:`follow_rollout` - a segment DMP's Diagram simulated with its ``dmp.goal`` input fed a
  goal that steps at a given time, through the filter (the sequenced execution's segment that is
  under way when the target area moves);
* :func:`move_body` - the event that moves a free body (a cube) by someone else's hand.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import AffineSystem, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from ..dmp.rollout import Movement
from ..systems.builder import build_dmp_diagram
from ..systems.collectable import LeafSystem
from ..systems.simulate import ACCURACY

#: ``1 / alpha_g`` of the goal filter [s]: a moved goal is 86 % there after 1 s, well inside the
#: 2-8 s segments that follow it, and a 10 cm jump asks the arm for at most 0.2 m/s of goal speed.
GOAL_TIME_CONSTANT = 0.5


def goal_filter(g0, time_constant: float = GOAL_TIME_CONSTANT, time_step: float | None = None) -> AffineSystem:
    """The goal filter ``dg/dt = (g_target - g) / time_constant``, its output ``g`` starting at ``g0``.

    Input ``g_target``, output ``g`` (both ``len(g0)``).  The state is ``g - g0`` (zero at the
    start, so no initial condition needs setting); with ``time_step`` the filter is its exact
    zero-order-hold discretisation at that period.

    Parameters
    ----------
    g0 : array_like
        The goal at the start (the static goal the DMP was built with).
    time_constant : float
        ``1 / alpha_g`` in seconds.
    time_step : float, optional
        A discrete period (the DMP's step); ``None`` is continuous.

    Returns
    -------
    pydrake.systems.primitives.AffineSystem
        The filter, named ``goal_filter``.
    """
    g0 = np.asarray(g0, dtype=float).reshape(-1)
    eye = np.eye(g0.size)
    if time_step:
        a = float(np.exp(-float(time_step) / time_constant))
        A, B = a * eye, (1.0 - a) * eye
    else:
        A, B = -eye / time_constant, eye / time_constant
    f0 = -B @ g0
    system = AffineSystem(A, B, f0, eye, np.zeros_like(eye), g0, float(time_step or 0.0))
    system.set_name("goal_filter")
    return system


class BodyGoal(LeafSystem):
    """Input ``X_WB`` (a body's measured pose); output ``goal`` (3) = ``goal_of(p_WB)``.

    ``goal_of`` is the task's own formula for the goal at a body position (for reach:
    :func:`drake_dmp.tasks.execution.moved_goal`), so the moving goal and the static one agree.
    """

    def __init__(self, goal_of):
        super().__init__()
        self._goal_of = goal_of
        self.pose_port = self.DeclareAbstractInputPort("X_WB", AbstractValue.Make(RigidTransform()))
        self.goal_port = self.DeclareVectorOutputPort("goal", 3, self._calc)
        self.set_name("body_goal")

    def _calc(self, context, out):
        out.SetFromVector(np.asarray(self._goal_of(self.pose_port.Eval(context).translation()), dtype=float))


def move_body(body, xy):
    """The event (``fn(root_context)`` for :meth:`drake_dmp.tasks.rig.Rig.run`) that puts the free
    ``body`` at ``xy``, keeping its height and orientation, at rest: the cube is lifted and set down
    elsewhere between two plant steps, a teleport standing in for a person moving it."""
    plant = body.GetParentPlant()

    def move(root_context):
        context = plant.GetMyMutableContextFromRoot(root_context)
        X = plant.GetFreeBodyPose(context, body)
        p = X.translation().copy()
        p[:2] = xy
        plant.SetFreeBodyPose(context, body, RigidTransform(X.rotation(), p))
        plant.SetFreeBodySpatialVelocity(context, body, SpatialVelocity(np.zeros(3), np.zeros(3)))

    return move


def follow_rollout(model, movement: Movement, goal_after, t_switch: float):
    """``model``'s ``movement`` whose goal target jumps to ``goal_after`` at ``t_switch`` seconds.

    The model's Diagram (``goal_port=True``) is simulated continuously with its ``dmp.goal`` fed
    the step from ``movement.goal`` through :func:`goal_filter`; ``dmp.goal_orientation`` stays
    ``movement.goal_orientation``.  Returns ``(t, positions (T, 3), orientations (T, 3, 3))`` at
    ``movement.samples`` even times over ``movement.duration``.
    """
    m = movement
    g0, g1 = np.asarray(m.goal, dtype=float), np.asarray(goal_after, dtype=float)
    builder = DiagramBuilder()
    dmp = builder.AddSystem(build_dmp_diagram(model, start=m.start, goal=g0, start_orientation=m.start_orientation,
                                              goal_orientation=m.goal_orientation, duration=m.duration,
                                              goal_port=True))
    step = PiecewisePolynomial.ZeroOrderHold([-1.0, max(float(t_switch), 0.0), float(m.duration) + 1.0],
                                             np.column_stack([g0, g1, g1]))
    source = builder.AddSystem(TrajectorySource(step))
    source.set_name("goal_target")
    filt = builder.AddSystem(goal_filter(g0))
    builder.Connect(source.get_output_port(), filt.get_input_port())
    builder.Connect(filt.get_output_port(), dmp.GetInputPort("dmp.goal"))
    simulator = Simulator(builder.Build())
    ApplySimulatorConfig(SimulatorConfig(integration_scheme="runge_kutta3", accuracy=ACCURACY, max_step_size=0.1,
                                         use_error_control=True, target_realtime_rate=0.0), simulator)
    simulator.Initialize()
    context = dmp.GetMyContextFromRoot(simulator.get_context())
    t = np.linspace(0.0, float(m.duration), int(m.samples))
    p, R = np.empty((t.size, 3)), np.empty((t.size, 3, 3))
    for k, t_k in enumerate(t):
        if k:
            simulator.AdvanceTo(t_k)
        p[k] = dmp.GetOutputPort("dmp.position").Eval(context)
        R[k] = np.asarray(dmp.GetOutputPort("dmp.rotation_matrix").Eval(context)).reshape(3, 3)
    return t, p, R
