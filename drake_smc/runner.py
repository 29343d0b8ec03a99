"""Running scenario points and writing their results: atomically, cached by content hash, in
parallel on local processes or on a Dask cluster.

Each run point gets its own folder (``<out>/<scenario>/`` or ``<out>/<scenario>/<point label>/``)
holding ``metrics.json``, ``tables.md``, ``logs.npz``, the figures (``.png``), the diagram
(``diagram.dot`` and ``diagram.svg``) and ``scenario.yaml``, the exact scenario it ran with every
default filled in. A folder is written as a hidden sibling and renamed into place only when whole,
so an interrupted run leaves no half-written folder; ``metrics.json`` stores a hash of the
scenario and the package, and a later run with the same hash is skipped.
"""

import dataclasses as dc
import hashlib
import json
import os
import re
import shutil
import sys
import time
import traceback
import uuid
from collections.abc import Callable, Iterable, Sequence
from functools import lru_cache
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import numpy as np

import drake_smc
from drake_smc.atomic_files import PARTIAL_MARK, partial_path, write_text_atomic
from drake_smc.experiments.base import ExperimentResult, Table, jsonable
from drake_smc.scenario import ScenarioFile, ScenarioPoint, dump_scenario, load_scenario_file


@lru_cache(maxsize=1)
def package_digest() -> str:
    """Hash of the package version and every source file of the package and the URDFs."""
    h = hashlib.sha256(drake_smc.__version__.encode())
    root = Path(drake_smc.__file__).resolve().parent
    files = sorted(root.rglob("*.py"))
    urdf_dir = root.parent / "urdf"
    if urdf_dir.is_dir():
        files += sorted(urdf_dir.glob("*.urdf"))
    for f in files:
        h.update(str(f.relative_to(root.parent)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def _slug(label: str) -> str:
    slug = re.sub(r"[^A-Za-z0-9=.,_+-]+", "_", label).strip("_")
    if len(slug) > 100:
        slug = slug[:80] + "-" + hashlib.sha1(label.encode()).hexdigest()[:10]
    return slug or "run"


def run_dir_for(out: Path, scenario_file: ScenarioFile, point: ScenarioPoint) -> Path:
    base = Path(out) / scenario_file.name
    return base / _slug(point.label) if scenario_file.sweep is not None else base


@dc.dataclass(frozen=True)
class Task:
    """One run point; small and picklable, so that it can travel to a worker process."""

    scenario_path: str
    point_index: int
    run_dir: str
    duration: float | None = None  # s; shortens the scenario's duration when given
    quick: bool = False
    force: bool = False


@dc.dataclass
class TaskOutcome:
    scenario: str
    label: str
    run_dir: str
    status: str  # "ran", "cached" or "failed"
    wall_time: float = 0.0  # s
    error: str = ""
    metrics: dict[str, Any] = dc.field(default_factory=dict)


def content_hash(point: ScenarioPoint, task: Task) -> str:
    h = hashlib.sha256()
    h.update(dump_scenario(point.scenario).encode())
    h.update(f"duration={task.duration};quick={task.quick}".encode())
    h.update(package_digest().encode())
    return h.hexdigest()


def _read_record(run_dir: Path) -> dict[str, Any] | None:
    try:
        return json.loads((run_dir / "metrics.json").read_text())
    except (OSError, ValueError):
        return None


def write_json_atomic(path: Path, data: Any) -> None:
    write_text_atomic(path, json.dumps(jsonable(data), indent=2))


def render_diagram(diagram: Any, folder: Path, *, max_depth: int | None = None) -> list[str]:
    """Write ``diagram.dot`` and, with the bundled Graphviz (WebAssembly), ``diagram.svg``."""
    if diagram is None:
        return []
    dot = diagram.GetGraphvizString(max_depth=max_depth)
    (folder / "diagram.dot").write_text(dot)
    written = ["diagram.dot"]
    try:
        from drake_smc.graphviz import render_svg

        (folder / "diagram.svg").write_bytes(render_svg(dot))
        written.append("diagram.svg")
    except Exception as err:  # rendering is a convenience; the .dot file is the record
        (folder / "diagram.svg.error.txt").write_text(f"Graphviz rendering failed: {err}\n")
    return written


def _write_result(folder: Path, record: dict[str, Any], result: ExperimentResult, scenario_yaml: str) -> None:
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True)
    (folder / "scenario.yaml").write_text(scenario_yaml)
    if result.logs:
        np.savez_compressed(folder / "logs.npz", **{k: np.asarray(v) for k, v in result.logs.items()})
    for name, fig in result.figures.items():
        fig.savefig(folder / f"{_slug(name)}.png", dpi=110, bbox_inches="tight")
        plt.close(fig)  # a no-op for a figure pyplot does not manage
    record["figures"] = [f"{_slug(n)}.png" for n in result.figures]
    record["diagram_files"] = render_diagram(result.diagram, folder)
    if result.tables:
        (folder / "tables.md").write_text("\n\n".join(t.to_markdown() for t in result.tables) + "\n")
    # metrics.json last: its presence (with the hash) marks a complete folder.
    (folder / "metrics.json").write_text(json.dumps(jsonable(record), indent=2))


def _swap_into_place(tmp: Path, final: Path) -> None:
    trash = None
    if final.exists():
        trash = partial_path(final, f"old-{uuid.uuid4().hex[:8]}")
        os.rename(final, trash)
    os.rename(tmp, final)
    if trash is not None:
        shutil.rmtree(trash, ignore_errors=True)


def run_point(scenario_file: ScenarioFile, point: ScenarioPoint, task: Task) -> TaskOutcome:
    final = Path(task.run_dir)
    digest = content_hash(point, task)
    outcome = TaskOutcome(scenario_file.name, point.label, str(final), "ran")
    if not task.force:
        record = _read_record(final)
        if record is not None and record.get("content_hash") == digest:
            outcome.status = "cached"
            outcome.wall_time = float(record.get("wall_time_s", 0.0))
            outcome.metrics = record.get("metrics", {})
            return outcome
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = partial_path(final)
    start = time.perf_counter()
    try:
        settings = point.scenario.run_settings(duration=task.duration, quick=task.quick)
        result = point.scenario.experiment.run(settings)
        wall = time.perf_counter() - start
        record = {
            "scenario": str(scenario_file.path),
            "name": scenario_file.name,
            "label": point.label,
            "overrides": point.overrides,
            "description": point.scenario.description,
            "chapter": point.scenario.chapter,
            "experiment": type(point.scenario.experiment).__name__,
            "content_hash": digest,
            "package_version": drake_smc.__version__,
            "drake_version": _drake_version(),
            "simulated_duration_s": settings.duration,
            "quick": settings.quick,
            "wall_time_s": wall,
            "metrics": result.metrics,
            "tables": [t.to_json() for t in result.tables],
        }
        _write_result(tmp, record, result, dump_scenario(point.scenario))
        _swap_into_place(tmp, final)
        outcome.wall_time = wall
        outcome.metrics = jsonable(result.metrics)
        return outcome
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


@lru_cache(maxsize=1)
def _drake_version() -> str:
    try:
        from importlib.metadata import version

        return version("drake")
    except Exception:
        return "unknown"


@lru_cache(maxsize=64)
def _load_cached(path: str, mtime: float) -> ScenarioFile:
    return load_scenario_file(path)


def execute_task(task: Task) -> TaskOutcome:
    """Run one task in this process; every failure is reported, none escapes (for pools)."""
    path = Path(task.scenario_path)
    try:
        scenario_file = _load_cached(str(path), path.stat().st_mtime)
        point = scenario_file.points[task.point_index]
    except Exception as err:
        return TaskOutcome(path.stem, "", task.run_dir, "failed", error=f"{type(err).__name__}: {err}")
    try:
        return run_point(scenario_file, point, task)
    except Exception as err:
        detail = "".join(traceback.format_exception_only(type(err), err)).strip()
        return TaskOutcome(scenario_file.name, point.label, task.run_dir, "failed", error=detail)


def make_tasks(
    scenario_files: Iterable[ScenarioFile],
    out: Path,
    *,
    duration: float | None = None,
    quick: bool = False,
    force: bool = False,
) -> list[Task]:
    tasks = []
    for sf in scenario_files:
        for i, point in enumerate(sf.points):
            tasks.append(Task(str(sf.path), i, str(run_dir_for(out, sf, point)), duration, quick, force))
    return tasks


class Progress:
    """A one-line progress bar on a terminal; one line per finished task otherwise (logs, CI)."""

    def __init__(self, total: int, stream=None, width: int = 30):
        self.total, self.done, self.width = total, 0, width
        self.stream = stream or sys.stderr
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.start = time.perf_counter()

    def update(self, outcome: TaskOutcome) -> None:
        self.done += 1
        elapsed = time.perf_counter() - self.start
        what = outcome.scenario + (f" [{outcome.label}]" if outcome.label else "")
        mark = {"ran": f"{outcome.wall_time:.1f} s", "cached": "cached", "failed": "FAILED"}[outcome.status]
        if self.tty:
            filled = int(self.width * self.done / max(self.total, 1))
            bar = "#" * filled + "." * (self.width - filled)
            self.stream.write(f"\r[{bar}] {self.done}/{self.total} {elapsed:6.1f} s  {what[:60]:<60} {mark}")
            if self.done == self.total:
                self.stream.write("\n")
        else:
            self.stream.write(f"[{self.done}/{self.total} {elapsed:.1f} s] {what}: {mark}\n")
        self.stream.flush()


def run_tasks(
    tasks: Sequence[Task],
    *,
    jobs: int = 1,
    scheduler: str | None = None,
    on_done: Callable[[TaskOutcome], None] | None = None,
) -> list[TaskOutcome]:
    """Run ``tasks`` in this process (jobs=1), on ``jobs`` local processes, or on the Dask
    scheduler at ``scheduler`` (e.g. ``tcp://127.0.0.1:8786``). Outcomes keep the task order."""
    outcomes: list[TaskOutcome | None] = [None] * len(tasks)

    def _done(i: int, outcome: TaskOutcome) -> None:
        outcomes[i] = outcome
        if on_done:
            on_done(outcome)

    if scheduler:
        try:
            from distributed import Client, as_completed
        except ImportError as err:
            raise RuntimeError("--scheduler needs Dask distributed: pip install 'drake_smc[dask]'") from err
        with Client(scheduler) as client:
            futures = client.map(execute_task, list(tasks), pure=False)
            index = {f.key: i for i, f in enumerate(futures)}
            for fut in as_completed(futures):
                _done(index[fut.key], fut.result())
    elif jobs <= 1 or len(tasks) <= 1:
        for i, task in enumerate(tasks):
            _done(i, execute_task(task))
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor, as_completed

        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx) as pool:
            futures = {pool.submit(execute_task, t): i for i, t in enumerate(tasks)}
            for fut in as_completed(futures):
                _done(futures[fut], fut.result())
    return [o for o in outcomes if o is not None]


def sweep_table(scenario_file: ScenarioFile, outcomes: Sequence[TaskOutcome]) -> Table | None:
    """The summary table of a sweep: one row per point, the axes' values, then each listed metric
    (ours, and the thesis's beside it where the run reports ``thesis_<metric>``)."""
    sweep = scenario_file.sweep
    if sweep is None:
        return None
    by_label = {o.label: o for o in outcomes if o.scenario == scenario_file.name}
    axis_names = [ax.key.split(".")[-1] for ax in sweep.axes]
    metric_names = sweep.table.metrics
    has_thesis = {m: any(f"thesis_{m}" in (o.metrics or {}) for o in by_label.values()) for m in metric_names}
    columns = list(axis_names)
    for m in metric_names:
        if has_thesis[m]:
            columns += [f"{m} ours", f"{m} thesis"]  # diff (%) added by Table.with_differences
        else:
            columns.append(m)
    from drake_smc.scenario import _label_value

    rows = []
    for point in scenario_file.points:
        o = by_label.get(point.label)
        row: list[Any] = [_label_value(point.overrides[ax.key]) for ax in sweep.axes]
        metrics = (o.metrics if o else {}) or {}
        for m in metric_names:
            ours = metrics.get(m, float("nan")) if o and o.status != "failed" else float("nan")
            row.append(ours)
            if has_thesis[m]:
                row.append(metrics.get(f"thesis_{m}", float("nan")))
        rows.append(row)
    table = Table(sweep.table.name or scenario_file.name, sweep.table.title or scenario_file.description, columns, rows)
    return table.with_differences()


def write_sweep_summary(out: Path, scenario_file: ScenarioFile, outcomes: Sequence[TaskOutcome]) -> Path | None:
    table = sweep_table(scenario_file, outcomes)
    if table is None:
        return None
    folder = Path(out) / scenario_file.name
    write_json_atomic(folder / "summary.json", {"scenario": str(scenario_file.path), "table": table.to_json()})
    write_text_atomic(folder / "summary.md", table.to_markdown() + "\n")
    return folder / "summary.md"


def clean_partials(out: Path) -> int:
    """Remove hidden half-written folders/files left by a killed process; returns how many."""
    out = Path(out)
    if not out.is_dir():
        return 0
    n = 0
    for p in list(out.rglob(f".*{PARTIAL_MARK}*")):
        if p.is_dir():
            shutil.rmtree(p, ignore_errors=True)
        else:
            p.unlink(missing_ok=True)
        n += 1
    return n
