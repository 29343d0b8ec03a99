"""The WAM's inverse dynamics along a sinusoidal joint trajectory: Drake vs the thesis model.

The diagram, composed by hand:

    reference (TrajectorySource: q_d, q̇_d, q̈_d) ──► demux ──q̈_d──► inverse_dynamics ──τ──► plant
                                                          plant state ──┘            └──► logger

``inverse_dynamics`` is Drake's ``InverseDynamics`` on a private copy of the WAM plant; fed the
plant's own state and q̈_d it applies the exact feed-forward torque, so the arm follows the
reference (up to integration error). Afterwards the thesis's Newton-Euler model (Algorithm 1)
recomputes τ at the logged states and the script prints the largest difference.

    python examples/wam_inverse_dynamics.py --duration 2.0 [--plot out.png]
"""

import argparse

import numpy as np
from pydrake.systems.analysis import SimulatorConfig
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    Demultiplexer,
    LogVectorOutput,
    SharedPointerSystem,
    TrajectorySource,
)
from pydrake.trajectories import PiecewisePolynomial

from drake_smc.simulation import simulate
from drake_smc.wam.newton_euler import NewtonEulerWam
from drake_smc.wam.plant import add_wam_plant, make_wam_plant

Q0 = np.array([0.0, -np.pi / 2, 0.0, np.pi / 2])  # rad (thesis joint-4 test start, 4.4.3)
AMPLITUDE = np.array([1.0, 1.0, 0.5, 1.0])  # rad (A_i of 4.4.3)
OMEGA = 1.0  # rad/s


def reference(duration: float) -> PiecewisePolynomial:
    """q_d(t) = Q0 + A sin(ω t) as a cubic spline (fine breaks, exact derivatives at the ends)."""
    t = np.linspace(0.0, duration, max(int(duration / 0.01), 2) + 1)
    q = Q0[:, None] + AMPLITUDE[:, None] * np.sin(OMEGA * t)[None, :]
    qd0, qd1 = AMPLITUDE * OMEGA, AMPLITUDE * OMEGA * np.cos(OMEGA * t[-1])
    return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(t, q, qd0, qd1)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=2.0, help="simulated time, s")
    ap.add_argument("--plot", default=None, help="save a torque plot to this PNG")
    args = ap.parse_args()

    builder = DiagramBuilder()
    plant, _ = add_wam_plant(builder, "thesis")
    traj = reference(args.duration)
    source = builder.AddNamedSystem("reference", TrajectorySource(traj, output_derivative_order=2))
    demux = builder.AddNamedSystem("demux", Demultiplexer([4, 4, 4]))
    # The controller's private model; the diagram keeps it alive (InverseDynamics only refers to it).
    model = make_wam_plant("thesis")
    builder.AddNamedSystem("controller_model", SharedPointerSystem(model))
    inv = builder.AddNamedSystem("inverse_dynamics", InverseDynamics(model))
    builder.Connect(source.get_output_port(), demux.get_input_port())
    builder.Connect(plant.get_state_output_port(), inv.get_input_port_estimated_state())
    builder.Connect(demux.get_output_port(2), inv.get_input_port_desired_acceleration())
    builder.Connect(inv.get_output_port_generalized_force(), plant.get_actuation_input_port())
    tau_log = LogVectorOutput(inv.get_output_port_generalized_force(), builder, 0.01)
    x_log = LogVectorOutput(plant.get_state_output_port(), builder, 0.01)
    diagram = builder.Build()

    context = diagram.CreateDefaultContext()
    plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), np.concatenate([Q0, AMPLITUDE * OMEGA]))
    config = SimulatorConfig(integration_scheme="runge_kutta3", accuracy=1e-8, max_step_size=0.01)
    outcome = simulate(diagram, args.duration, config, context=context)

    t = tau_log.FindLog(outcome.context).sample_times()
    tau = tau_log.FindLog(outcome.context).data()
    x = x_log.FindLog(outcome.context).data()
    ne = NewtonEulerWam("thesis")
    qdd_d = np.column_stack([traj.EvalDerivative(ti, 2).ravel() for ti in t])
    tau_ne = np.column_stack([ne.inverse_dynamics(x[:4, k], x[4:, k], qdd_d[:, k]) for k in range(t.size)])
    q_err = x[:4] - np.column_stack([traj.value(ti).ravel() for ti in t])

    print(f"simulated {outcome.simulated_time:.3f} s in {outcome.wall_time:.2f} s wall")
    print(f"max |τ_Drake − τ_thesis| = {np.abs(tau - tau_ne).max():.3e} N·m over {t.size} samples")
    print(f"max |τ| = {np.abs(tau).max(axis=1).round(3).tolist()} N·m (joints 1-4)")
    print(f"max tracking error (feed-forward only) = {np.abs(q_err).max() * 1e3:.3e} mrad")

    if args.plot:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(7, 4))
        ax = fig.add_subplot(1, 1, 1)
        for i in range(4):
            ax.plot(t, tau[i], label=f"joint {i + 1} Drake")
            ax.plot(t, tau_ne[i], "k:", linewidth=1)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("joint torque (N·m)")
        ax.set_title("Inverse dynamics along the reference (dotted: thesis model)")
        ax.legend(fontsize="small")
        fig.tight_layout()
        fig.savefig(args.plot)
        print(f"saved {args.plot}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
