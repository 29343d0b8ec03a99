"""NFTSMC tracking on the simulated Barrett WAM, composed by hand (thesis 5.5-5.6).

Joint 1 follows θ1 = sin(t) about the thesis's start [0, -π/2, 0, π]; the other joints are held.
The law (5.5.3) computes the commanded acceleration in Python; Drake's InverseDynamics turns it
into torque with a private MultibodyPlant (the nominal model); the torque goes through the URDF's
limits into the simulated arm.

    PYTHONPATH=. python examples/wam_nftsmc_tracking.py --duration 5 [--plot tracking.png]
"""

import argparse

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, Saturation

from drake_smc.metrics import rmse, settling_time
from drake_smc.wam.parameters import get_parameters
from drake_smc.wam.plant import add_wam_plant
from drake_smc.wam_control.controllers import NonsingularFastTerminalSmc
from drake_smc.wam_control.nominal import PlantNominalModel
from drake_smc.wam_control.references import make_sinusoid_reference


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=5.0, help="simulated time, s")
    parser.add_argument("--plot", default=None, help="save a figure to this PNG path")
    args = parser.parse_args()

    q0 = np.array([0.0, -np.pi / 2, 0.0, np.pi])
    params = get_parameters("thesis")
    builder = DiagramBuilder()
    plant, _ = add_wam_plant(builder, params)  # continuous MultibodyPlant from the URDF
    nominal = PlantNominalModel(params)  # the controller's own model of the arm
    controller = builder.AddNamedSystem(
        "controller",
        NonsingularFastTerminalSmc(a=5.0, b=0.2, k=10.0, p=5, q=3, eps=0.01, nominal=nominal),
    )
    reference = builder.AddNamedSystem("reference", make_sinusoid_reference(q0, [1.0, 0.0, 0.0, 0.0], 1.0))
    inverse_dynamics = builder.AddNamedSystem("inverse_dynamics", InverseDynamics(nominal.plant))
    limits = np.asarray(params.torque_limits)
    torque_limits = builder.AddNamedSystem("torque_limits", Saturation(-limits, limits))

    state = plant.get_state_output_port()
    builder.Connect(state, controller.GetInputPort("estimated_state"))
    builder.Connect(reference.GetOutputPort("desired_state"), controller.GetInputPort("desired_state"))
    builder.Connect(state, inverse_dynamics.get_input_port_estimated_state())
    builder.Connect(
        controller.GetOutputPort("desired_acceleration"), inverse_dynamics.get_input_port_desired_acceleration()
    )
    builder.Connect(inverse_dynamics.get_output_port_generalized_force(), torque_limits.get_input_port())
    builder.Connect(torque_limits.get_output_port(), plant.get_actuation_input_port())
    state_log = LogVectorOutput(state, builder, 1e-3)
    reference_log = LogVectorOutput(reference.GetOutputPort("desired_state"), builder, 1e-3)
    torque_log = LogVectorOutput(torque_limits.get_output_port(), builder, 1e-3)
    diagram = builder.Build()

    simulator = Simulator(diagram)
    integrator = simulator.get_mutable_integrator()
    integrator.set_fixed_step_mode(True)  # see docs/thesis_notes.md (WAM tracking) for why fixed steps
    integrator.set_maximum_step_size(1e-3)
    context = simulator.get_mutable_context()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), q0)
    simulator.AdvanceTo(args.duration)

    t = state_log.FindLog(context).sample_times()
    q = state_log.FindLog(context).data()[:4]
    q_d = reference_log.FindLog(context).data()[:4]
    tau = torque_log.FindLog(context).data()
    e = q - q_d
    print(f"simulated {t[-1]:.3f} s")
    print(
        f"joint 1 RMSE {rmse(t, e)[0] * 1e3:.3f} mrad, settles into 1 mrad at "
        f"{settling_time(t, e, 1e-3)[0]:.3f} s, max |τ1| {np.max(np.abs(tau[0])):.3f} N·m"
    )
    if args.plot:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(6, 5))
        ax1, ax2 = fig.subplots(2, 1, sharex=True)
        ax1.plot(t, q_d[0], "k--", label="reference")
        ax1.plot(t, q[0], label="joint 1")
        ax1.set_ylabel("θ1 (rad)")
        ax1.legend()
        ax2.plot(t, e[0] * 1e3)
        ax2.set_ylabel("error (mrad)")
        ax2.set_xlabel("time (s)")
        fig.savefig(args.plot, dpi=100)
        print(f"figure written to {args.plot}")


if __name__ == "__main__":
    main()
