"""NFTSMC (5.4.1) on the disturbed double integrator (5.4.7), composed by hand (thesis 5.4.1).

Plant ``ẋ1 = x2, ẋ2 = 0.1 sin(20 t) + u``; surface (5.4.8)
``s = x1 + 0.63 sig^{5/3}(x1) + 0.2 sig^{5/3}(x2)``; control (5.4.1) with the boundary layer
``s/(|s| + 0.01)``; ``x(0) = (-0.05, 1)``.

    PYTHONPATH=. python examples/second_order_nftsmc.py --duration 3 [--plot nftsmc.png]
"""

import argparse

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from drake_smc.metrics import settling_time
from drake_smc.second_order import NftsmController, SecondOrderPlant


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=3.0, help="simulated time, s")
    parser.add_argument("--plot", default=None, help="save a figure to this PNG path")
    args = parser.parse_args()

    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("plant", SecondOrderPlant(disturbance_amplitude=0.1, disturbance_frequency=20.0))
    controller = builder.AddNamedSystem(
        "controller", NftsmController(alpha=0.63, beta=5.0, p=5, q=3, k=5.0, zeta=0.1, eps=0.01)
    )
    builder.Connect(plant.GetOutputPort("state"), controller.GetInputPort("estimated_state"))
    builder.Connect(controller.GetOutputPort("actuation"), plant.GetInputPort("actuation"))
    x_log = LogVectorOutput(plant.GetOutputPort("state"), builder, 1e-3)
    u_log = LogVectorOutput(controller.GetOutputPort("actuation"), builder, 1e-3)
    diagram = builder.Build()
    diagram.set_name("nftsmc_5_4_1")

    simulator = Simulator(diagram)
    ApplySimulatorConfig(
        SimulatorConfig(integration_scheme="runge_kutta3", accuracy=1e-6, max_step_size=1e-3),
        simulator,
    )
    context = simulator.get_mutable_context()
    plant.GetMyMutableContextFromRoot(context).SetContinuousState([-0.05, 1.0])
    simulator.AdvanceTo(args.duration)

    xs, us = x_log.FindLog(context), u_log.FindLog(context)
    t, x, u = xs.sample_times(), xs.data(), us.data()[0]
    t_s = settling_time(t, x[0], 1e-3)[0]
    print(f"simulated {t[-1]:.3f} s: x = [{x[0, -1]:.3e}, {x[1, -1]:.3e}], max|u| = {np.abs(u).max():.3f}")
    print(f"|x1| < 1e-3 from t = {t_s:.3f} s" if np.isfinite(t_s) else "|x1| not yet inside 1e-3")
    if args.plot:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(7, 5), layout="constrained")
        ax1, ax2 = fig.subplots(2, 1, sharex=True)
        ax1.plot(t, x[0], label="x1")
        ax1.plot(t, x[1], label="x2")
        ax1.set_ylabel("state")
        ax1.legend()
        ax2.plot(us.sample_times(), u, label="u")
        ax2.plot(t, -0.1 * np.sin(20 * t), "--", label="-0.1 sin(20t)")
        ax2.set_xlabel("t (s)")
        ax2.set_ylabel("u")
        ax2.legend()
        fig.savefig(args.plot)
        print(f"saved {args.plot}")


if __name__ == "__main__":
    main()
