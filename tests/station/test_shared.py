"""The station's shared helpers the task layer uses: footprints, tilt, contact labels, the logger."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_dmp.station import add_station, load_scenario
from drake_dmp.station.geometry import footprint_xy, polygons_separated, tilt_deg, yaw_rotation
from drake_dmp.station.logs import add_station_logger


@given(yaw=st.floats(-180, 180), x=st.floats(-1, 1), y=st.floats(-1, 1))
def test_footprint_is_the_rotated_rectangle(yaw, x, y):
    size = (0.045, 0.028, 0.045)
    corners = footprint_xy([x, y, 0.8], RotationMatrix.MakeZRotation(np.radians(yaw)), size)
    assert np.allclose(corners.mean(axis=0), [x, y])
    assert np.allclose(footprint_xy([x, y], yaw_rotation(yaw), size), corners)   # 2-D centre, plain array
    d = np.linalg.norm(corners[:, None] - corners[None], axis=-1)
    assert np.isclose(d.max(), np.hypot(*size[:2]))                              # diagonals
    assert not polygons_separated(corners, corners + 0.01)
    assert polygons_separated(corners, corners + [0.06, 0.0])


@given(roll=st.floats(-3.1, 3.1), pitch=st.floats(-1.5, 1.5), yaw=st.floats(-3.1, 3.1))
def test_tilt_is_the_angle_of_the_body_z_axis(roll, pitch, yaw):
    R = RollPitchYaw(roll, pitch, yaw).ToRotationMatrix()
    expected = np.degrees(np.arccos(np.clip(R.matrix()[:, 2] @ [0, 0, 1], -1, 1)))
    assert np.isclose(tilt_deg(R), expected, atol=1e-6)
    assert tilt_deg(R) == tilt_deg(R.matrix()) == tilt_deg(RigidTransform(R, [1, 2, 3]))


def test_logger_samples_poses_arm_angles_and_contacts():
    s = load_scenario("default")
    builder = DiagramBuilder()
    station = add_station(builder, s)
    logger = add_station_logger(builder, station, rate_hz=20.0, contacts_every=2)
    sim = Simulator(builder.Build())
    station.set_initial_conditions(sim.get_mutable_context())
    sim.AdvanceTo(0.5)
    log = logger.log()
    assert np.allclose(log.t, np.arange(11) * 0.05)
    X = log.poses("left")
    assert X.shape == (11, 4, 4)
    assert np.allclose(X[0], station.initial_endpoint_pose("left").GetAsMatrix4(), atol=1e-6)
    assert np.allclose(log.poses("red")[-1][:2, 3], s.cube("red").xy, atol=1e-4)
    assert np.allclose(log.arm_q("left")[0], station.controller_baxter.pose(s.baxter.initial_pose, "left"))
    assert {("cube_red", "world"), ("cube_blue", "world")} <= log.contacts     # cubes rest on the table
