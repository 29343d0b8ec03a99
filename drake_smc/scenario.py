"""Scenario files: the schema, strict loading, and sweeps.

A scenario file (``diagrams/*.yaml``) describes one composed diagram and how to run it::

    description: "Table 5.1: NFTSM settling time"
    chapter: 5
    duration: 2.0            # simulated time, s
    logging_period: 0.001    # s; 0 logs every integrator step
    random_seed: 0
    simulator: {integration_scheme: runge_kutta3, accuracy: 1.0e-6, max_step_size: 1.0e-3}
    experiment: !SettlingTimeStudy {x1_initial: [5.0, 7.5]}
    sweep:                   # optional: one run per point of the cartesian product of the axes
      axes:
        - {key: experiment.joint, values: [1, 2, 3, 4]}
      table: {name: "Table 4.3", title: "...", metrics: [rmse_mrad]}

The file is read untyped first (so that ``sweep`` can rewrite keys, tags included), each point is
checked key by key against the schema (unknown keys name the allowed ones), then loaded with
``pydrake.common.yaml.yaml_load_typed`` and validated (ranges). Every error is a
:class:`ScenarioError` whose one-line message names the file, the key and the allowed values.
"""

import copy
import dataclasses as dc
import itertools
import typing
from pathlib import Path
from typing import Any

import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load, yaml_load_typed
from pydrake.systems.analysis import GetIntegrationSchemes, SimulatorConfig

from drake_smc.experiments.base import RunSettings
from drake_smc.experiments.registry import experiment_classes


class ScenarioError(ValueError):
    """A scenario file is malformed: unknown key, wrong type or out-of-range value."""


_EXPERIMENTS = tuple(experiment_classes())
ExperimentConfig = typing.Union[_EXPERIMENTS]  # noqa: UP007 (built at run time from the registry)


def _default_experiment():
    return _EXPERIMENTS[0]()


@dc.dataclass
class Scenario:
    """One composed diagram and how to run it (all times in s)."""

    # One line, shown by `drake-smc list`.
    description: str = ""
    # Thesis chapter (1-7), used to group the report; 0 = none.
    chapter: int = 0
    # Simulated time, s.
    duration: float = 1.0
    # Logger period, s; 0 logs every integrator step.
    logging_period: float = 0.0
    # Seed for every random draw of the run (bit-for-bit repeatable).
    random_seed: int = 0
    # Drake's integrator settings.
    simulator: SimulatorConfig = dc.field(default_factory=SimulatorConfig)
    # The experiment family, chosen by its YAML tag (e.g. `!WamTracking {...}`).
    experiment: ExperimentConfig = dc.field(default_factory=_default_experiment)

    def validate(self) -> None:
        if not (isinstance(self.duration, int | float) and self.duration > 0):
            raise ValueError(f"duration must be > 0 s, got {self.duration}")
        if self.logging_period < 0:
            raise ValueError(f"logging_period must be >= 0 s, got {self.logging_period}")
        if not 0 <= self.chapter <= 7:
            raise ValueError(f"chapter must be a thesis chapter 1..7 (or 0), got {self.chapter}")
        schemes = GetIntegrationSchemes()
        if self.simulator.integration_scheme not in schemes:
            raise ValueError(
                f"simulator.integration_scheme: unknown value {self.simulator.integration_scheme!r}; "
                f"known values are {', '.join(schemes)}"
            )
        if not self.simulator.accuracy > 0:
            raise ValueError(f"simulator.accuracy must be > 0, got {self.simulator.accuracy}")
        if not self.simulator.max_step_size > 0:
            raise ValueError(f"simulator.max_step_size must be > 0 s, got {self.simulator.max_step_size}")
        try:
            self.experiment.validate()
        except ValueError as err:
            raise ValueError(f"experiment (!{type(self.experiment).__name__}): {err}") from err

    def run_settings(self, *, duration: float | None = None, quick: bool = False) -> RunSettings:
        return RunSettings(
            duration=min(self.duration, duration) if duration else self.duration,
            simulator=copy.deepcopy(self.simulator),
            logging_period=self.logging_period,
            random_seed=self.random_seed,
            quick=quick,
        )


@dc.dataclass
class SweepAxis:
    key: str  # dotted path into the scenario, e.g. "experiment.joint"
    values: list[Any]


@dc.dataclass
class SweepTable:
    name: str = ""
    title: str = ""
    metrics: list[str] = dc.field(default_factory=list)


@dc.dataclass
class Sweep:
    axes: list[SweepAxis]
    table: SweepTable


@dc.dataclass
class ScenarioPoint:
    """One run: a scenario with the sweep values of this point applied."""

    label: str  # "" for a scenario without sweep, else e.g. "joint=1,omega=0.6"
    overrides: dict[str, Any]
    scenario: Scenario


@dc.dataclass
class ScenarioFile:
    path: Path
    name: str
    sweep: Sweep | None
    points: list[ScenarioPoint]

    @property
    def description(self) -> str:
        return self.points[0].scenario.description

    @property
    def chapter(self) -> int:
        return self.points[0].scenario.chapter


# ---------------------------------------------------------------------------------------------
# Untyped YAML with tags kept (Drake's yaml_load stores a tag as the key "_tag").


class _Tagged:
    def __init__(self, tag: str, mapping: dict):
        self.tag, self.mapping = tag, mapping


class _Dumper(yaml.SafeDumper):
    pass


_Dumper.add_representer(_Tagged, lambda d, t: d.represent_mapping(t.tag, t.mapping))


def _to_dumpable(obj: Any) -> Any:
    if isinstance(obj, dict):
        body = {k: _to_dumpable(v) for k, v in obj.items() if k != "_tag"}
        return _Tagged(obj["_tag"], body) if "_tag" in obj else body
    if isinstance(obj, list):
        return [_to_dumpable(v) for v in obj]
    return obj


def dump_untyped(obj: Any) -> str:
    return yaml.dump(_to_dumpable(obj), Dumper=_Dumper, sort_keys=False, default_flow_style=False, allow_unicode=True)


def _label_value(v: Any) -> str:
    if isinstance(v, dict):
        tag = v.get("_tag", "").lstrip("!")
        inner = ",".join(f"{k}={_label_value(x)}" for k, x in v.items() if k != "_tag")
        return f"{tag}({inner})" if inner else tag
    if isinstance(v, list):
        return "[" + ",".join(_label_value(x) for x in v) + "]"
    return f"{v:g}" if isinstance(v, float) else str(v)


# ---------------------------------------------------------------------------------------------
# Strict key check against the schema, with the allowed keys in the message.


def _fields_of(schema: type) -> dict[str, Any] | None:
    if dc.is_dataclass(schema):
        hints = typing.get_type_hints(schema)
        return {f.name: hints.get(f.name, Any) for f in dc.fields(schema)}
    fields = getattr(schema, "__fields__", None)  # Drake's bound C++ structs (SimulatorConfig, ...)
    if fields is not None:
        return {f.name: f.type for f in fields}
    return None


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


_SCALARS = {
    float: _is_number,
    int: lambda v: isinstance(v, int) and not isinstance(v, bool),
    bool: lambda v: isinstance(v, bool),
    str: lambda v: isinstance(v, str | int | float),
}


def _join(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


def _check_keys(raw: Any, schema: Any, where: str) -> None:
    origin = typing.get_origin(schema)
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        members = [a for a in typing.get_args(schema) if a is not type(None)]
        classes = [m for m in members if _fields_of(m) is not None]
        if raw is None or not classes:
            if len(members) == 1:
                _check_keys(raw, members[0], where)
            return
        if isinstance(raw, dict):
            tag = raw.get("_tag")
            if tag is None:
                chosen = classes[0]
            else:
                names = {c.__name__: c for c in classes}
                chosen = names.get(tag.lstrip("!"))
                if chosen is None:
                    raise ScenarioError(
                        f"{where}: unknown tag {tag}; allowed tags are {', '.join('!' + n for n in names)}"
                    )
            _check_keys(raw, chosen, where)
        return
    if origin in (list, tuple) and isinstance(raw, list):
        args = typing.get_args(schema)
        for i, item in enumerate(raw):
            _check_keys(item, args[0] if args else Any, f"{where}[{i}]")
        return
    if schema in _SCALARS:
        if not _SCALARS[schema](raw):
            article = "an" if schema is int else "a"
            raise ScenarioError(f"{where}: expected {article} {schema.__name__} value, got {raw!r}")
        return
    fields = _fields_of(schema) if isinstance(schema, type) else None
    if fields is None:
        return
    if not isinstance(raw, dict):
        raise ScenarioError(f"{where or 'top level'}: expected a mapping of {schema.__name__} fields, got {raw!r}")
    for key, value in raw.items():
        if key == "_tag":
            continue
        if key not in fields:
            allowed = ", ".join(fields)
            raise ScenarioError(f"{_join(where, key)}: unknown key for {schema.__name__}; allowed keys are {allowed}")
        _check_keys(value, fields[key], _join(where, key))


# ---------------------------------------------------------------------------------------------


def _parse_sweep(raw: Any, where: str) -> Sweep:
    if not isinstance(raw, dict):
        raise ScenarioError(f"{where}: expected a mapping with keys axes, table")
    for key in raw:
        if key not in ("axes", "table"):
            raise ScenarioError(f"{where}.{key}: unknown key; allowed keys are axes, table")
    axes_raw = raw.get("axes")
    if not isinstance(axes_raw, list) or not axes_raw:
        raise ScenarioError(f"{where}.axes: expected a non-empty list of {{key: ..., values: [...]}}")
    axes = []
    for i, ax in enumerate(axes_raw):
        if not isinstance(ax, dict) or set(ax) - {"key", "values"} or "key" not in ax:
            raise ScenarioError(f"{where}.axes[{i}]: expected {{key: <dotted key>, values: [...]}}, got {ax!r}")
        values = ax.get("values")
        if not isinstance(values, list) or not values:
            raise ScenarioError(f"{where}.axes[{i}].values: expected a non-empty list")
        axes.append(SweepAxis(str(ax["key"]), values))
    table_raw = raw.get("table", {}) or {}
    if not isinstance(table_raw, dict) or set(table_raw) - {"name", "title", "metrics"}:
        raise ScenarioError(f"{where}.table: allowed keys are name, title, metrics")
    table = SweepTable(
        name=str(table_raw.get("name", "")),
        title=str(table_raw.get("title", "")),
        metrics=[str(m) for m in table_raw.get("metrics", [])],
    )
    return Sweep(axes, table)


def _set_dotted(raw: dict, key: str, value: Any, where: str) -> None:
    parts = key.split(".")
    node = raw
    for part in parts[:-1]:
        child = node.get(part)
        if child is None:
            child = node[part] = {}
        if not isinstance(child, dict):
            raise ScenarioError(f"{where}: sweep key {key!r}: {part!r} is not a mapping")
        node = child
    node[parts[-1]] = copy.deepcopy(value)


def _resolve_annotations(schema: Any, seen: set | None = None) -> None:
    """Replace string annotations (``from __future__ import annotations``) of every dataclass
    reachable from ``schema`` by the types they name, since Drake's YAML loader reads
    ``dataclasses.fields(...).type`` as it is."""
    seen = set() if seen is None else seen
    if id(schema) in seen:
        return
    seen.add(id(schema))
    if dc.is_dataclass(schema) and isinstance(schema, type):
        hints = typing.get_type_hints(schema)
        for f in dc.fields(schema):
            f.type = hints.get(f.name, f.type)
            _resolve_annotations(f.type, seen)
    for arg in typing.get_args(schema):
        _resolve_annotations(arg, seen)


_resolve_annotations(Scenario)


def _load_point(path: Path, raw: dict, label: str, overrides: dict[str, Any]) -> ScenarioPoint:
    where = f"{path}" + (f" [{label}]" if label else "")
    try:
        _check_keys(raw, Scenario, "")
    except ScenarioError as err:
        raise ScenarioError(f"{where}: {err}") from None
    try:
        scenario = yaml_load_typed(schema=Scenario, data=dump_untyped(raw))
    except (RuntimeError, ValueError, TypeError, AssertionError) as err:
        raise ScenarioError(f"{where}: {err}") from err
    try:
        scenario.validate()
    except ValueError as err:
        raise ScenarioError(f"{where}: {err}") from err
    return ScenarioPoint(label, overrides, scenario)


def load_scenario_file(path: str | Path) -> ScenarioFile:
    """Load, check and expand a scenario file into its run points."""
    path = Path(path)
    if not path.is_file():
        raise ScenarioError(f"{path}: no such scenario file")
    try:
        raw = yaml_load(filename=str(path))
    except Exception as err:  # the YAML parser's own error, with line and column
        raise ScenarioError(f"{path}: not valid YAML: {err}".replace("\n", " ")) from err
    if not isinstance(raw, dict):
        raise ScenarioError(f"{path}: expected a mapping of scenario keys at the top level")
    sweep = None
    if "sweep" in raw:
        sweep = _parse_sweep(raw.pop("sweep"), f"{path}: sweep")
    points = []
    if sweep is None:
        points.append(_load_point(path, raw, "", {}))
    else:
        for combo in itertools.product(*(ax.values for ax in sweep.axes)):
            point_raw = copy.deepcopy(raw)
            overrides = {}
            for ax, value in zip(sweep.axes, combo):
                _set_dotted(point_raw, ax.key, value, str(path))
                overrides[ax.key] = value
            label = ",".join(f"{k.split('.')[-1]}={_label_value(v)}" for k, v in overrides.items())
            points.append(_load_point(path, point_raw, label, overrides))
    return ScenarioFile(path=path, name=path.stem, sweep=sweep, points=points)


def dump_scenario(scenario: Scenario) -> str:
    """The scenario with every default filled in, as YAML (what a run folder stores), with the
    experiment's tag written out even for the union's first member (which Drake leaves implicit)."""
    raw = yaml_load(data=yaml_dump_typed(scenario))
    experiment = raw.get("experiment") or {}
    experiment.setdefault("_tag", "!" + type(scenario.experiment).__name__)
    raw["experiment"] = experiment
    return dump_untyped(raw)
