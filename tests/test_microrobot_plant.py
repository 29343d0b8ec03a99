"""MicroRobotPlant, HighGainObserver and the gradient limits as Drake systems."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import SimulatorConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from drake_smc.microrobot.gradient_limit import (
    GradientScaling,
    add_gradient_limit,
    gradient_scaling,
)
from drake_smc.microrobot.observer import HighGainObserver
from drake_smc.microrobot.parameters import MicroRobotParameters
from drake_smc.microrobot.plant import FORCE_NAMES, MicroRobotPlant
from drake_smc.simulation import simulate


def test_plant_ports_and_derivatives():
    plant = MicroRobotPlant()
    assert [plant.get_input_port(i).get_name() for i in range(plant.num_input_ports())] == [
        "magnetic_gradient",
        "disturbance",
    ]
    assert {plant.get_output_port(i).get_name() for i in range(plant.num_output_ports())} == {
        "state",
        "position",
        "forces",
    }
    ctx = plant.CreateDefaultContext()
    np.testing.assert_allclose(ctx.get_continuous_state_vector().CopyToVector(), [0.001, 0, 0.002, 0])
    plant.get_magnetic_gradient_input_port().FixValue(ctx, [0.0, 0.0])
    m = plant.model
    passive = m.acceleration(0.0, 0.001, 0.0, 0.002, 0.0)
    xdot = plant.EvalTimeDerivatives(ctx).CopyToVector()
    np.testing.assert_allclose(xdot, [0.0, passive[0], 0.0, passive[1]], rtol=1e-12)
    # magnetic term a u, a = τ_m M / ρ = 235.54 (m/s²)/(T/m), and the disturbance D (m/s²)
    plant.get_magnetic_gradient_input_port().FixValue(ctx, [0.01, 0.036])
    plant.get_disturbance_input_port().FixValue(ctx, [0.01, -0.02])
    xdot2 = plant.EvalTimeDerivatives(ctx).CopyToVector()
    assert m.a == pytest.approx(0.95 * 1.95e6 / 7865.0)
    np.testing.assert_allclose(xdot2[[1, 3]] - xdot[[1, 3]], [m.a * 0.01 + 0.01, m.a * 0.036 - 0.02], rtol=1e-12)
    # forces output: N, the magnetic entry equals τ_m V M ∇B
    f = plant.GetOutputPort("forces").Eval(ctx)
    assert len(f) == len(FORCE_NAMES)
    assert f[FORCE_NAMES.index("magnetic_z")] == pytest.approx(0.95 * m.params.volume * 1.95e6 * 0.036)
    assert f[FORCE_NAMES.index("apparent_weight_z")] == pytest.approx(-1.198919e-5, rel=1e-6)
    # position is state-only: no direct feedthrough from either input
    assert not plant.HasDirectFeedthrough(0, plant.GetOutputPort("position").get_index())
    assert not plant.HasDirectFeedthrough(1, plant.GetOutputPort("state").get_index())


def _wall_run(gradient_z: float, duration: float):
    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("plant", MicroRobotPlant(MicroRobotParameters(centreline_amplitude=0.0)))
    src = builder.AddNamedSystem("gradient", ConstantVectorSource([0.0, gradient_z]))
    builder.Connect(src.get_output_port(), plant.get_magnetic_gradient_input_port())
    log = LogVectorOutput(plant.GetOutputPort("state"), builder, 1e-4)
    flog = LogVectorOutput(plant.GetOutputPort("forces"), builder, 1e-4)
    diagram = builder.Build()
    out = simulate(
        diagram,
        duration,
        SimulatorConfig(integration_scheme="implicit_euler", accuracy=1e-6, max_step_size=1e-3),
    )
    return plant, out, log.FindLog(out.context), flog.FindLog(out.context)


def test_driven_into_the_wall_the_integrator_survives_and_contact_balances():
    """-0.5 T/m pushes the robot (mass 1.41 µg) onto the lower wall at ~126 m/s² + weight."""
    plant, out, log, flog = _wall_run(-0.5, 0.2)
    z = log.data()[2]
    r = plant.params.radius
    assert np.all(np.isfinite(log.data()))
    pen = r - z  # h1 = z - r for the straight vessel
    assert pen.max() > 0  # it did reach the wall
    assert pen.max() < 70e-6  # the Hertz wall (E_w = 1 MPa) stops the impact within r/5 (34 µm seen)
    # at rest: the contact force balances magnet + apparent weight (N)
    f = flog.data()[:, -1]
    fz = {n: f[i] for i, n in enumerate(FORCE_NAMES)}
    load = -(fz["magnetic_z"] + fz["apparent_weight_z"] + fz["van_der_waals_z"] + fz["electrostatic_z"])
    assert fz["contact_z"] == pytest.approx(load, rel=1e-3)
    # the unloading memory δ_m is the largest deformation since the last lift-off (it rebounds) ...
    mem = out.context.get_discrete_state_vector().CopyToVector()
    last_free = np.nonzero(pen <= 0)[0][-1]
    assert mem[0] == pytest.approx(pen[last_free:].max(), rel=1e-2)
    # ... and the robot rests on the unloading branch (2.2.14): k δ_m^1.5 (δ/δ_m)^q = load, q = 2,
    # deeper than the loading branch's (load/k)^(2/3) would give
    k, dm = plant.model.stiffness, mem[0]
    assert pen[-1] == pytest.approx(dm * (load / (k * dm**1.5)) ** 0.5, rel=1e-2)
    assert pen[-1] > 1.1 * (load / k) ** (2.0 / 3.0)


def test_gradient_scaling_keeps_direction_and_bound():
    u = np.array([[0.3, -0.4], [0.01, 0.02]])
    ua = gradient_scaling(u, 0.08)
    assert np.linalg.norm(ua[0]) == pytest.approx(0.08)
    assert ua[0] / np.linalg.norm(ua[0]) == pytest.approx(u[0] / np.linalg.norm(u[0]))
    np.testing.assert_array_equal(ua[1], u[1])  # inside the bound: unchanged (k = 1)
    sys = GradientScaling(0.08)
    ctx = sys.CreateDefaultContext()
    sys.get_input_port().FixValue(ctx, [0.3, -0.4])
    np.testing.assert_allclose(sys.get_output_port().Eval(ctx), [0.048, -0.064])
    with pytest.raises(ValueError, match="gradient_limit"):
        add_gradient_limit(DiagramBuilder(), None, "clip")


def test_observer_converges_to_the_true_velocity():
    """Open loop (constant gradient), Table 3.1 gains and initial estimate errors (1 mm/s)."""
    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("plant", MicroRobotPlant())
    obs = builder.AddNamedSystem("observer", HighGainObserver(plant.model))
    src = builder.AddNamedSystem("gradient", ConstantVectorSource([0.0, 0.0362]))
    builder.Connect(src.get_output_port(), plant.get_magnetic_gradient_input_port())
    builder.Connect(src.get_output_port(), obs.GetInputPort("magnetic_gradient"))
    builder.Connect(plant.GetOutputPort("position"), obs.GetInputPort("position"))
    theta = builder.AddNamedSystem("theta", ConstantVectorSource([plant.model.theta]))
    builder.Connect(theta.get_output_port(), obs.GetInputPort("parameter_estimate"))
    xl = LogVectorOutput(plant.GetOutputPort("state"), builder, 1e-3)
    el = LogVectorOutput(obs.GetOutputPort("estimated_state"), builder, 1e-3)
    out = simulate(
        builder.Build(),
        0.05,
        SimulatorConfig(integration_scheme="implicit_euler", accuracy=1e-8, max_step_size=1e-3),
    )
    err = el.FindLog(out.context).data() - xl.FindLog(out.context).data()
    assert np.abs(err[[1, 3], 0]).max() > 5e-4  # started 1 mm/s off
    assert np.abs(err[:, -1]).max() < 1e-7  # exact model: converged (poles -845, -15155 1/s)
    with pytest.raises(ValueError, match="coefficients"):
        HighGainObserver(plant.model, coefficients=(-20, 20, -20, -20))


def test_error_poles_of_the_observer():
    """L·roots(s² + 20 s + 20) for Table 3.1's L = 800, g = -20."""
    roots = np.sort(np.roots([1.0, 20 * 800, 20 * 800**2]).real)
    assert roots == pytest.approx([-15155.4, -844.58], rel=1e-5)
    assert math.isclose(roots[0] * roots[1], 20 * 800**2)
