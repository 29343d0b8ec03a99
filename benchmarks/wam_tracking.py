"""Benchmark: 20 s individual-joint NFTSMC run on the WAM (joint 1, ω = 1 rad/s, thesis gains).

Prints, for the Drake diagram in both control modes (continuous-time law, 500 Hz sampled law),
wall time and realtime factor, and the same closed loop run in this process by two peers at
matched accuracy (whole-run RMSE of joint 1 within 1 % of the Drake run's):

* ``numpy + scipy``: the thesis's Newton-Euler model (plant and nominal) and the same numpy law,
  integrated by ``scipy.integrate.solve_ivp`` (continuous; the loosest rtol that matches), and by
  Drake's own scheme written in Python (fixed-step RK2, 1 ms continuous / 2 ms with τ held);
* ``pinocchio + scipy``: Pinocchio's ABA (plant) and RNEA (computed torque) from the same URDF,
  the same law, the same integrators (Pinocchio is a benchmark-only extra).

Also: Drake with the thesis's Newton-Euler nominal in Python instead of Drake's InverseDynamics,
and the per-call cost of the pieces. Timings are noisy: the machine is shared with other jobs.

    PYTHONPATH=. python benchmarks/wam_tracking.py [--duration 20] [--skip-slow]
"""

import argparse
import math
import time

import numpy as np
from pydrake.systems.analysis import SimulatorConfig
from scipy.integrate import solve_ivp

from drake_smc.metrics import rmse
from drake_smc.simulation import simulate
from drake_smc.wam.newton_euler import NewtonEulerWam
from drake_smc.wam.urdf import wam_urdf_path
from drake_smc.wam_control import laws
from drake_smc.wam_control.config import Nftsmc
from drake_smc.wam_control.diagram import (
    WamTrackingDiagramConfig,
    make_wam_tracking_diagram,
    read_logs,
    set_initial_state,
)
from drake_smc.wam_control.nominal import NominalModelConfig
from drake_smc.wam_control.references import sinusoid_reference

Q0 = np.array([0.0, -np.pi / 2, 0.0, np.pi])  # the thesis's joint-1 test
AMPS = np.array([1.0, 0.0, 0.0, 0.0])
OMEGA = np.ones(4)
GAINS = dict(a=np.full(4, 5.0), b=np.full(4, 0.2), k=np.full(4, 10.0), p=5, q=3)
EPS = 0.01
LOG_DT = 1e-3
CONTINUOUS = SimulatorConfig(integration_scheme="runge_kutta2", max_step_size=1e-3, use_error_control=False)
SAMPLED = SimulatorConfig(integration_scheme="runge_kutta2", max_step_size=2e-3, use_error_control=False)
# Loose error control: matches the whole-run RMSE to < 0.1 % but not the steady-state error (see notes).
CONTINUOUS_EC = SimulatorConfig(integration_scheme="runge_kutta3", max_step_size=2e-2, accuracy=1e-2)


def drake_run(
    duration: float, control_period: float, config: SimulatorConfig, nominal: str = "plant", log_dt: float = LOG_DT
):
    cfg = WamTrackingDiagramConfig(
        controller=Nftsmc(),
        offsets=Q0,
        amplitudes=AMPS,
        omega=OMEGA,
        nominal=NominalModelConfig(kind=nominal),
        control_period=control_period,
        logging_period=log_dt if control_period == 0 else control_period,
        log_diagnostics=False,
    )
    diagram, handles = make_wam_tracking_diagram(cfg)
    context = diagram.CreateDefaultContext()
    set_initial_state(diagram, handles, context, Q0)
    out = simulate(diagram, duration, config, context=context, check_every_step=False)
    logs = read_logs(handles, out.context)
    e = logs["state"][0] - logs["reference"][0]
    it = out.simulator.get_integrator()
    return out.wall_time, float(rmse(logs["t"], e)[0]), it.get_num_derivative_evaluations()


_JOINT_GAINS = [(5.0, 1.0 / 0.2, 10.0, 5, 3, EPS, False)] * 4  # α, β = 1/B, K, p, q, ε, sgn?


def _law(x: np.ndarray, t: float) -> np.ndarray:
    """The same law as the Drake controller's hot path (per-joint floats, laws.nftsmc_joint), with
    the same reference (joint 1 moves: θ = θ0 + sin t) inlined."""
    s, c = math.sin(t), math.cos(t)
    xl = x.tolist()
    qd = [Q0[0] + s, Q0[1], Q0[2], Q0[3]]
    qd_dot = [c, 0.0, 0.0, 0.0]
    qdd = [-s, 0.0, 0.0, 0.0]
    return np.array(
        [laws.nftsmc_joint(xl[i] - qd[i], xl[4 + i] - qd_dot[i], qdd[i], *_JOINT_GAINS[i])[0] for i in range(4)]
    )


class NumpyPeer:
    """Newton-Euler (thesis model) plant and nominal, all in Python."""

    name = "numpy + scipy (Newton-Euler)"

    def __init__(self) -> None:
        self.model = NewtonEulerWam("thesis")

    def torque(self, x, v):
        return self.model.inverse_dynamics(x[:4], x[4:], v)

    def accel(self, x, tau):
        return self.model.forward_dynamics(x[:4], x[4:], tau)


class PinocchioPeer:
    name = "pinocchio + scipy"

    def __init__(self) -> None:
        import pinocchio as pin

        self.pin = pin
        self.model = pin.buildModelFromUrdf(str(wam_urdf_path("thesis")))
        self.data = self.model.createData()

    def torque(self, x, v):
        return self.pin.rnea(self.model, self.data, x[:4], x[4:], v)

    def accel(self, x, tau):
        return self.pin.aba(self.model, self.data, x[:4], x[4:], tau)


def peer_continuous(peer, duration: float, rtol: float):
    limits = np.array([25.0, 20.0, 15.0, 15.0])

    def f(t, x):
        tau = np.clip(peer.torque(x, _law(x, t)), -limits, limits)
        return np.concatenate([x[4:], peer.accel(x, tau)])

    t_eval = np.arange(0.0, duration + 0.5 * LOG_DT, LOG_DT)
    start = time.perf_counter()
    sol = solve_ivp(
        f,
        (0.0, duration),
        np.concatenate([Q0, np.zeros(4)]),
        method="RK45",
        rtol=rtol,
        atol=rtol * 1e-2,
        t_eval=t_eval,
        max_step=1e-2,
    )
    wall = time.perf_counter() - start
    e = sol.y[0] - sinusoid_reference(sol.t, Q0, AMPS, OMEGA)[0]
    return wall, float(rmse(sol.t, e)[0]), sol.nfev


def peer_fixed_step(peer, duration: float, step: float, sampled: bool):
    """Drake's scheme in plain Python: one RK2 (Heun) step per ``step``. ``sampled``: τ computed once
    per step and held (the 500 Hz mode); otherwise the law is re-evaluated at both stages (the
    continuous-time mode)."""
    limits = np.array([25.0, 20.0, 15.0, 15.0])
    n = round(duration / step)
    x = np.concatenate([Q0, np.zeros(4)])
    ts = np.arange(n + 1) * step
    e = np.empty(n + 1)

    def tau_at(x, t):
        return np.clip(peer.torque(x, _law(x, t)), -limits, limits)

    start = time.perf_counter()
    for i in range(n):
        t = ts[i]
        e[i] = x[0] - (Q0[0] + np.sin(t))  # the reference of joint 1
        tau = tau_at(x, t)
        k1 = np.concatenate([x[4:], peer.accel(x, tau)])
        xp = x + step * k1
        tau2 = tau if sampled else tau_at(xp, t + step)
        k2 = np.concatenate([xp[4:], peer.accel(xp, tau2)])
        x = x + 0.5 * step * (k1 + k2)
    e[n] = x[0] - (Q0[0] + np.sin(ts[n]))
    wall = time.perf_counter() - start
    return wall, float(rmse(ts, e)[0]), 2 * n


def _row(name: str, duration: float, wall: float, r: float, ref: float, nfev: int, drake_wall: float) -> str:
    return (
        f"  {name:<44s} wall {wall:7.2f} s  realtime x{duration / wall:7.1f}  RMSE {r * 1e3:8.4f} mrad "
        f"({100 * (r - ref) / ref:+6.2f} %)  f-evals {nfev:7d}  ({wall / drake_wall:5.1f}x Drake's wall)"
    )


def per_call_costs() -> None:
    import timeit

    x = np.concatenate([Q0 + 0.01, np.full(4, 0.1)])
    ne, pp = NumpyPeer(), PinocchioPeer()
    n = 2000
    print("per-call cost (µs):")
    for label, fn in [
        ("NFTSMC law (numpy, incl. reference)", lambda: _law(x, 0.3)),
        ("Newton-Euler inverse dynamics (Python)", lambda: ne.torque(x, x[4:])),
        ("Newton-Euler forward dynamics (Python)", lambda: ne.accel(x, x[4:])),
        ("pinocchio rnea", lambda: pp.torque(x, x[4:])),
        ("pinocchio aba", lambda: pp.accel(x, x[4:])),
    ]:
        print(f"  {label:<44s} {timeit.timeit(fn, number=n) / n * 1e6:8.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="simulated time, s")
    parser.add_argument("--skip-slow", action="store_true", help="skip the slow Newton-Euler peers")
    args = parser.parse_args()
    T = args.duration
    print(f"WAM NFTSMC, joint 1, ω = 1 rad/s, {T:g} s simulated (shared machine: timings are noisy)\n")

    modes = (("continuous (RK2, 1 ms fixed)", 0.0, CONTINUOUS), ("500 Hz + ZOH (RK2, 2 ms)", 2e-3, SAMPLED))
    for mode, period, config in modes:
        wall, ref, nfev = drake_run(T, period, config)
        print(f"{mode}:")
        print(_row("Drake (InverseDynamics, law in Python)", T, wall, ref, ref, nfev, wall))
        w2, r2, n2 = drake_run(T, period, config, nominal="thesis")
        print(_row("Drake (Newton-Euler nominal in Python)", T, w2, r2, ref, n2, wall))
        if period == 0.0:
            w3, r3, n3 = drake_run(T, period, CONTINUOUS_EC, log_dt=1e-2)
            print(_row("Drake (RK3, error control 1e-2, 10 ms log)", T, w3, r3, ref, n3, wall))
        peers = [PinocchioPeer()] + ([] if args.skip_slow else [NumpyPeer()])
        for peer in peers:
            if period == 0.0:
                # solve_ivp at the loosest tolerance that matches Drake's RMSE to 1 %.
                for rtol in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6):
                    pw, pr, pn = peer_continuous(peer, T, rtol)
                    if abs(pr - ref) <= 0.01 * ref:
                        break
                print(_row(f"{peer.name} (solve_ivp RK45, rtol {rtol:g})", T, pw, pr, ref, pn, wall))
                pw, pr, pn = peer_fixed_step(peer, T, 1e-3, sampled=False)
                print(_row(f"{peer.name} (Drake's scheme: RK2, 1 ms)", T, pw, pr, ref, pn, wall))
            else:
                pw, pr, pn = peer_fixed_step(peer, T, period, sampled=True)
                print(_row(f"{peer.name} (RK2, 2 ms, τ held)", T, pw, pr, ref, pn, wall))
        print()
    per_call_costs()


if __name__ == "__main__":
    main()
