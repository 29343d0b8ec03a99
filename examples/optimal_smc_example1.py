"""Optimal sliding mode control of Example 1 (thesis §6.6): ẋ = -x³ + u + ζ, J = ∫ ½x² + u² dt.

Composes the closed loop by hand — plant, disturbance ζ = 0.01 sin 4πt, the adaptive-critic optimal
SMC, the in-diagram cost [J1, J2] and a logger — runs it and prints the costs beside the analytic
HJB value J*(x0) (the optimum for ζ = 0).

    python examples/optimal_smc_example1.py --duration 10 [--plot example1.png]
"""

import argparse

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, Sine

from drake_smc.optimal.comparison import hjb_value_example1
from drake_smc.optimal.controller import OptimalSlidingModeController
from drake_smc.optimal.cost import RunningCost
from drake_smc.optimal.examples_systems import Example1Plant, example1_drift


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=10.0, help="simulated time, s")
    parser.add_argument("--plot", help="save a plot of x(t) and u(t) to this PNG path")
    args = parser.parse_args()

    x0 = 0.1
    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("plant", Example1Plant(x0))
    zeta = builder.AddNamedSystem("disturbance", Sine(0.01, 4 * np.pi, 0.0, 1))  # 0.01 sin 4πt
    # Steps 1-5 of §6.5: s = x + φ, M = 5, ε = 0.1 (η = 50), L = ½x², critic ½(w·x̄)² + ½|w|².
    controller = builder.AddNamedSystem(
        "controller",
        OptimalSlidingModeController(
            c=[], M=5.0, epsilon=0.1, f=example1_drift, L=lambda x: 0.5 * x[0] ** 2, w0=[10.0, 12.0]
        ),
    )
    cost = builder.AddNamedSystem("cost", RunningCost(1, 1))
    builder.Connect(plant.GetOutputPort("state"), controller.GetInputPort("estimated_state"))
    builder.Connect(controller.GetOutputPort("control"), plant.GetInputPort("actuation"))
    builder.Connect(zeta.get_output_port(0), plant.GetInputPort("disturbance"))
    builder.Connect(plant.GetOutputPort("state"), cost.GetInputPort("state"))
    builder.Connect(controller.GetOutputPort("control"), cost.GetInputPort("control"))
    x_log = LogVectorOutput(plant.GetOutputPort("state"), builder, 0.01)
    u_log = LogVectorOutput(controller.GetOutputPort("control"), builder, 0.01)
    diagram = builder.Build()

    simulator = Simulator(diagram)
    ctx = simulator.get_mutable_context()
    # Step 9: φ(0) = -x(0) so that s(0) = 0 (Theorem 6.3.1).
    controller.SetInitialState(controller.GetMyMutableContextFromRoot(ctx), [x0])
    integrator = simulator.get_mutable_integrator()
    integrator.set_target_accuracy(1e-8)
    integrator.set_maximum_step_size(0.01)
    simulator.AdvanceTo(args.duration)

    J1, J2 = cost.GetOutputPort("cost").Eval(cost.GetMyContextFromRoot(ctx))
    x_T = plant.GetOutputPort("state").Eval(plant.GetMyContextFromRoot(ctx))[0]
    w = controller.GetOutputPort("critic_state").Eval(controller.GetMyContextFromRoot(ctx))[1:]
    print(f"optimal SMC, x(0) = {x0}, ζ = 0.01 sin 4πt, {args.duration:g} s:")
    print(f"  J1 = {J1:.6g}, J2 = {J2:.6g}, x(T) = {x_T:.3e}, weights w(T) = {np.round(w, 4).tolist()}")
    print(f"  analytic HJB optimum for ζ = 0 over [0, ∞): J*(x0) = {hjb_value_example1(x0):.6g}")

    if args.plot:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(7, 5))
        ax1, ax2 = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
        xl, ul = x_log.FindLog(ctx), u_log.FindLog(ctx)
        ax1.plot(xl.sample_times(), xl.data()[0])
        ax1.set_ylabel("state x")
        ax2.plot(ul.sample_times(), ul.data()[0])
        ax2.set_ylabel("control u")
        ax2.set_xlabel("time (s)")
        for ax in (ax1, ax2):
            ax.grid(True)
        fig.tight_layout()
        fig.savefig(args.plot)
        print(f"  plot saved to {args.plot}")


if __name__ == "__main__":
    main()
