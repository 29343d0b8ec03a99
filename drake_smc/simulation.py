"""Running a composed diagram with Drake's Simulator: configuration, divergence stop, timing."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import Context, Diagram, EventStatus


class SimulationDiverged(RuntimeError):
    """The state became non-finite or left the admissible bound. Carries the time and state."""

    def __init__(self, message: str, time: float, state: np.ndarray):
        super().__init__(message)
        self.time = time
        self.state = state


@dataclass
class SimulationOutcome:
    simulator: Simulator
    context: Context
    wall_time: float  # s
    simulated_time: float  # s

    @property
    def realtime_factor(self) -> float:
        return self.simulated_time / self.wall_time if self.wall_time > 0 else float("inf")


def simulate(
    diagram: Diagram,
    duration: float,
    config: SimulatorConfig | None = None,
    *,
    context: Context | None = None,
    state_bound: float = 1e6,
    check_every_step: bool = True,
) -> SimulationOutcome:
    """Advance ``diagram`` from ``context`` (default: its default context) to ``duration`` seconds.

    A monitor stops the run as soon as any continuous or discrete state is non-finite or exceeds
    ``state_bound`` in magnitude, and raises :class:`SimulationDiverged` naming the time and the state,
    instead of a silent NaN or a hung integrator. Integrator failures (step size below the minimum)
    are re-raised as :class:`SimulationDiverged` too.
    """
    if not (np.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be finite and > 0 s, got {duration}")
    simulator = Simulator(diagram, context) if context is not None else Simulator(diagram)
    ApplySimulatorConfig(config or SimulatorConfig(), simulator)
    root = simulator.get_mutable_context()
    diverged: dict[str, object] = {}

    def _state_vector(ctx: Context) -> np.ndarray:
        parts = [ctx.get_continuous_state_vector().CopyToVector()]
        for i in range(ctx.num_discrete_state_groups()):
            parts.append(ctx.get_discrete_state(i).get_value())
        return np.concatenate(parts) if parts else np.zeros(0)

    def _monitor(ctx: Context):
        x = _state_vector(ctx)
        if x.size and not (np.all(np.isfinite(x)) and np.max(np.abs(x)) <= state_bound):
            diverged["t"] = ctx.get_time()
            diverged["x"] = x
            return EventStatus.ReachedTermination(diagram, "state diverged")
        return EventStatus.Succeeded()

    if check_every_step:
        simulator.set_monitor(_monitor)
    start = time.perf_counter()
    try:
        simulator.AdvanceTo(duration)
    except RuntimeError as err:
        t = root.get_time()
        x = _state_vector(root)
        raise SimulationDiverged(
            f"simulation failed at t = {t:.6g} s with state {np.array2string(x, precision=4)}: {err}", t, x
        ) from err
    wall = time.perf_counter() - start
    if diverged:
        t, x = diverged["t"], diverged["x"]
        raise SimulationDiverged(
            f"simulation diverged at t = {t:.6g} s: state {np.array2string(x, precision=4)} "
            f"is non-finite or beyond ±{state_bound:g}",
            t,
            x,
        )
    return SimulationOutcome(simulator, root, wall, root.get_time() - 0.0)
