"""Experiment family ``DynamicsComparison``: the WAM's MultibodyPlant (from the generated URDF)
against the thesis's Newton-Euler model, Algorithm 1 (thesis §4.2-4.3, eq. 4.4.1).

No simulation: the run evaluates τ, M, C, G of both models at ``samples`` random states (see
:mod:`drake_smc.wam.compare` for the sampling and the error definitions) and reports the maximum
absolute and relative errors and the per-call times. ``settings.quick`` caps the samples at 10.
The diagram returned is the WAM plant with its SceneGraph, for the picture.
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from drake_smc.experiments.base import ExperimentResult, RunSettings
from drake_smc.validation import require_choice
from drake_smc.wam.compare import QUANTITIES, REL_TOLERANCE, compare_dynamics
from drake_smc.wam.parameters import PARAMETER_SET_NAMES
from drake_smc.wam.plant import add_wam_plant

QUICK_SAMPLES = 10


@dc.dataclass
class DynamicsComparison:
    """MultibodyPlant vs thesis model at random states."""

    params: str = "thesis"  # WAM parameter set: "thesis" | "barrett_wam4"
    samples: int = 100  # random states
    seed: int = 0  # sampling seed (independent of the scenario's random_seed)

    def validate(self) -> None:
        require_choice("params", self.params, PARAMETER_SET_NAMES)
        if int(self.samples) != self.samples or self.samples < 1:
            raise ValueError(f"samples must be an integer >= 1, got {self.samples}")
        if int(self.seed) != self.seed or self.seed < 0:
            raise ValueError(f"seed must be an integer >= 0, got {self.seed}")

    def run(self, settings: RunSettings) -> ExperimentResult:
        self.validate()
        samples = min(self.samples, QUICK_SAMPLES) if settings.quick else self.samples
        report = compare_dynamics(self.params, samples=samples, seed=self.seed)

        builder = DiagramBuilder()
        add_wam_plant(builder, self.params)
        diagram = builder.Build()
        diagram.set_name(f"wam_{self.params}")

        metrics: dict = {"params": self.params, "samples": samples, **report.metrics(), "rel_tolerance": REL_TOLERANCE}

        logs = {f"rel_error_{k}": report.rel_errors[k] for k in QUANTITIES}
        return ExperimentResult(
            metrics=metrics,
            tables=[report.to_table()],
            logs=logs,
            figures={"relative_errors": _error_figure(report)},
            diagram=diagram,
        )


def _error_figure(report):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 3.6))
    ax = fig.add_subplot(1, 1, 1)
    tiny = np.finfo(float).tiny
    for k in QUANTITIES:
        err = np.maximum(report.rel_errors[k], tiny)
        ax.semilogy(np.arange(1, err.size + 1), err, ".", label=k)
    ax.axhline(report.tolerance, color="k", linestyle="--", label="tolerance")
    ax.set_xlabel("sample (-)")
    ax.set_ylabel("relative error (-)")
    ax.set_title(f"MultibodyPlant vs Newton-Euler, '{report.params_name}'")
    ax.legend(loc="best", fontsize="small")
    fig.tight_layout()
    return fig
