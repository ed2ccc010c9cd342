"""Our Baxter model against the facts sheet (``BAXTER_FACTS.md``): FK, limits, masses, collisions,
gripper, packaging.  Budget: 20 s.

The expected numbers are typed here from the sheet, independently of the generator's tables:
§6 FK values (printed to 5 decimals, so they are compared to within half a unit of the last digit),
and an independent numpy FK built from the §2.4 joint table that must agree with the plant to 1e-9.
"""

from __future__ import annotations

import importlib.util
import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydrake.geometry import Box
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import JointActuatorIndex, PdControllerGains
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_dmp import paths
from drake_dmp.errors import ParameterError
from drake_dmp.station.baxter import MODEL_URL, SIDES, add_baxter, named_pose

PRINTED = 5.01e-6  # half a unit in the 5th decimal of the sheet's printed numbers, plus float noise
PI2 = 1.57079632679


# ---------------------------------------------------------------- fixtures -----------------------
@pytest.fixture(scope="module")
def station():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=2e-3, discrete_contact_approximation="sap"), builder)
    baxter = add_baxter(plant)
    plant.Finalize()
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    return plant, scene_graph, baxter, diagram, context


def _rel(plant, context, baxter, frame_name):
    return plant.CalcRelativeTransform(context, baxter.base_frame(), plant.GetFrameByName(frame_name))


# ---------------------------------------------------------------- model file ---------------------
def test_committed_urdf_equals_generated_and_keeps_credit():
    script = paths.models_dir() / "baxter" / "generate_baxter.py"
    spec = importlib.util.spec_from_file_location("generate_baxter", script)
    generator = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(generator)
    text = (paths.models_dir() / "baxter" / "baxter.urdf").read_text()
    assert text == generator.build_urdf(), "baxter.urdf is stale: run models/baxter/generate_baxter.py"
    assert ("Kinematic and inertial parameters taken from Rethink Robotics' baxter_common "
            "(BSD-3-Clause, (c) 2013-2015 Rethink Robotics).") in text


def test_loads_from_installed_package_path_with_callers_parser():
    plant = MultibodyPlant(1e-3)
    parser = Parser(plant)
    parser.package_map().AddPackageXml(str(paths.package_xml()))
    resolved = parser.package_map().GetPath("drake_dmp")
    assert (paths.models_dir() / "baxter" / "baxter.urdf").exists()
    assert resolved.rstrip("/") == str(paths.models_dir()).rstrip("/")
    parser.SetStrictParsing()  # any warning (unsupported element, ignored mimic...) is an error
    baxter = add_baxter(plant, parser=parser, X_WB=RigidTransform([0.1, 0.0, 0.9242]))
    plant.Finalize()
    assert plant.GetModelInstanceName(baxter.model_instance) == "baxter"
    X_WB = plant.CalcRelativeTransform(plant.CreateDefaultContext(), plant.world_frame(), baxter.base_frame())
    np.testing.assert_allclose(X_WB.translation(), [0.1, 0.0, 0.9242], atol=1e-12)
    assert MODEL_URL == "package://drake_dmp/baxter/baxter.urdf"


# ---------------------------------------------------------------- FK (sheet §6) ------------------
# frame: (position in base, quaternion wxyz) for the four standard poses.
SHEET_FK = {
    "zero": {"left_hand": ((0.79746, 0.99246, 0.32098), (0.65328, -0.27060, 0.65328, 0.27060)),
             "left_gripper": ((0.90897, 1.10398, 0.32098), (0.65328, -0.27060, 0.65328, 0.27060)),
             "right_hand": ((0.79746, -0.99246, 0.32098), (0.65328, 0.27060, 0.65328, -0.27060)),
             "right_gripper": ((0.90897, -1.10398, 0.32098), (0.65328, 0.27060, 0.65328, -0.27060))},
    "neutral": {"left_hand": ((0.63393, 0.82893, 0.21935), (0.05116, -0.38210, 0.92246, 0.02119)),
                "left_gripper": ((0.64626, 0.84126, 0.06262), (0.05116, -0.38210, 0.92246, 0.02119)),
                "right_hand": ((0.63393, -0.82893, 0.21935), (0.05116, 0.38210, 0.92246, -0.02119)),
                "right_gripper": ((0.64626, -0.84126, 0.06262), (0.05116, 0.38210, 0.92246, -0.02119))},
    "untucked": {"left_hand": ((0.57123, 0.18079, 0.27115), (0.02550, 0.14077, 0.98965, 0.01165)),
                 "left_gripper": ((0.57971, 0.18329, 0.11370), (0.02550, 0.14077, 0.98965, 0.01165)),
                 "right_hand": ((0.57123, -0.18079, 0.27115), (0.02550, -0.14077, 0.98965, -0.01165)),
                 "right_gripper": ((0.57971, -0.18329, 0.11370), (0.02550, -0.14077, 0.98965, -0.01165))},
    "tucked": {"left_hand": ((-0.12538, 0.35744, 0.08642), (0.04058, -0.98442, 0.16704, 0.03695)),
               "left_gripper": ((-0.13472, 0.37198, -0.07033), (0.04058, -0.98442, 0.16704, 0.03695)),
               "right_hand": ((-0.12538, -0.35744, 0.08642), (0.04058, 0.98442, 0.16704, -0.03695)),
               "right_gripper": ((-0.13472, -0.37198, -0.07033), (0.04058, 0.98442, 0.16704, -0.03695))},
}


@pytest.mark.parametrize("pose", list(SHEET_FK))
def test_fk_matches_sheet_section_6(station, pose):
    plant, _, baxter, _, _ = station
    context = plant.CreateDefaultContext()
    baxter.set_pose(context, pose)
    for frame, (p_expected, q_expected) in SHEET_FK[pose].items():
        X = _rel(plant, context, baxter, frame)
        np.testing.assert_allclose(X.translation(), p_expected, atol=PRINTED, err_msg=f"{pose} {frame}")
        q = X.rotation().ToQuaternion().wxyz()
        q = q if np.dot(q, q_expected) >= 0 else -q
        np.testing.assert_allclose(q, q_expected, atol=PRINTED, err_msg=f"{pose} {frame}")


def test_world_heights_with_the_default_weld(station):
    """Sheet §6.1: at q = 0 the hands sit at world z 1.25098 (base at 0.93), s0 origins at 1.05963."""
    plant, _, baxter, _, _ = station
    context = plant.CreateDefaultContext()
    baxter.set_pose(context, "zero")
    for side in SIDES:
        p = plant.CalcRelativeTransform(context, plant.world_frame(), baxter.hand_frame(side)).translation()
        assert abs(p[2] - 1.25098) < PRINTED
        s0 = plant.GetJointByName(f"{side}_s0").frame_on_child()
        p0 = plant.CalcRelativeTransform(context, plant.world_frame(), s0).translation()
        np.testing.assert_allclose(p0, [0.06403, 0.25903 if side == "left" else -0.25903, 1.05963], atol=PRINTED)


# Independent FK from the sheet's §2.4 table (xyz, rpy of each joint origin; all axes +z).
_MOUNT = {"left": ((0.024645, 0.219645, 0.118588), (0, 0, 0.7854)),
          "right": ((0.024645, -0.219645, 0.118588), (0, 0, -0.7854))}
_CHAIN = [((0.055695, 0, 0.011038), (0, 0, 0)), ((0.069, 0, 0.27035), (-PI2, 0, 0)),
          ((0.102, 0, 0), (PI2, 0, PI2)), ((0.069, 0, 0.26242), (-PI2, -PI2, 0)),
          ((0.10359, 0, 0), (PI2, 0, PI2)), ((0.01, 0, 0.2707), (-PI2, -PI2, 0)),
          ((0.115975, 0, 0), (PI2, 0, PI2))]


def _numpy_fk(side, q):
    def tf(xyz, rpy):
        X = np.eye(4)
        X[:3, :3] = RollPitchYaw(*rpy).ToRotationMatrix().matrix()
        X[:3, 3] = xyz
        return X

    def rz(a):
        X = np.eye(4)
        X[:2, :2] = [[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]
        return X

    X = tf(*_MOUNT[side])
    for (xyz, rpy), angle in zip(_CHAIN, q):
        X = X @ tf(xyz, rpy) @ rz(angle)
    hand = X @ tf((0, 0, 0.11355), (0, 0, 0))
    return hand, hand @ tf((0, 0, 0.1577), (0, 0, 0))


_MAX_ERR = {"position": 0.0, "rotation": 0.0}


def _compare_with_numpy(plant, context, baxter, side, q):
    for frame, X_np in zip((baxter.hand_frame(side), baxter.gripper_frame(side)), _numpy_fk(side, q)):
        X = plant.CalcRelativeTransform(context, baxter.base_frame(), frame).GetAsMatrix4()
        dp = np.abs(X[:3, 3] - X_np[:3, 3]).max()
        dr = np.abs(X[:3, :3] - X_np[:3, :3]).max()
        _MAX_ERR["position"] = max(_MAX_ERR["position"], dp)
        _MAX_ERR["rotation"] = max(_MAX_ERR["rotation"], dr)
        assert dp < 1e-9 and dr < 1e-9, (side, q, dp, dr)


def test_fk_equals_independent_numpy_fk_in_standard_poses(station):
    plant, _, baxter, _, _ = station
    context = plant.CreateDefaultContext()
    for pose in ("zero", "neutral", "untucked", "tucked"):
        baxter.set_pose(context, pose)
        for side in SIDES:
            _compare_with_numpy(plant, context, baxter, side, named_pose(pose)[side])


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=7, max_size=7), st.sampled_from(SIDES))
def test_fk_equals_independent_numpy_fk_anywhere_in_the_limits(station, u, side):
    plant, _, baxter, _, _ = station
    lower, upper = baxter.position_limits(side)
    q = lower + np.asarray(u) * (upper - lower)
    context = plant.CreateDefaultContext()
    baxter.set_arm_positions(context, side, q)
    _compare_with_numpy(plant, context, baxter, side, q)


# ---------------------------------------------------------------- limits (sheet §2.3, §2.4) ------
SHEET_LIMITS = {  # joint: (lower, upper, velocity, effort)
    "s0": (-1.70167993878, 1.70167993878, 1.5, 50), "s1": (-2.147, 1.047, 1.5, 50),
    "e0": (-3.05417993878, 3.05417993878, 1.5, 50), "e1": (-0.05, 2.618, 1.5, 50),
    "w0": (-3.059, 3.059, 4.0, 15), "w1": (-1.57079632679, 2.094, 4.0, 15), "w2": (-3.059, 3.059, 4.0, 15),
}


def test_joint_limits_equal_the_sheet_for_all_15_joints(station):
    plant, _, baxter, _, _ = station
    expected = {f"{side}_{j}": v for side in SIDES for j, v in SHEET_LIMITS.items()}
    expected["head_pan"] = (-1.3963, 1.3963, 10000, 50000)
    assert len(expected) == 15
    for name, (lower, upper, velocity, effort) in expected.items():
        joint = plant.GetJointByName(name)
        assert joint.position_lower_limits()[0] == lower and joint.position_upper_limits()[0] == upper, name
        assert joint.velocity_upper_limits()[0] == velocity and joint.velocity_lower_limits()[0] == -velocity
        assert plant.GetJointActuatorByName(f"{name}_motor").effort_limit() == effort, name
        assert joint.default_damping() == 0.7, name
    for side in SIDES:
        lo, hi = baxter.position_limits(side)
        np.testing.assert_array_equal(lo, [v[0] for v in SHEET_LIMITS.values()])
        np.testing.assert_array_equal(hi, [v[1] for v in SHEET_LIMITS.values()])
        np.testing.assert_array_equal(baxter.velocity_limits(side), [v[2] for v in SHEET_LIMITS.values()])
        np.testing.assert_array_equal(baxter.effort_limits(side), [v[3] for v in SHEET_LIMITS.values()])
        for q in (baxter.pose(name, side) for name in ("neutral", "untucked", "tucked")):
            assert np.all(q >= lo) and np.all(q <= hi)


def test_actuators_and_indices(station):
    plant, _, baxter, _, _ = station
    names = baxter.actuated_joint_names
    assert len(names) == 17 and plant.num_actuators() == 17
    assert set(names) == ({f"{s}_{j}" for s in SIDES for j in SHEET_LIMITS} | {"head_pan"}
                          | {"l_gripper_l_finger_joint", "r_gripper_l_finger_joint"})
    B = plant.MakeActuationMatrix()
    for side in SIDES:
        u_idx, v_idx = baxter.arm_actuator_indices(side), baxter.arm_velocity_indices(side)
        assert np.all(B[v_idx][:, u_idx] == np.eye(7))
        assert list(baxter.arm_position_indices(side)) == [
            plant.GetJointByName(n).position_start() for n in baxter.arm_joint_names[side]]


# ---------------------------------------------------------------- masses (sheet §3.1, §4) --------
def test_masses_sum_to_the_sheet_totals(station):
    plant, _, baxter, _, _ = station

    def mass(names):
        return sum(plant.GetBodyByName(n).default_mass() for n in names)

    links = ("upper_shoulder", "lower_shoulder", "upper_elbow", "lower_elbow", "upper_forearm",
             "lower_forearm", "wrist", "hand")
    for side in SIDES:
        assert abs(mass(f"{side}_{n}" for n in links) - 19.711) < 5e-4
        gripper = [f"{side}_gripper_base"] + [f"{side[0]}_gripper_{f}_finger{t}" for f in "lr" for t in ("", "_tip")]
        assert abs(mass(gripper) - (0.3 + 2 * (0.02 + 0.01))) < 1e-12
    assert abs(mass(("torso", "head", "screen")) - 36.324) < 5e-4
    robot = 36.324 + 2 * 19.711
    grippers = 2 * 0.36
    bodies = [plant.get_body(i) for i in plant.GetBodyIndices(baxter.model_instance)]
    total = sum(b.default_mass() for b in bodies)
    assert abs(total - grippers - plant.GetBodyByName("pedestal").default_mass() - 75.75) < 5e-3
    assert abs(total - grippers - 136.61) < 5e-3
    assert abs(robot - 75.746) < 1e-9
    # Placeholder links of the source became frames: every body is a real, physically valid body.
    for body in bodies:
        assert body.default_mass() >= 0.01, body.name()
        assert body.default_spatial_inertia().IsPhysicallyValid(), body.name()
    for frame in ("base", "left_arm_mount", "right_arm_mount", "left_hand_camera", "head_camera",
                  "sonar_ring", "left_gripper", "right_gripper", "display"):
        assert not plant.HasBodyNamed(frame) and plant.HasFrameNamed(frame, baxter.model_instance)


# ---------------------------------------------------------------- self-collision -----------------
def _penetrations(scene_graph, diagram, context):
    query = scene_graph.get_query_output_port().Eval(scene_graph.GetMyContextFromRoot(context))
    inspector = scene_graph.model_inspector()
    return [(inspector.GetName(p.id_A), inspector.GetName(p.id_B), p.depth)
            for p in query.ComputePointPairPenetration()]


@pytest.mark.parametrize("pose", ["zero", "neutral", "untucked"])
@pytest.mark.parametrize("jaw", ["closed", "open"])
def test_no_self_collision_in_standard_poses(station, pose, jaw):
    plant, scene_graph, baxter, diagram, root = station
    context = plant.GetMyContextFromRoot(root)
    baxter.set_pose(context, pose)
    for side in SIDES:
        l_joint, r_joint = baxter.finger_joint_names[side]
        q = 0.0 if jaw == "closed" else baxter.finger_stroke
        plant.GetJointByName(l_joint).set_translation(context, q)
        plant.GetJointByName(r_joint).set_translation(context, -q)
    assert _penetrations(scene_graph, diagram, root) == []


def test_tucked_pose_touches_the_torso_so_the_query_is_live(station):
    """The shipping pose rests the elbows on the torso (Rethink suppresses collision avoidance for
    it); our envelopes overlap there, which shows the penetration query above is not vacuous."""
    plant, scene_graph, baxter, diagram, root = station
    baxter.set_pose(plant.GetMyContextFromRoot(root), "tucked")
    pairs = {tuple(sorted((a.split("::")[1].rsplit("_collision", 1)[0], b.split("::")[1].rsplit("_collision", 1)[0])))
             for a, b, _ in _penetrations(scene_graph, diagram, root)}
    assert ("left_upper_elbow", "torso") in pairs and ("right_upper_elbow", "torso") in pairs


def test_collision_filters_cover_exactly_the_pairs_that_overlap_by_design(station):
    plant, scene_graph, _, _, _ = station
    inspector = scene_graph.model_inspector()

    def geometries(link):
        found = plant.GetCollisionGeometriesForBody(plant.GetBodyByName(link))
        assert found, link
        return found

    def filtered(a, b):
        return all(inspector.CollisionFiltered(g, h) for g in geometries(a) for h in geometries(b))

    chain = ["upper_shoulder", "lower_shoulder", "upper_elbow", "lower_elbow", "upper_forearm",
             "lower_forearm", "wrist"]
    for side in SIDES:
        links = [f"{side}_{n}" for n in chain]
        for parent, child in itertools.pairwise(links):
            assert filtered(parent, child), (parent, child)
        assert filtered(f"{side}_upper_shoulder", "torso") and filtered(f"{side}_lower_shoulder", "torso")
        assert filtered(f"{side}_upper_shoulder", f"{side}_upper_elbow")
        assert filtered(f"{side}_gripper_base", f"{side[0]}_gripper_l_finger")
        # Pairs that can really meet stay active.
        assert not filtered(f"{side}_upper_elbow", "torso") and not filtered(f"{side}_wrist", "pedestal")
        assert not filtered(f"{side}_upper_elbow", f"{side}_upper_forearm")
        assert not filtered(f"{side[0]}_gripper_l_finger_tip", "torso")
    assert filtered("torso", "pedestal") and filtered("head", "torso") and filtered("screen", "torso")
    assert not filtered("left_upper_forearm", "right_upper_forearm")


# ---------------------------------------------------------------- gripper (sheet §4) -------------
def _tip_gap(plant, scene_graph, side, context):
    """Inner jaw gap along gripper-base y, from the tips' collision shapes and poses.

    (SceneGraph's box-box signed distance is unreliable for parallel faces at this scale, so the
    faces are computed from the shapes; the closed gap is cross-checked against SceneGraph.)
    """
    inspector = scene_graph.model_inspector()
    X_GbW = plant.CalcRelativeTransform(context, plant.GetFrameByName(f"{side}_gripper_base"),
                                        plant.world_frame())
    faces = []
    for finger, inward in zip("lr", (-1.0, +1.0)):
        body = plant.GetBodyByName(f"{side[0]}_gripper_{finger}_finger_tip")
        geometry = plant.GetCollisionGeometriesForBody(body)[0]
        X_GbG = X_GbW @ plant.EvalBodyPoseInWorld(context, body) @ inspector.GetPoseInFrame(geometry)
        shape = inspector.GetShape(geometry)
        assert np.allclose(X_GbG.rotation().matrix(), np.eye(3), atol=1e-12)
        half = shape.depth() / 2 if isinstance(shape, Box) else shape.radius()
        faces.append(X_GbG.translation()[1] + inward * half)
    return faces[0] - faces[1]


def test_jaw_gap_range_at_slot_2(station):
    plant, scene_graph, baxter, _, root = station
    context = plant.GetMyContextFromRoot(root)
    baxter.set_pose(context, "neutral")
    expected = {"left": (0.0153, 0.0570), "right": (0.0111, 0.0528)}  # paddle / half-round tips
    for side in SIDES:
        l_joint, r_joint = (plant.GetJointByName(n) for n in baxter.finger_joint_names[side])
        assert l_joint.position_lower_limits()[0] == 0 and l_joint.position_upper_limits()[0] == 0.020833
        assert r_joint.position_lower_limits()[0] == -0.020833 and r_joint.position_upper_limits()[0] == 0
        for q, gap in zip((0.0, 0.020833), expected[side]):
            l_joint.set_translation(context, q)
            r_joint.set_translation(context, -q)
            assert abs(_tip_gap(plant, scene_graph, side, context) - gap) < 1e-4, (side, q)
            if q == 0.0:
                query = scene_graph.get_query_output_port().Eval(scene_graph.GetMyContextFromRoot(root))
                ids = [plant.GetCollisionGeometriesForBody(
                    plant.GetBodyByName(f"{side[0]}_gripper_{f}_finger_tip"))[0] for f in "lr"]
                distance = query.ComputeSignedDistancePairClosestPoints(ids[0], ids[1]).distance
                assert abs(distance - gap) < 1e-4
        closed, opened = baxter.jaw_gap_range(side)
        assert abs(closed - expected[side][0]) < 1e-12 and abs(opened - expected[side][1]) < 1e-4
        assert closed < 0.045 < opened  # the thesis cube (4.5 cm) fits and can be squeezed
        assert abs(baxter.finger_position_for_gap(side, 0.045) - (0.045 - closed) / 2) < 1e-15
        with pytest.raises(ParameterError, match="gap"):
            baxter.finger_position_for_gap(side, opened + 1e-3)


@settings(max_examples=25, deadline=None)
@given(st.floats(0.0, 1.0), st.sampled_from(SIDES))
def test_jaw_gap_is_closed_gap_plus_twice_the_finger_position(station, u, side):
    plant, scene_graph, baxter, _, root = station
    context = plant.GetMyContextFromRoot(root)
    q = u * baxter.finger_stroke
    l_joint, r_joint = (plant.GetJointByName(n) for n in baxter.finger_joint_names[side])
    l_joint.set_translation(context, q)
    r_joint.set_translation(context, -q)
    gap = _tip_gap(plant, scene_graph, side, context)
    assert abs(gap - (baxter.jaw_gap_range(side)[0] + 2 * q)) < 1e-12
    assert abs(baxter.finger_position_for_gap(side, min(gap, baxter.jaw_gap_range(side)[1])) - q) < 1e-12


def test_pedestal_feet_end_at_the_sheets_floor_height(station):
    """Sheet §2.2: the pedestal's lowest point is z = -0.9242 in base, so with the default weld at
    0.93 m the feet float 5.8 mm above the floor, as in Rethink's simulator."""
    plant, scene_graph, _, _, _ = station
    inspector = scene_graph.model_inspector()
    lowest = min(inspector.GetPoseInFrame(g).translation()[2] - inspector.GetShape(g).height() / 2
                 for g in plant.GetCollisionGeometriesForBody(plant.GetBodyByName("pedestal"))
                 if isinstance(inspector.GetShape(g), Box))
    assert abs(lowest - (-0.9242)) < 1e-9


def test_coupled_fingers_and_pd_actuators_are_stable_under_sap():
    """SAP's implicit PD drives all 17 actuators; the r fingers follow the l fingers (mimic -1).

    Gravity is off for Baxter as in the station (the real robot's shoulder springs and gravity
    compensation carry the arm: in the neutral pose s1 needs 50.2 N·m, above its 50 N·m limit).
    No reflected (rotor) inertia is needed: the light wrist links stay stable at kp = 200.
    """
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(time_step=5e-3, discrete_contact_approximation="sap"),
                                 builder)
    baxter = add_baxter(plant)
    plant.set_gravity_enabled(baxter.model_instance, False)
    baxter.set_default_pose("neutral")
    for k in range(plant.num_actuators()):
        actuator = plant.get_mutable_joint_actuator(JointActuatorIndex(k))
        joint = actuator.joint().name()
        kp, kd = (2000.0, 20.0) if "finger" in joint else (800.0, 80.0) if joint[-2] in "seh" else (200.0, 10.0)
        actuator.set_controller_gains(PdControllerGains(p=kp, d=kd))
    plant.Finalize()
    names = baxter.actuated_joint_names
    q_start = np.array([plant.GetJointByName(n).default_positions()[0] for n in names])
    q_goal = q_start + np.where(["finger" in n for n in names], 0.015, 0.1)
    source = builder.AddSystem(ConstantVectorSource(np.concatenate([q_goal, np.zeros(len(names))])))
    builder.Connect(source.get_output_port(), plant.get_desired_state_input_port(baxter.model_instance))
    simulator = Simulator(builder.Build())
    context = plant.GetMyContextFromRoot(simulator.get_context())
    simulator.AdvanceTo(1.5)
    q = np.array([plant.GetJointByName(n).GetOnePosition(context) for n in names])
    np.testing.assert_allclose(q, q_goal, atol=2e-3)
    assert np.abs(plant.GetVelocities(context)).max() < 1e-2
    for side in SIDES:
        l_joint, r_joint = (plant.GetJointByName(n) for n in baxter.finger_joint_names[side])
        assert abs(r_joint.GetOnePosition(context) + l_joint.GetOnePosition(context)) < 1e-4


# ---------------------------------------------------------------- typed errors -------------------
def test_bad_input_raises_typed_errors_naming_the_field():
    plant = MultibodyPlant(1e-3)
    plant.Finalize()
    with pytest.raises(ParameterError, match="plant"):
        add_baxter(plant)
    tamsi = MultibodyPlant(MultibodyPlantConfig(time_step=1e-3).time_step)
    from pydrake.multibody.plant import DiscreteContactApproximation
    tamsi.set_discrete_contact_approximation(DiscreteContactApproximation.kTamsi)
    with pytest.raises(ParameterError, match="discrete_contact_approximation"):
        add_baxter(tamsi)
    with pytest.raises(ParameterError, match="X_WB"):
        add_baxter(MultibodyPlant(1e-3), X_WB=[0, 0, 0.93])
    with pytest.raises(ParameterError, match="pose='folded'"):
        named_pose("folded")
    good = MultibodyPlant(1e-3)
    baxter = add_baxter(good, X_WB=RigidTransform(RotationMatrix.MakeZRotation(0.3), [0, 0, 0.93]))
    good.Finalize()
    with pytest.raises(ParameterError, match="side='middle'"):
        baxter.hand_frame("middle")
    with pytest.raises(ParameterError, match="q="):
        baxter.set_arm_positions(good.CreateDefaultContext(), "left", [0.0] * 6)
