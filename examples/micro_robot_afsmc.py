"""AFSMC of the MRI-guided micro-robot (thesis ch. 3), composed by hand.

Blocks: centre-line reference → AFSMC → MRI gradient limit (3.4.1) → micro-robot plant ← disturbance D,
and the high-gain observer closing the loop from the MRI's position measurements.

    PYTHONPATH=. python examples/micro_robot_afsmc.py --duration 2 [--plot out.png]
"""

import argparse

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, LogVectorOutput, Sine, TrajectorySource

from drake_smc.microrobot.afsmc import AdaptiveFuzzySmc, AfsmcConfig
from drake_smc.microrobot.gradient_limit import GradientScaling
from drake_smc.microrobot.observer import HighGainObserver
from drake_smc.microrobot.parameters import MicroRobotParameters
from drake_smc.microrobot.plant import MicroRobotPlant
from drake_smc.microrobot.reference import CentrelineReference, reference_trajectory


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--duration", type=float, default=2.0, help="simulated time, s")
    ap.add_argument("--material", default="permendur", help="a Table 3.3 material")
    ap.add_argument("--plot", default="", help="save a figure to this path")
    args = ap.parse_args()

    params = MicroRobotParameters().with_material(args.material)
    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("plant", MicroRobotPlant(params))
    model = plant.model
    theta0 = 1.0 / (1.3 * params.relative_permittivity)  # ε̂(0) 30 % above the true 77
    controller = builder.AddNamedSystem("controller", AdaptiveFuzzySmc(model, AfsmcConfig(), theta0))
    observer = builder.AddNamedSystem("observer", HighGainObserver(model))
    limit = builder.AddNamedSystem("gradient_limit", GradientScaling(0.08))
    traj = reference_trajectory(model, CentrelineReference(speed=0.01), args.duration)
    reference = builder.AddNamedSystem("reference", TrajectorySource(traj, output_derivative_order=2))
    split = builder.AddNamedSystem("reference_split", Demultiplexer([4, 2]))
    disturbance = builder.AddNamedSystem("disturbance", Sine([0.01, 0.01], [4 * np.pi] * 2, [0.0, np.pi / 2], True))

    builder.Connect(reference.get_output_port(), split.get_input_port())
    builder.Connect(split.get_output_port(0), controller.GetInputPort("desired_state"))
    builder.Connect(split.get_output_port(1), controller.GetInputPort("desired_acceleration"))
    builder.Connect(controller.GetOutputPort("magnetic_gradient"), limit.get_input_port())
    builder.Connect(limit.get_output_port(), plant.get_magnetic_gradient_input_port())
    builder.Connect(disturbance.get_output_port(0), plant.get_disturbance_input_port())
    builder.Connect(plant.GetOutputPort("position"), observer.GetInputPort("position"))
    builder.Connect(limit.get_output_port(), observer.GetInputPort("magnetic_gradient"))
    builder.Connect(controller.GetOutputPort("parameter_estimate"), observer.GetInputPort("parameter_estimate"))
    builder.Connect(observer.GetOutputPort("estimated_state"), controller.GetInputPort("estimated_state"))
    x_log = LogVectorOutput(plant.GetOutputPort("state"), builder, 0.005)
    r_log = LogVectorOutput(reference.get_output_port(), builder, 0.005)
    u_log = LogVectorOutput(limit.get_output_port(), builder, 0.005)
    eps_log = LogVectorOutput(controller.GetOutputPort("estimated_permittivity"), builder, 0.005)
    diagram = builder.Build()

    simulator = Simulator(diagram)
    ApplySimulatorConfig(
        SimulatorConfig(integration_scheme="implicit_euler", accuracy=1e-6, max_step_size=0.01),
        simulator,
    )
    simulator.AdvanceTo(args.duration)
    ctx = simulator.get_context()
    t = x_log.FindLog(ctx).sample_times()
    x, ref = x_log.FindLog(ctx).data(), r_log.FindLog(ctx).data()
    u, eps = u_log.FindLog(ctx).data(), eps_log.FindLog(ctx).data()[0]
    e = np.vstack([x[0] - ref[0], x[2] - ref[1]])
    print(
        f"{params.magnetization:.3g} A/m robot, {args.duration:g} s: final |e| = ({1e6 * abs(e[0, -1]):.2f}, "
        f"{1e6 * abs(e[1, -1]):.2f}) µm, mean |u| = ({1e3 * np.mean(abs(u[0])):.1f}, {1e3 * np.mean(abs(u[1])):.1f})"
        f" mT/m, max |u| = {1e3 * np.max(np.linalg.norm(u, axis=0)):.1f} mT/m, ε̂ = {eps[-1]:.2f} (true 77)"
    )
    if args.plot:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(8, 6))
        axes = fig.subplots(3, 1, sharex=True)
        axes[0].plot(t, e.T * 1e6)
        axes[0].set_ylabel("e (µm)")
        axes[0].legend(["x", "z"])
        axes[1].plot(t, u.T * 1e3)
        axes[1].set_ylabel("∇B (mT/m)")
        axes[2].plot(t, eps)
        axes[2].set_ylabel("ε̂ (-)")
        axes[2].set_xlabel("t (s)")
        fig.savefig(args.plot)


if __name__ == "__main__":
    main()
