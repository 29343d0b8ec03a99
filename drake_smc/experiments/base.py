"""The contract between scenario files, the runner and the experiment families.

An experiment family is a dataclass (its YAML tag is the class name, e.g. ``!WamTracking {...}``)
with two methods:

``validate(self) -> None``
    raise ``ValueError`` naming the key and the allowed values for anything out of range;
``run(self, settings: RunSettings) -> ExperimentResult``
    build the diagram(s), simulate them with ``drake_smc.simulation.simulate`` and return the
    metrics, tables, logs and figures. It writes no files itself: the runner does, atomically.

Families are listed in :mod:`drake_smc.experiments.registry`.
"""

from __future__ import annotations

import dataclasses as dc
from typing import Any

import numpy as np
from pydrake.systems.analysis import SimulatorConfig


@dc.dataclass
class RunSettings:
    """What every experiment gets from the scenario besides its own config."""

    duration: float  # simulated time, s
    simulator: SimulatorConfig
    logging_period: float  # s; 0 logs every integrator step
    random_seed: int = 0
    # A short run (pytest smoke tests, `drake-smc run --duration`): experiments may shrink sweeps.
    quick: bool = False


@dc.dataclass
class Table:
    """A table for the run output and the report. Column headers name their units, e.g.
    ``"RMSE joint 1 (mrad)"``. Where the thesis has the number, put ours and the thesis's side by
    side in adjacent columns named ``"... ours"`` and ``"... thesis"``."""

    name: str  # e.g. "Table 5.1"
    title: str
    columns: list[str]
    rows: list[list[Any]]
    notes: str = ""

    def to_markdown(self, float_format: str = "{:.4g}") -> str:
        def fmt(v: Any) -> str:
            if v is None or (isinstance(v, float | np.floating) and np.isnan(v)):
                return "—"
            if isinstance(v, float | np.floating):
                return float_format.format(v)
            return str(v).replace("|", "\\|").replace("\n", " ")

        lines = [f"**{self.name}**: {self.title}", ""]
        lines.append("| " + " | ".join(fmt(c) for c in self.columns) + " |")
        lines.append("|" + "---|" * len(self.columns))
        for row in self.rows:
            lines.append("| " + " | ".join(fmt(v) for v in row) + " |")
        if self.notes:
            lines += ["", self.notes]
        return "\n".join(lines)

    def with_differences(self) -> Table:
        """This table with a ``"... diff (%)"`` column after every adjacent ``"... ours"`` /
        ``"... thesis"`` pair: 100 (ours - thesis) / |thesis| where both are numbers."""
        pairs = [
            i
            for i in range(len(self.columns) - 1)
            if str(self.columns[i]).endswith(" ours") and str(self.columns[i + 1]).endswith(" thesis")
        ]
        if not pairs:
            return self
        columns: list[str] = []
        for i, c in enumerate(self.columns):
            columns.append(c)
            if i - 1 in pairs:
                columns.append(str(self.columns[i - 1])[: -len(" ours")] + " diff (%)")
        rows = []
        for row in self.rows:
            out: list[Any] = []
            for i, v in enumerate(row):
                out.append(v)
                if i - 1 in pairs:
                    out.append(percent_difference(row[i - 1], v))
            rows.append(out)
        return Table(self.name, self.title, columns, rows, self.notes)

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "title": self.title,
            "columns": list(self.columns),
            "rows": [[_jsonable(v) for v in row] for row in self.rows],
            "notes": self.notes,
        }


@dc.dataclass
class ExperimentResult:
    # JSON-serialisable scalars/lists, SI units with the unit in the key where it is not SI
    # (e.g. "rmse_mrad", "mean_gradient_mT_per_m"). A thesis value for the same metric goes
    # under "thesis_<key>".
    metrics: dict[str, Any] = dc.field(default_factory=dict)
    tables: list[Table] = dc.field(default_factory=list)
    # Named arrays saved to logs.npz (e.g. "t", "state", "reference", "actuation").
    logs: dict[str, np.ndarray] = dc.field(default_factory=dict)
    # Named matplotlib figures saved as <name>.png (axes labelled with units).
    figures: dict[str, Any] = dc.field(default_factory=dict)
    # The composed diagram (one representative, for `drake-smc show` and the report).
    diagram: Any = None


def percent_difference(ours: Any, thesis: Any) -> float:
    """100 (ours - thesis) / |thesis|; NaN unless both are finite numbers and thesis != 0."""
    try:
        ours, thesis = float(ours), float(thesis)
    except (TypeError, ValueError):
        return float("nan")
    if not (np.isfinite(ours) and np.isfinite(thesis)) or thesis == 0:
        return float("nan")
    return 100.0 * (ours - thesis) / abs(thesis)


def _jsonable(v: Any) -> Any:
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float) and not np.isfinite(v):
        return None if np.isnan(v) else ("inf" if v > 0 else "-inf")
    if isinstance(v, np.ndarray):
        return [_jsonable(x) for x in v.tolist()]
    if isinstance(v, list | tuple):
        return [_jsonable(x) for x in v]
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in v.items()}
    return v


def jsonable(v: Any) -> Any:
    """Convert numpy scalars/arrays and non-finite floats for ``json.dump``."""
    return _jsonable(v)
