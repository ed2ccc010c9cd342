"""Fixtures of the station tests: a small simulation harness around build_station_with_handle."""

from __future__ import annotations

import dataclasses as dc

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator

from drake_dmp.station import build_station_with_handle, load_scenario

#: Endpoint orientation with the gripper pointing straight down, fingers closing along world y.
R_DOWN = RotationMatrix.MakeYRotation(np.pi)


@dc.dataclass
class Run:
    """A built station, its simulator and root context."""

    diagram: object
    station: object
    simulator: Simulator

    @property
    def context(self):
        return self.simulator.get_mutable_context()

    def out(self, name: str):
        value = self.diagram.GetOutputPort(name).Eval(self.context)
        return RigidTransform(value) if isinstance(value, RigidTransform) else np.array(value)

    def fix(self, name: str, value) -> None:
        self.diagram.GetInputPort(name).FixValue(self.context, value)

    def advance(self, t: float) -> None:
        self.simulator.AdvanceTo(t)


def make_run(scenario="default", arm_q=None, **overrides) -> Run:
    scenario = load_scenario(scenario)
    for path, value in overrides.items():
        section, field = path.split("__")
        setattr(getattr(scenario, section), field, value)
    diagram, station = build_station_with_handle(scenario)
    simulator = Simulator(diagram)
    station.set_initial_conditions(simulator.get_mutable_context(), arm_q=arm_q)
    simulator.Initialize()
    return Run(diagram, station, simulator)


@pytest.fixture
def run_factory():
    return make_run
