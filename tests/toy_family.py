"""A tiny experiment family used only by the runner's tests (registered via DRAKE_SMC_EXTRA_FAMILIES)."""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from matplotlib.figure import Figure
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LinearSystem, LogVectorOutput

from drake_smc.experiments.base import ExperimentResult, RunSettings, Table
from drake_smc.simulation import simulate


@dc.dataclass
class ToyOscillator:
    """x'' + 2 zeta omega x' + omega^2 x = 0 from x(0) = x0."""

    omega: float = 2.0  # rad/s
    zeta: float = 0.1
    x0: float = 1.0  # m
    fail: bool = False  # raise inside run(), to test that nothing half-written is left

    def validate(self) -> None:
        if not self.omega > 0:
            raise ValueError(f"omega must be > 0 rad/s, got {self.omega}")
        if not 0 <= self.zeta < 1:
            raise ValueError(f"zeta must be in [0, 1), got {self.zeta}")

    def run(self, settings: RunSettings) -> ExperimentResult:
        A = np.array([[0.0, 1.0], [-(self.omega**2), -2 * self.zeta * self.omega]])
        builder = DiagramBuilder()
        sys = builder.AddNamedSystem("oscillator", LinearSystem(A, np.zeros((2, 0)), np.eye(2), np.zeros((2, 0))))
        logger = LogVectorOutput(sys.get_output_port(), builder, settings.logging_period)
        logger.set_name("state_logger")
        diagram = builder.Build()
        context = diagram.CreateDefaultContext()
        sys.GetMyMutableContextFromRoot(context).SetContinuousState([self.x0, 0.0])
        outcome = simulate(diagram, settings.duration, settings.simulator, context=context)
        if self.fail:
            raise RuntimeError("toy failure requested")
        log = logger.FindLog(outcome.context)
        t, x = log.sample_times(), log.data()
        rng = np.random.default_rng(settings.random_seed)
        fig = Figure()
        ax = fig.add_subplot()
        ax.plot(t, x[0])
        ax.set_xlabel("time (s)")
        ax.set_ylabel("x (m)")
        return ExperimentResult(
            metrics={
                "final_x_m": float(x[0, -1]),
                "peak_x_m": float(np.max(np.abs(x[0]))),
                "thesis_peak_x_m": 1.0,
                "noise": float(rng.normal()),
            },
            tables=[Table("Toy", "oscillator", ["quantity", "value (m)"], [["final x", float(x[0, -1])]])],
            logs={"t": t, "state": x},
            figures={"position": fig},
            diagram=diagram,
        )


@dc.dataclass
class ToyConstant:
    """Does nothing but report its value (a second family, so that tags are exercised)."""

    value: float = 0.0

    def validate(self) -> None:
        pass

    def run(self, settings: RunSettings) -> ExperimentResult:
        return ExperimentResult(metrics={"value": self.value})
