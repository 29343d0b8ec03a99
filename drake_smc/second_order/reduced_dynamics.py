"""Reduced sliding dynamics (5.3.3) of the NFTSM surface (5.3.2), and the measured settling time.

On ``s = 0`` the NFTSM state obeys ``ẋ1 = -β^{q/p} sig^{q/p}(x1 + α sig^{p/q}(x1))``; ``α = 0``
gives the NTSM (5.2.7). Table 5.1's "actual" settling time is the time at which ``|x1|`` first
falls below a tolerance (1e-6 in the thesis). A Drake witness function on ``sign(x1(0)) x1 - tol``
localises that crossing inside an integration step and ends the run there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import SimulatorConfig
from pydrake.systems.framework import (
    BasicVector,
    Context,
    ContinuousState,
    Diagram,
    DiagramBuilder,
    EventStatus,
    LeafSystem,
    PublishEvent,
    WitnessFunctionDirection,
)
from pydrake.systems.primitives import LogVectorOutput

from drake_smc.settling import reduced_sliding_rate
from drake_smc.simulation import simulate
from drake_smc.sliding import check_terminal_exponents
from drake_smc.validation import require_positive


class ReducedSlidingDynamics(LeafSystem):
    """``ẋ1`` of (5.3.3) as a one-state system with output ``state`` and a settling witness.

    The run terminates (``EventStatus.ReachedTermination``) when ``|x1|`` reaches ``tolerance``;
    :attr:`settled_at` then holds ``(t, x1)`` of the localised crossing.
    """

    def __init__(self, alpha: float, beta: float, p: int, q: int, tolerance: float = 1e-6):
        super().__init__()
        check_terminal_exponents(p, q)
        require_positive("alpha", alpha, allow_zero=True)
        require_positive("beta", beta)
        require_positive("tolerance", tolerance)
        self.alpha, self.beta, self.p, self.q = float(alpha), float(beta), int(p), int(q)
        self.tolerance = float(tolerance)
        self.settled_at: tuple[float, float] | None = None
        # sign of x1(0), a numeric parameter so it lives in the context; set by set_initial_state
        self._direction_index = self.DeclareNumericParameter(BasicVector([1.0]))
        idx = self.DeclareContinuousState(1)
        self.DeclareStateOutputPort("state", idx)
        self._witness = self.MakeWitnessFunction(
            "|x1| reaches the settling tolerance",
            WitnessFunctionDirection.kPositiveThenNonPositive,
            self._witness_value,
            PublishEvent(self._on_settled),
        )
        self.set_name("reduced_sliding_dynamics")

    def set_initial_state(self, context: Context, x1_initial: float) -> None:
        if x1_initial == 0 or not math.isfinite(x1_initial):
            raise ValueError(f"x1_initial must be finite and non-zero, got {x1_initial}")
        context.get_mutable_numeric_parameter(self._direction_index).SetAtIndex(0, 1.0 if x1_initial > 0 else -1.0)
        self.settled_at = None
        context.SetContinuousState([float(x1_initial)])

    def _witness_value(self, context: Context) -> float:
        # Signed, not |x1| - tol: a step may jump over the whole band, |x1| would not change sign.
        direction = context.get_numeric_parameter(self._direction_index)[0]
        return direction * context.get_continuous_state_vector()[0] - self.tolerance

    def _on_settled(self, context: Context, event) -> EventStatus:
        self.settled_at = (context.get_time(), context.get_continuous_state_vector()[0])
        return EventStatus.ReachedTermination(self, "|x1| reached the settling tolerance")

    def DoGetWitnessFunctions(self, context: Context):
        return [self._witness]

    def DoCalcTimeDerivatives(self, context: Context, derivatives: ContinuousState) -> None:
        x1 = context.get_continuous_state_vector()[0]
        derivatives.get_mutable_vector().SetAtIndex(0, reduced_sliding_rate(x1, self.alpha, self.beta, self.p, self.q))


@dataclass
class ReducedDynamicsRun:
    settling_time: float  # s, localised crossing of |x1| = tolerance (nan if not reached)
    t: np.ndarray  # (N,) s
    x1: np.ndarray  # (N,)
    diagram: Diagram


def simulate_reduced_dynamics(
    x1_initial: float,
    alpha: float,
    beta: float,
    p: int,
    q: int,
    *,
    tolerance: float = 1e-6,
    config: SimulatorConfig | None = None,
    max_duration: float = 60.0,
    logging_period: float = 0.0,
) -> ReducedDynamicsRun:
    """Simulate (5.3.3) from ``x1_initial`` until ``|x1| = tolerance`` (or ``max_duration``).

    The witness is localised to the integrator's accuracy (``config.accuracy``, which
    :func:`~drake_smc.simulation.simulate` also gives the context, as witness isolation needs).
    ``alpha = 0`` is the NTSM.
    """
    config = config or SimulatorConfig(integration_scheme="runge_kutta3", accuracy=1e-8, max_step_size=0.01)
    builder = DiagramBuilder()
    system = builder.AddNamedSystem("reduced_dynamics", ReducedSlidingDynamics(alpha, beta, p, q, tolerance))
    logger = LogVectorOutput(system.GetOutputPort("state"), builder, logging_period)
    logger.set_name("x1_logger")
    diagram = builder.Build()
    diagram.set_name("nftsm_reduced_dynamics" if alpha > 0 else "ntsm_reduced_dynamics")
    context = diagram.CreateDefaultContext()
    system.set_initial_state(system.GetMyMutableContextFromRoot(context), x1_initial)
    simulate(diagram, max_duration, config, context=context)
    log = logger.FindLog(context)
    t_settle = system.settled_at[0] if system.settled_at is not None else math.nan
    return ReducedDynamicsRun(t_settle, log.sample_times().copy(), log.data()[0].copy(), diagram)


def measure_settling_time(
    x1_initial: float,
    alpha: float,
    beta: float,
    p: int,
    q: int,
    *,
    tolerance: float = 1e-6,
    config: SimulatorConfig | None = None,
    max_duration: float = 60.0,
) -> float:
    """Simulate (5.3.3) from ``x1_initial`` until ``|x1| = tolerance`` and return that time (s).

    Raises ``RuntimeError`` if the tolerance is not reached within ``max_duration``.
    """
    run = simulate_reduced_dynamics(
        x1_initial, alpha, beta, p, q, tolerance=tolerance, config=config, max_duration=max_duration
    )
    if math.isnan(run.settling_time):
        raise RuntimeError(f"|x1| did not reach {tolerance:g} within {max_duration} s from x1(0) = {x1_initial}")
    return run.settling_time
