"""The ``drake-smc`` command line.

Exit codes: 0 success; 1 a run failed (or a check did not pass); 2 bad input (a scenario file
with an unknown key, a wrong type or an out-of-range value; an unknown name).
"""

import argparse
import fnmatch
import importlib
import os
import sys
import time
from pathlib import Path

import drake_smc

DIAGRAMS_DIR = Path(drake_smc.__file__).resolve().parent.parent / "diagrams"
# Modules that add their own subcommands: each has `register(subparsers) -> None`.
PLUGINS = ["drake_smc.wam.cli"]


def _scenario_paths(directory: Path, only: str | None) -> list[Path]:
    paths = sorted(Path(directory).glob("*.yaml"))
    if only:
        patterns = [p.strip() for p in only.split(",") if p.strip()]
        paths = [
            p for p in paths if any(fnmatch.fnmatch(p.stem, pat) or fnmatch.fnmatch(p.name, pat) for pat in patterns)
        ]
    return paths


def _load_all(paths):
    from drake_smc.scenario import ScenarioError, load_scenario_file

    files, errors = [], []
    for p in paths:
        try:
            files.append(load_scenario_file(p))
        except ScenarioError as err:
            errors.append(str(err))
    return files, errors


def _print_outcome_tables(out: Path, scenario_file, outcomes) -> None:
    from drake_smc.report import _table_from_json
    from drake_smc.runner import _read_record, run_dir_for, sweep_table

    if scenario_file.sweep is not None:
        table = sweep_table(scenario_file, outcomes)
        if table is not None:
            print(table.to_markdown())
            print()
        return
    record = _read_record(run_dir_for(out, scenario_file, scenario_file.points[0]))
    if record:
        for t in record.get("tables", []):
            print(_table_from_json(t).with_differences().to_markdown())
            print()
        scalars = {k: v for k, v in record.get("metrics", {}).items() if isinstance(v, int | float | str)}
        if scalars:
            width = max(map(len, scalars))
            for k, v in scalars.items():
                print(f"  {k:<{width}}  {v:.6g}" if isinstance(v, float) else f"  {k:<{width}}  {v}")


def _cmd_list(args) -> int:
    paths = _scenario_paths(args.dir, args.only)
    files, errors = _load_all(paths)
    if files:
        width = max(len(f.name) for f in files)
        print(f"{'scenario':<{width}}  ch  runs  description")
        for f in files:
            print(f"{f.name:<{width}}  {f.chapter:>2}  {len(f.points):>4}  {f.description}")
    for e in errors:
        print(f"error: {e}", file=sys.stderr)
    return 2 if errors else 0


def _run_files(files, out: Path, *, jobs: int, scheduler, duration, quick, force) -> list:
    from drake_smc.runner import Progress, clean_partials, make_tasks, run_tasks, write_sweep_summary

    clean_partials(out)
    tasks = make_tasks(files, out, duration=duration, quick=quick, force=force)
    progress = Progress(len(tasks))
    outcomes = run_tasks(tasks, jobs=jobs, scheduler=scheduler, on_done=progress.update)
    for sf in files:
        write_sweep_summary(out, sf, outcomes)
    return outcomes


def _report_failures(outcomes) -> int:
    failed = [o for o in outcomes if o.status == "failed"]
    for o in failed:
        print(f"FAILED {o.scenario}{' [' + o.label + ']' if o.label else ''}: {o.error}", file=sys.stderr)
    return 1 if failed else 0


def _cmd_run(args) -> int:
    files, errors = _load_all([Path(args.file)])
    if errors:
        print(f"error: {errors[0]}", file=sys.stderr)
        return 2
    out = Path(args.out)
    outcomes = _run_files(
        files, out, jobs=args.jobs, scheduler=args.scheduler, duration=args.duration, quick=args.quick, force=args.force
    )
    _print_outcome_tables(out, files[0], outcomes)
    print(f"results in {out / files[0].name}")
    return _report_failures(outcomes)


def _cmd_show(args) -> int:
    from drake_smc.runner import render_diagram

    files, errors = _load_all([Path(args.file)])
    if errors:
        print(f"error: {errors[0]}", file=sys.stderr)
        return 2
    point = files[0].points[0]
    scenario = point.scenario
    # The experiment builds its diagram when it runs: a very short, quick run gives it.
    result = scenario.experiment.run(scenario.run_settings(duration=min(scenario.duration, 1e-3), quick=True))
    if result.diagram is None:
        print(f"error: {files[0].name} has no diagram to show", file=sys.stderr)
        return 1
    output = Path(args.output or f"{files[0].name}.svg")
    output.parent.mkdir(parents=True, exist_ok=True)
    if output.suffix == ".dot":
        output.write_text(result.diagram.GetGraphvizString(max_depth=args.max_depth))
    else:
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            written = render_diagram(result.diagram, Path(tmp), max_depth=args.max_depth)
            if "diagram.svg" not in written:
                print("error: Graphviz rendering failed; use an output ending in .dot", file=sys.stderr)
                return 1
            output.write_bytes((Path(tmp) / "diagram.svg").read_bytes())
    print(f"wrote {output}")
    return 0


def _cmd_reproduce(args) -> int:
    from drake_smc.report import write_report

    start = time.perf_counter()
    paths = _scenario_paths(args.dir, args.only)
    if not paths:
        print(f"error: no scenario files match {args.only!r} in {args.dir}", file=sys.stderr)
        return 2
    files, errors = _load_all(paths)
    if errors:
        for e in errors:
            print(f"error: {e}", file=sys.stderr)
        return 2
    out = Path(args.out)
    outcomes = _run_files(
        files, out, jobs=args.jobs, scheduler=args.scheduler, duration=args.duration, quick=args.quick, force=args.force
    )
    wall = time.perf_counter() - start
    md, html = write_report(out, files, outcomes, wall)
    ran = sum(o.status == "ran" for o in outcomes)
    cached = sum(o.status == "cached" for o in outcomes)
    print(f"{len(outcomes)} runs ({ran} ran, {cached} cached) in {wall:.1f} s; report: {md} and {html}")
    return _report_failures(outcomes)


def _positive_int(text: str) -> int:
    v = int(text)
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {v}")
    return v


def _positive_float(text: str) -> float:
    v = float(text)
    if not v > 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {v}")
    return v


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="drake-smc", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"drake_smc {drake_smc.__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("list", help="the scenario files with one-line descriptions")
    p.add_argument("--dir", type=Path, default=DIAGRAMS_DIR, help="folder of scenario files (default: %(default)s)")
    p.add_argument("--only", help="comma-separated glob patterns on scenario names")
    p.set_defaults(func=_cmd_list)

    def _run_options(p, default_jobs: int) -> None:
        p.add_argument("--out", default="results", help="output folder (default: %(default)s)")
        p.add_argument(
            "--jobs", type=_positive_int, default=default_jobs, help="parallel processes (default: %(default)s)"
        )
        p.add_argument("--scheduler", help="Dask distributed scheduler address, e.g. tcp://127.0.0.1:8786")
        p.add_argument("--duration", type=_positive_float, help="shorten every run to at most this many s")
        p.add_argument("--quick", action="store_true", help="shrink experiments' internal sweeps (smoke runs)")
        p.add_argument("--force", action="store_true", help="re-run even when a cached result matches")

    p = sub.add_parser("run", help="run one scenario file")
    p.add_argument("file", help="a scenario file, e.g. diagrams/table_5_1_settling_time.yaml")
    _run_options(p, 1)
    p.set_defaults(func=_cmd_run)

    p = sub.add_parser("show", help="draw a scenario's diagram (Graphviz) to SVG or .dot")
    p.add_argument("file")
    p.add_argument("--output", "-o", help="output file (.svg or .dot; default: <scenario>.svg)")
    p.add_argument("--max-depth", type=int, default=None, help="how many levels of nested diagrams to expand")
    p.set_defaults(func=_cmd_show)

    p = sub.add_parser("reproduce", help="run every scenario file and write the report")
    p.add_argument("--dir", type=Path, default=DIAGRAMS_DIR, help="folder of scenario files (default: %(default)s)")
    p.add_argument("--only", help="comma-separated glob patterns on scenario names")
    _run_options(p, os.cpu_count() or 1)
    p.set_defaults(func=_cmd_reproduce)

    for name in PLUGINS:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as err:
            if err.name != name:
                raise
            continue
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except BrokenPipeError:  # output piped into a reader that stopped early (e.g. `| head`)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
