"""A small harness to simulate a built station by hand: fix inputs, advance, read outputs.

    run = StationHarness.make("one_cube", arm_q={"left": q})
    run.fix("baxter.left.X_WE_desired", X_WE); run.advance(1.0)
    X_WC = run.out("cube.red.X_WC")       # a copy (Drake's Eval returns a live cache reference)
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator

from .builder import Station, build_station_with_handle, make_simulator
from .scenario import Scenario, as_scenario

#: Endpoint orientation with the gripper pointing straight down and the fingers closing along world y.
R_WE_DOWN = RotationMatrix.MakeYRotation(np.pi)


@dc.dataclass
class StationHarness:
    """A built station diagram, its Station handle and a Simulator."""

    diagram: object
    station: Station
    simulator: Simulator

    @classmethod
    def make(cls, scenario: Scenario | str | None = "default", arm_q=None, gripper_widths=None,
             cube_poses=None, meshcat=None) -> StationHarness:
        scenario = as_scenario(scenario)
        diagram, station = build_station_with_handle(scenario, meshcat)
        simulator = make_simulator(diagram, scenario)
        station.set_initial_conditions(simulator.get_mutable_context(), arm_q=arm_q,
                                       gripper_widths=gripper_widths, cube_poses=cube_poses)
        simulator.Initialize()
        return cls(diagram, station, simulator)

    @property
    def context(self):
        return self.simulator.get_mutable_context()

    def out(self, name: str):
        """The value of output ``name`` now (a copy)."""
        value = self.diagram.GetOutputPort(name).Eval(self.context)
        return RigidTransform(value) if isinstance(value, RigidTransform) else np.array(value)

    def fix(self, name: str, value) -> None:
        self.diagram.GetInputPort(name).FixValue(self.context, value)

    def advance(self, t: float) -> None:
        self.simulator.AdvanceTo(t)
