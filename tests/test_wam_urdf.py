"""The committed WAM URDFs: generated from the parameters, and a 4-DOF plant whose generalized
positions are the thesis's D-H angles (4.3.1)."""

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder

from drake_smc.wam.parameters import PARAMETER_SET_NAMES, forward_kinematics, get_parameters
from drake_smc.wam.plant import add_wam_plant, coulomb_friction_torque, make_wam_plant
from drake_smc.wam.urdf import (
    ACTUATOR_NAMES,
    DH_FRAME_NAMES,
    JOINT_NAMES,
    LINK_NAMES,
    make_wam_urdf,
    wam_urdf_path,
    write_wam_urdf,
)


@pytest.mark.parametrize("name", PARAMETER_SET_NAMES)
def test_committed_file_equals_generator_output(name):
    assert wam_urdf_path(name).read_text() == make_wam_urdf(name), (
        f"urdf/{wam_urdf_path(name).name} is stale: run `drake-smc urdf --params {name}`"
    )


def test_write_wam_urdf(tmp_path):
    path = write_wam_urdf("barrett_wam4", tmp_path / "x.urdf")
    assert path.read_text() == make_wam_urdf("barrett_wam4")


def _parse_alone(name):
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(wam_urdf_path(name)))
    plant.Finalize()
    return plant


@pytest.mark.parametrize("name", PARAMETER_SET_NAMES)
def test_parser_alone_gives_the_4dof_arm(name):
    p = get_parameters(name)
    plant = _parse_alone(name)
    assert plant.num_positions() == 4 and plant.num_velocities() == 4  # base welded in file
    assert plant.num_actuators() == 4
    np.testing.assert_array_equal(plant.GetEffortUpperLimits(), p.torque_limits)
    np.testing.assert_array_equal(plant.GetEffortLowerLimits(), -p.torque_limits)
    np.testing.assert_array_equal(plant.GetPositionLowerLimits(), p.position_lower)
    np.testing.assert_array_equal(plant.GetPositionUpperLimits(), p.position_upper)
    instance = plant.GetModelInstanceByName("wam")
    # q order = joint1..joint4; the actuation matrix is the identity in that order.
    for i, joint in enumerate(JOINT_NAMES):
        assert plant.GetJointByName(joint, instance).position_start() == i
    np.testing.assert_array_equal(plant.MakeActuationMatrix(), np.eye(4))
    assert [plant.get_joint_actuator(a).name() for a in plant.GetJointActuatorIndices()] == list(ACTUATOR_NAMES)
    # Masses as in the parameter set.
    for link, m in zip(LINK_NAMES, p.masses):
        assert plant.GetBodyByName(link).default_mass() == pytest.approx(m, rel=1e-15)


@pytest.mark.parametrize("name", PARAMETER_SET_NAMES)
def test_generalized_positions_are_dh_angles(name):
    """Pose of each D-H frame and COM of each link in the plant == D-H chain (4.3.1) at random q."""
    p = get_parameters(name)
    plant = _parse_alone(name)
    ctx = plant.CreateDefaultContext()
    rng = np.random.default_rng(7)
    for q in rng.uniform(p.position_lower, p.position_upper, (25, 4)):
        plant.SetPositions(ctx, q)
        T = forward_kinematics(p, q)
        for i in range(4):
            X = plant.GetFrameByName(DH_FRAME_NAMES[i]).CalcPoseInWorld(ctx).GetAsMatrix4()
            np.testing.assert_allclose(X, T[i], atol=1e-12)
            body = plant.GetBodyByName(LINK_NAMES[i])
            com_world = plant.EvalBodyPoseInWorld(ctx, body).multiply(body.CalcCenterOfMassInBodyFrame(ctx))
            np.testing.assert_allclose(com_world, T[i, :3, :3] @ p.com[i] + T[i, :3, 3], atol=1e-12)


def test_zero_configuration_is_the_barrett_home_geometry():
    """At q = 0 the WAM points straight up: elbow at (0.045, 0, 0.55) m, as in Barrett's D-H
    figure; the tool frame 0.3 m further along z_4 (offset back by a_4)."""
    plant = _parse_alone("thesis")
    ctx = plant.CreateDefaultContext()
    elbow = plant.GetFrameByName("dh_frame3").CalcPoseInWorld(ctx).translation()
    np.testing.assert_allclose(elbow, [0.045, 0.0, 0.55], atol=1e-12)
    tool = plant.GetFrameByName("tool").CalcPoseInWorld(ctx).translation()
    np.testing.assert_allclose(tool, [0.0, 0.0, 0.85], atol=1e-12)


def test_add_wam_plant_names_and_options():
    builder = DiagramBuilder()
    plant, _ = add_wam_plant(builder, "thesis", joint_damping=[0.1, 0.2, 0.3, 0.4], joint_friction=[1.0, 1.0, 0.5, 0.5])
    diagram = builder.Build()
    assert plant.get_name() == "plant" and plant.is_finalized()
    assert plant.HasModelInstanceNamed("wam")
    instance = plant.GetModelInstanceByName("wam")
    damping = [plant.GetJointByName(j, instance).default_damping() for j in JOINT_NAMES]
    np.testing.assert_allclose(damping, [0.1, 0.2, 0.3, 0.4])
    friction = diagram.GetSubsystemByName("joint_friction")
    ctx = diagram.CreateDefaultContext()
    plant_ctx = plant.GetMyMutableContextFromRoot(ctx)
    plant.SetVelocities(plant_ctx, [1.0, -1.0, 0.0, 0.005])
    out = friction.get_output_port(0).Eval(friction.GetMyContextFromRoot(ctx))
    np.testing.assert_allclose(
        out, coulomb_friction_torque(np.array([1.0, -1.0, 0.0, 0.005]), np.array([1.0, 1.0, 0.5, 0.5]), 0.01)
    )
    assert out[0] == pytest.approx(-1.0, abs=1e-6) and out[1] == pytest.approx(1.0, abs=1e-6)
    assert out[2] == 0.0


def test_make_wam_plant_custom_parameters():
    p = get_parameters().scaled(mass_scale=2.0)
    plant = make_wam_plant(p)
    assert plant.GetBodyByName("link1").default_mass() == pytest.approx(2 * 8.3936)
    assert plant.time_step() == 0.0
    assert make_wam_plant("thesis", time_step=0.001).time_step() == 0.001


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"params": "wam7"}, "thesis"),
        ({"time_step": -1.0}, "time_step"),
        ({"joint_damping": [1.0, 1.0]}, "joint_damping"),
        ({"joint_damping": [1.0, 1.0, -1.0, 1.0]}, "joint_damping"),
        ({"joint_friction": [1.0, np.inf, 1.0, 1.0]}, "joint_friction"),
    ],
)
def test_add_wam_plant_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        add_wam_plant(DiagramBuilder(), **kwargs)


@pytest.mark.parametrize("name", PARAMETER_SET_NAMES)
def test_urdf_is_standard_pinocchio_agrees(name):
    """A second URDF parser (urdfdom, via Pinocchio) reads the same arm: its RNEA equals
    Algorithm 1. Skipped when Pinocchio (extra `benchmark`) is not installed."""
    pin = pytest.importorskip("pinocchio")
    from drake_smc.wam.newton_euler import NewtonEulerWam

    model = pin.buildModelFromUrdf(str(wam_urdf_path(name)))
    model.gravity.linear = np.array([0.0, 0.0, -get_parameters(name).gravity])
    data = model.createData()
    assert model.nq == 4
    ne = NewtonEulerWam(name)
    rng = np.random.default_rng(1)
    for _ in range(20):
        q = rng.uniform(ne.params.position_lower, ne.params.position_upper)
        v, a = rng.uniform(-3, 3, 4), rng.uniform(-10, 10, 4)
        np.testing.assert_allclose(pin.rnea(model, data, q, v, a), ne.inverse_dynamics(q, v, a), rtol=1e-9, atol=1e-12)


def test_drake_ignores_urdf_joint_friction_but_honours_damping():
    """Why add_wam_plant models Coulomb friction as a separate system (see plant.py)."""

    def accel(text):
        plant = MultibodyPlant(0.0)
        Parser(plant).AddModelsFromString(text, "urdf")
        plant.Finalize()
        ctx = plant.CreateDefaultContext()
        plant.SetVelocities(ctx, [1.0, 1.0, 1.0, 1.0])
        plant.get_actuation_input_port().FixValue(ctx, np.zeros(4))
        return plant.EvalTimeDerivatives(ctx).CopyToVector()[4:]

    base = make_wam_urdf("thesis")
    axis = '<axis xyz="0 0 1"/>'
    damped = base.replace(axis, axis + '<dynamics damping="0.5"/>')
    damped_friction = base.replace(axis, axis + '<dynamics damping="0.5" friction="2.0"/>')
    np.testing.assert_array_equal(accel(damped_friction), accel(damped))
    assert np.abs(accel(damped) - accel(base)).max() > 1.0  # rad/s²
