"""The experiment families a scenario's ``experiment:`` key may name, by YAML tag (= class name)."""

from __future__ import annotations

import importlib

# (module, class) pairs. Each class follows the contract of drake_smc.experiments.base.
FAMILIES: list[tuple[str, str]] = [
    ("drake_smc.experiments.dynamics_comparison", "DynamicsComparison"),
    ("drake_smc.experiments.wam_tracking", "WamTracking"),
    ("drake_smc.experiments.terminal_sliding", "SettlingTimeStudy"),
    ("drake_smc.experiments.terminal_sliding", "SecondOrderNftsmcStudy"),
    ("drake_smc.experiments.terminal_sliding", "TsmSingularityStudy"),
    ("drake_smc.experiments.terminal_sliding", "FirstOrderSmcExample"),
    ("drake_smc.experiments.micro_robot", "MicroRobotTracking"),
    ("drake_smc.experiments.micro_robot", "MicroRobotSteadyGradient"),
    ("drake_smc.experiments.optimal_smc", "OptimalSmcExample"),
    ("drake_smc.experiments.optimal_smc", "OptimalSmcTracking"),
]


def experiment_classes() -> list[type]:
    """Import and return every registered family, in registry order."""
    out = []
    for module_name, class_name in FAMILIES:
        module = importlib.import_module(module_name)
        out.append(getattr(module, class_name))
    return out
