"""Experiment families for the terminal-sliding-mode theory (thesis ch. 5) and the ch. 1 example.

- :class:`SettlingTimeStudy`: Table 5.1 (NFTSM formula vs simulation vs NTSM) and the Table 5.2 plot;
- :class:`SecondOrderNftsmcStudy`: the 2nd-order NFTSMC study of 5.4.1 (Table 5.3's four plots);
- :class:`TsmSingularityStudy`: the conventional TSM law (5.2.4) blowing up, beside the NFTSM law;
- :class:`FirstOrderSmcExample`: Figs 1.1 and 1.2, ``sgn`` vs boundary layer chattering.
"""

import copy
import dataclasses as dc
import math

import numpy as np
from matplotlib.figure import Figure
from pydrake.systems.analysis import SimulatorConfig

from drake_smc import metrics
from drake_smc.experiments.base import ExperimentResult, RunSettings, Table, percent_difference
from drake_smc.second_order import (
    ClassicSmcController,
    NftsmController,
    SecondOrderPlant,
    TsmController,
    make_closed_loop,
    simulate_reduced_dynamics,
)
from drake_smc.settling import (
    alpha_from_bound,
    nftsm_settling_time,
    nftsm_settling_time_exact,
    ntsm_settling_time,
)
from drake_smc.simulation import SimulationDiverged, simulate
from drake_smc.sliding import check_terminal_exponents
from drake_smc.validation import as_finite_vector, require_choice, require_positive

# Table 5.1 of the thesis, by x1(0): (NFTSM formula with 3 terms, NFTSM "actual", NTSM), s.
THESIS_TABLE_5_1: dict[float, tuple[float, float, float]] = {
    5.0: (1.605, 1.529, 1.813),
    7.5: (1.887, 1.799, 2.129),
    10.0: (2.118, 2.1019, 2.385),
    -2.0: (1.112, 1.060, 1.258),
    -4.0: (1.468, 1.399, 1.649),
    -8.0: (1.937, 1.845, 2.182),
}


def _thesis_row(x0: float) -> tuple[float, float, float]:
    for key, row in THESIS_TABLE_5_1.items():
        if math.isclose(key, x0):
            return row
    return (math.nan, math.nan, math.nan)


def _witness_config(simulator: SimulatorConfig) -> SimulatorConfig:
    """Witness isolation needs error control; keep everything else of the scenario's config."""
    cfg = copy.copy(simulator)
    cfg.use_error_control = True
    return cfg


# =============================================================================================
# Table 5.1 / Table 5.2
# =============================================================================================
@dc.dataclass
class SettlingTimeStudy:
    """Settling times of the reduced sliding dynamics (5.3.3): formula (5.3.8)-(5.3.10) truncated
    to N terms, the closed form of (5.3.5), the simulated crossing of ``|x1| = tolerance``, and
    the NTSM (``α = 0``: formula (5.3.9) and simulation). ``α = 1/|x1(0)|^{p/q-1}`` per row."""

    x1_initial: list[float] = dc.field(default_factory=lambda: [5.0, 7.5, 10.0, -2.0, -4.0, -8.0])
    p: int = 5
    q: int = 3
    beta: float = 5.0
    series_terms: list[int] = dc.field(default_factory=lambda: [3, 10, 50])
    tolerance: float = 1e-6  # settling band on |x1| (thesis: 1e-6)
    logging_period: float = 0.005  # s, for the Table 5.2 response plot only

    def validate(self) -> None:
        check_terminal_exponents(self.p, self.q)
        require_positive("beta", self.beta)
        require_positive("tolerance", self.tolerance)
        x0 = as_finite_vector("x1_initial", self.x1_initial)
        if np.any(x0 == 0):
            raise ValueError(f"x1_initial: every entry must be non-zero, got {x0.tolist()}")
        if not self.series_terms or any(int(n) != n or n < 1 for n in self.series_terms):
            raise ValueError(f"series_terms: need integers >= 1, got {self.series_terms}")

    def run(self, settings: RunSettings) -> ExperimentResult:
        self.validate()
        p, q, beta = self.p, self.q, self.beta
        x0s = [float(x) for x in self.x1_initial][: (1 if settings.quick else None)]
        cfg = _witness_config(settings.simulator)
        log_period = max(self.logging_period, settings.logging_period)
        rows, runs = [], {}
        cols: dict[str, list[float]] = {
            k: []
            for k in (
                "alpha",
                "nftsm_formula_3_terms_s",
                "nftsm_simulated_s",
                "nftsm_exact_s",
                "ntsm_formula_s",
                "ntsm_simulated_s",
            )
        }
        extra_terms = [int(n) for n in self.series_terms if int(n) != 3]
        for n in extra_terms:
            cols[f"nftsm_formula_{n}_terms_s"] = []
        for x0 in x0s:
            alpha = alpha_from_bound(abs(x0), p, q)
            t1 = ntsm_settling_time(x0, beta, p, q)
            horizon = 3.0 * t1 + 1.0
            nftsm = simulate_reduced_dynamics(
                x0,
                alpha,
                beta,
                p,
                q,
                tolerance=self.tolerance,
                config=cfg,
                max_duration=horizon,
                logging_period=log_period,
            )
            ntsm = simulate_reduced_dynamics(
                x0,
                0.0,
                beta,
                p,
                q,
                tolerance=self.tolerance,
                config=cfg,
                max_duration=horizon,
                logging_period=log_period,
            )
            runs[x0] = (nftsm, ntsm)
            formula3 = nftsm_settling_time(x0, alpha, beta, p, q, 3)
            exact = nftsm_settling_time_exact(x0, alpha, beta, p, q)
            th = _thesis_row(x0)
            vals = {
                "alpha": alpha,
                "nftsm_formula_3_terms_s": formula3,
                "nftsm_simulated_s": nftsm.settling_time,
                "nftsm_exact_s": exact,
                "ntsm_formula_s": t1,
                "ntsm_simulated_s": ntsm.settling_time,
            }
            for n in extra_terms:
                vals[f"nftsm_formula_{n}_terms_s"] = nftsm_settling_time(x0, alpha, beta, p, q, n)
            for k, v in vals.items():
                cols[k].append(float(v))
            rows.append(
                [x0, alpha, formula3, th[0], nftsm.settling_time, th[1], t1, th[2]]
                + [vals[f"nftsm_formula_{n}_terms_s"] for n in extra_terms]
                + [exact, ntsm.settling_time]
            )
        columns = [
            "x1(0)",
            "α",
            "NFTSM formula, 3 terms (s) ours",
            "NFTSM formula, 3 terms (s) thesis",
            "NFTSM simulated (s) ours",
            "NFTSM simulated (s) thesis",
            "NTSM t1 (5.3.9) (s) ours",
            "NTSM (s) thesis",
            *[f"NFTSM formula, {n} terms (s)" for n in extra_terms],
            "NFTSM exact integral (5.3.5) (s)",
            "NTSM simulated (s)",
        ]
        table = Table(
            name="Table 5.1",
            title="Convergence times of NTSM and NFTSM (p = 5, q = 3, β = 5, α = 1/|x1(0)|^(p/q-1))",
            columns=columns,
            rows=rows,
            notes=(
                f"'Simulated' = first time |x1| = {self.tolerance:g} on (5.3.3), localised by a "
                "Drake witness function. 'N terms' counts t1 as the first term (the thesis's "
                "3-term formula is t1 + a1 + a2). The thesis's 2.1019 s for x1(0) = 10 is "
                "presumably 2.019 s mistyped (exact integral 2.0192 s)."
            ),
        )
        thesis = [_thesis_row(x) for x in x0s]
        m: dict = {"x1_initial": x0s, **cols}
        m["thesis_nftsm_formula_3_terms_s"] = [r[0] for r in thesis]
        m["thesis_nftsm_simulated_s"] = [r[1] for r in thesis]
        m["thesis_ntsm_formula_s"] = [r[2] for r in thesis]
        m["thesis_ntsm_simulated_s"] = [r[2] for r in thesis]
        for key, idx in (
            ("nftsm_formula_3_terms_s", 0),
            ("nftsm_simulated_s", 1),
            ("ntsm_formula_s", 2),
            ("ntsm_simulated_s", 2),
        ):
            m[f"max_relative_difference_{key}"] = float(
                np.nanmax([abs(percent_difference(v, r[idx])) / 100.0 for v, r in zip(cols[key], thesis)] + [0.0])
            )
        m["nftsm_faster_than_ntsm_everywhere"] = bool(
            all(a < b for a, b in zip(cols["nftsm_simulated_s"], cols["ntsm_simulated_s"]))
        )
        m["ntsm_horizon_s"] = [3.0 * ntsm_settling_time(x, beta, p, q) + 1.0 for x in x0s]

        logs: dict[str, np.ndarray] = {"x1_initial": np.array(x0s)}
        for i, (nf, nt) in enumerate(runs.values()):
            logs[f"nftsm_t_{i}"], logs[f"nftsm_x1_{i}"] = nf.t, nf.x1
            logs[f"ntsm_t_{i}"], logs[f"ntsm_x1_{i}"] = nt.t, nt.x1
        figures = {
            "table_5_2_responses": _plot_responses(runs),
            "series_convergence": _plot_series(x0s, p, q, beta),
        }
        return ExperimentResult(m, [table], logs, figures, next(iter(runs.values()))[0].diagram)


def _plot_responses(runs) -> Figure:
    n = len(runs)
    ncol = min(3, n)
    nrow = math.ceil(n / ncol)
    fig = Figure(figsize=(4.0 * ncol, 3.0 * nrow), layout="constrained")
    for i, (x0, (nf, nt)) in enumerate(runs.items()):
        ax = fig.add_subplot(nrow, ncol, i + 1)
        ax.plot(nt.t, nt.x1, "--", label="NTSM (α = 0)")
        ax.plot(nf.t, nf.x1, "-", lw=2, label="NFTSM")
        ax.set_title(f"x1(0) = {x0:g}")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("x1")
        ax.grid(True, alpha=0.3)
        if i == 0:
            ax.legend()
    fig.suptitle("Table 5.2: NTSM (dashed) vs NFTSM (bold) on the sliding surface, (5.3.3)")
    return fig


def _plot_series(x0s, p, q, beta) -> Figure:
    fig = Figure(figsize=(6, 4), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    terms = np.unique(np.geomspace(1, 200, 25).astype(int))
    for x0 in x0s:
        alpha = alpha_from_bound(abs(x0), p, q)
        exact = nftsm_settling_time_exact(x0, alpha, beta, p, q)
        err = [abs(nftsm_settling_time(x0, alpha, beta, p, q, int(n)) - exact) for n in terms]
        ax.loglog(terms, err, marker=".", label=f"x1(0) = {x0:g}")
    ax.set_xlabel("terms of t_s = t1 + t2 (t1 counts as one)")
    ax.set_ylabel("|formula - exact (5.3.5)| (s)")
    ax.set_title("Series (5.3.8)-(5.3.10) converging to the exact settling time")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return fig


# =============================================================================================
# 5.4.1: second-order NFTSMC
# =============================================================================================
@dc.dataclass
class SecondOrderNftsmcStudy:
    """System (5.4.7), surface (5.4.8), control (5.4.1) with the boundary layer (ε = 0.01).

    ``k`` and ``zeta`` are not given in the thesis; ``zeta`` = the disturbance bound 0.1 and
    ``k`` = 5 (see docs/thesis_notes.md (terminal sliding modes): with k = 1 the reaching phase lasts ~6 s).
    """

    x_initial: list[float] = dc.field(default_factory=lambda: [-0.05, 1.0])
    alpha: float = 0.63
    beta: float = 5.0
    p: int = 5
    q: int = 3
    k: float = 5.0
    zeta: float = 0.1
    eps: float = 0.01
    disturbance_amplitude: float = 0.1
    disturbance_frequency: float = 20.0  # rad/s
    settle_band: float = 1e-3  # |x1| band for the settling metric
    steady_after: float = 1.0  # s; the window for the u ≈ -0.1 sin(20 t) check starts here

    def validate(self) -> None:
        as_finite_vector("x_initial", self.x_initial, 2)
        check_terminal_exponents(self.p, self.q)
        for name in ("beta", "k", "settle_band", "disturbance_frequency"):
            require_positive(name, getattr(self, name))
        for name in ("alpha", "zeta", "eps", "steady_after", "disturbance_amplitude"):
            require_positive(name, getattr(self, name), allow_zero=True)

    def build(self, logging_period: float):
        plant = SecondOrderPlant(0.0, self.disturbance_amplitude, self.disturbance_frequency)
        ctrl = NftsmController(self.alpha, self.beta, self.p, self.q, self.k, self.zeta, self.eps)
        return make_closed_loop(plant, ctrl, logging_period=logging_period, name="nftsmc_5_4_1")

    def run(self, settings: RunSettings) -> ExperimentResult:
        self.validate()
        loop = self.build(settings.logging_period)
        context = loop.initial_context(self.x_initial)
        out = simulate(loop.diagram, settings.duration, settings.simulator, context=context)
        logs = loop.logs(out.context)
        t, x = logs["t"], logs["state"]
        tu, u = logs["t_actuation"], logs["actuation"][0]
        t_settle = float(metrics.settling_time(t, x[0], self.settle_band)[0])
        after = t >= t_settle if np.isfinite(t_settle) else np.zeros_like(t, dtype=bool)
        steady = tu >= self.steady_after
        residual = u + self.disturbance_amplitude * np.sin(self.disturbance_frequency * tu)
        m = {
            "settling_time_x1_s": t_settle,
            "settle_band": self.settle_band,
            "max_abs_x1_after_settling": float(np.max(np.abs(x[0][after]))) if after.any() else math.nan,
            "max_abs_x1_after_steady": (
                float(np.max(np.abs(x[0][t >= self.steady_after]))) if np.any(t >= self.steady_after) else math.nan
            ),
            "max_abs_control": float(np.max(np.abs(u))),
            "final_state": x[:, -1].tolist(),
            "rms_u_plus_disturbance_after_steady": (
                float(metrics.rmse(tu[steady], residual[steady])[0]) if steady.sum() > 1 else math.nan
            ),
            "disturbance_amplitude": self.disturbance_amplitude,
            "max_abs_sliding_variable_after_steady": (
                float(np.max(np.abs(logs["sliding_variable"][0][logs["t_sliding_variable"] >= self.steady_after])))
                if steady.any()
                else math.nan
            ),
            "wall_time_s": out.wall_time,
            "realtime_factor": out.realtime_factor,
        }
        figs = _plot_second_order(
            logs, "Table 5.3: NFTSMC on (5.4.7)", self.disturbance_amplitude, self.disturbance_frequency
        )
        return ExperimentResult(m, [], logs, figs, loop.diagram)


def _plot_second_order(logs, title: str, amplitude: float = 0.0, frequency: float = 0.0) -> dict:
    t, x = logs["t"], logs["state"]
    figs = {}
    fig = Figure(figsize=(6, 4), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(t, x[0], label="x1")
    ax.plot(t, x[1], label="x2")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("state")
    ax.set_title(f"{title}: system states")
    ax.grid(True, alpha=0.3)
    ax.legend()
    figs["states"] = fig
    fig = Figure(figsize=(5, 4), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(x[0], x[1])
    ax.plot(x[0][:1], x[1][:1], "o", label="start")
    ax.set_xlabel("x1")
    ax.set_ylabel("x2")
    ax.set_title(f"{title}: phase plane")
    ax.grid(True, alpha=0.3)
    ax.legend()
    figs["phase_plane"] = fig
    fig = Figure(figsize=(6, 4), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(logs["t_actuation"], logs["actuation"][0], label="u")
    if amplitude:
        tt = logs["t_actuation"]
        ax.plot(tt, -amplitude * np.sin(frequency * tt), "--", lw=0.8, label="-d(t)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("u")
    ax.set_title(f"{title}: control input")
    ax.grid(True, alpha=0.3)
    ax.legend()
    figs["control"] = fig
    fig = Figure(figsize=(6, 4), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(logs["t_sliding_variable"], logs["sliding_variable"][0])
    ax.set_xlabel("t (s)")
    ax.set_ylabel("s")
    ax.set_title(f"{title}: sliding variable")
    ax.grid(True, alpha=0.3)
    figs["sliding_variable"] = fig
    return figs


# =============================================================================================
# (5.2.4): the TSM singularity
# =============================================================================================
@dc.dataclass
class TsmSingularityStudy:
    """Runs the conventional TSM law (5.2.4) on (5.4.7) from a state near ``x1 = 0`` with
    ``x2 ≠ 0``; the run succeeds and reports the detected blow-up (time, state, u). With
    ``compare_nftsm`` the NFTSM law (5.4.1) runs from the same state and stays bounded."""

    x_initial: list[float] = dc.field(default_factory=lambda: [-0.01, 1.0])
    beta: float = 5.0
    p: int = 5
    q: int = 3
    gain: float = 5.1  # ζ + η of (5.2.4)
    eps: float = 0.01  # boundary layer in place of sgn (0 = sgn)
    control_bound: float = 1e4  # |u| above this is reported as the singularity
    crossing_velocity_tolerance: float = 1e-3  # x1 crossing 0 with |x2| above this is singular
    disturbance_amplitude: float = 0.1
    disturbance_frequency: float = 20.0
    compare_nftsm: bool = True
    nftsm_alpha: float = 0.63
    nftsm_k: float = 5.0
    nftsm_zeta: float = 0.1

    def validate(self) -> None:
        as_finite_vector("x_initial", self.x_initial, 2)
        check_terminal_exponents(self.p, self.q, nonsingular=False)
        for name in ("beta", "gain", "control_bound", "crossing_velocity_tolerance"):
            require_positive(name, getattr(self, name))
        require_positive("eps", self.eps, allow_zero=True)
        if self.compare_nftsm:
            check_terminal_exponents(self.p, self.q)

    def run(self, settings: RunSettings) -> ExperimentResult:
        self.validate()
        plant = SecondOrderPlant(0.0, self.disturbance_amplitude, self.disturbance_frequency)
        ctrl = TsmController(
            self.beta,
            self.p,
            self.q,
            self.gain,
            self.eps,
            control_bound=self.control_bound,
            crossing_velocity_tolerance=self.crossing_velocity_tolerance,
        )
        loop = make_closed_loop(plant, ctrl, logging_period=settings.logging_period, name="tsm_5_2_4")
        context = loop.initial_context(self.x_initial)
        m: dict = {"x_initial": list(self.x_initial)}
        try:
            simulate(loop.diagram, settings.duration, _witness_config(settings.simulator), context=context)
            m.update(
                singularity_detected=False, singularity_time_s=math.nan, singularity_state=None, singularity_message=""
            )
        except SimulationDiverged as err:
            m.update(
                singularity_detected=True,
                singularity_time_s=float(err.time),
                singularity_state=np.asarray(err.state).tolist(),
                singularity_message=str(err),
            )
        tsm_logs = loop.logs(context)
        logs = {f"tsm_{k}": v for k, v in tsm_logs.items()}
        m["tsm_max_abs_logged_control"] = (
            float(np.max(np.abs(logs["tsm_actuation"]))) if logs["tsm_actuation"].size else math.nan
        )
        figs = _plot_second_order(tsm_logs, "TSM (5.2.4)")
        figs = {f"tsm_{k}": v for k, v in figs.items()}
        if self.compare_nftsm:
            nft = NftsmController(self.nftsm_alpha, self.beta, self.p, self.q, self.nftsm_k, self.nftsm_zeta, self.eps)
            plant2 = SecondOrderPlant(0.0, self.disturbance_amplitude, self.disturbance_frequency)
            loop2 = make_closed_loop(plant2, nft, logging_period=settings.logging_period, name="nftsm_5_4_1")
            ctx2 = loop2.initial_context(self.x_initial)
            simulate(loop2.diagram, settings.duration, settings.simulator, context=ctx2)
            l2 = loop2.logs(ctx2)
            m["nftsm_max_abs_control"] = float(np.max(np.abs(l2["actuation"])))
            m["nftsm_final_state"] = l2["state"][:, -1].tolist()
            logs.update({f"nftsm_{k}": v for k, v in l2.items()})
            figs.update({f"nftsm_{k}": v for k, v in _plot_second_order(l2, "NFTSM (5.4.1)").items()})
        return ExperimentResult(m, [], logs, figs, loop.diagram)


# =============================================================================================
# Chapter 1: (1.1.1)-(1.1.5), Figs 1.1 and 1.2
# =============================================================================================
SWITCHINGS = ("sgn", "boundary_layer")


def chattering_band_width(t: np.ndarray, u: np.ndarray, t_start: float, window: float) -> float:
    """Median over consecutive windows of length ``window`` (from ``t_start``) of max(u) - min(u):
    the width of the high-frequency band of u once sliding, insensitive to the slow drift of the
    equivalent control."""
    t = np.asarray(t, dtype=float)
    u = np.asarray(u, dtype=float).ravel()
    edges = np.arange(t_start, t[-1], window)
    widths = []
    for a in edges:
        sel = (t >= a) & (t < a + window)
        if sel.sum() >= 2:
            widths.append(np.ptp(u[sel]))
    return float(np.median(widths)) if widths else math.nan


@dc.dataclass
class FirstOrderSmcExample:
    """SMC (1.1.5) for (1.1.1), surface (1.1.2) with ``e = x1``; ``switching`` ``"sgn"`` (Figs 1.1,
    1.2: chattering band 2M) or ``"boundary_layer"`` ``s/(|s|+ε)``. The controller is sampled
    (zero-order hold, ``control_period``), as any digital SMC is. ``c`` and ``x(0)`` are not given
    in the thesis (ours: c = 1, x(0) = (1, 0)). The other switching runs too, for comparison."""

    switching: str = "sgn"
    c: float = 1.0
    M: float = 5.0
    eps: float = 0.01
    x_initial: list[float] = dc.field(default_factory=lambda: [1.0, 0.0])
    control_period: float = 1e-3  # s
    band_window: float = 0.1  # s, window of the chattering band measure
    compare: bool = True

    def validate(self) -> None:
        require_choice("switching", self.switching, SWITCHINGS)
        for name in ("c", "M", "eps", "control_period", "band_window"):
            require_positive(name, getattr(self, name))
        as_finite_vector("x_initial", self.x_initial, 2)

    def _run_one(self, switching: str, settings: RunSettings):
        eps = 0.0 if switching == "sgn" else self.eps
        loop = make_closed_loop(
            SecondOrderPlant(1.0),
            ClassicSmcController(self.c, self.M, eps),
            control_period=self.control_period,
            logging_period=0.0,
            name=f"smc_{switching}",
        )
        ctx = loop.initial_context(self.x_initial)
        out = simulate(loop.diagram, settings.duration, settings.simulator, context=ctx)
        logs = loop.logs(ctx)
        s = logs["sliding_variable"][0]
        ts = logs["t_sliding_variable"]
        # Reaching ends when |s| first enters the band ε (the boundary layer; for sgn this is
        # within ε/M = 2 ms of the first crossing of s = 0).
        inside = np.nonzero(np.abs(s) <= self.eps)[0]
        t_reach = float(ts[inside[0]]) if inside.size else math.nan
        tu, u = logs["t_actuation"], logs["actuation"][0]
        start = t_reach + self.band_window if np.isfinite(t_reach) else math.inf
        res = {
            "reaching_time_s": t_reach,
            "chattering_band_width": (
                chattering_band_width(tu, u, start, self.band_window) if start < tu[-1] else math.nan
            ),
            "total_variation_per_second": (
                float(metrics.total_variation_rate(tu, u, start)[0]) if start < tu[-1] else math.nan
            ),
            "final_state": logs["state"][:, -1].tolist(),
            "wall_time_s": out.wall_time,
        }
        return loop, logs, res

    def run(self, settings: RunSettings) -> ExperimentResult:
        self.validate()
        loop, logs, res = self._run_one(self.switching, settings)
        m = dict(res)
        m["switching"] = self.switching
        m["thesis_chattering_band_width"] = 2.0 * self.M if self.switching == "sgn" else math.nan
        m["two_M"] = 2.0 * self.M
        rows = [
            [
                self.switching,
                res["chattering_band_width"],
                m["thesis_chattering_band_width"],
                res["total_variation_per_second"],
                res["reaching_time_s"],
            ]
        ]
        if self.compare:
            other = "boundary_layer" if self.switching == "sgn" else "sgn"
            _, _, r2 = self._run_one(other, settings)
            m[f"{other}_chattering_band_width"] = r2["chattering_band_width"]
            m[f"{other}_total_variation_per_second"] = r2["total_variation_per_second"]
            rows.append(
                [
                    other,
                    r2["chattering_band_width"],
                    2.0 * self.M if other == "sgn" else math.nan,
                    r2["total_variation_per_second"],
                    r2["reaching_time_s"],
                ]
            )
        table = Table(
            name="Figs 1.1-1.2",
            title=f"Chattering of SMC (1.1.5), M = {self.M:g}, c = {self.c:g}, sampled at "
            f"{self.control_period * 1e3:g} ms",
            columns=[
                "switching",
                "band width of u ours",
                "band width of u thesis",
                "total variation of u per second (1/s)",
                "reaching time (s)",
            ],
            rows=rows,
            notes="Band width: median over 0.1-s windows after reaching of max(u) - min(u). "
            "The thesis states the band equals 2M = 10 for sgn.",
        )
        figs = {}
        fig = Figure(figsize=(5, 4), layout="constrained")
        ax = fig.add_subplot(1, 1, 1)
        x = logs["state"]
        ax.plot(x[0], x[1], label="trajectory")
        xx = np.linspace(min(x[0].min(), -0.1), max(x[0].max(), 0.1), 50)
        ax.plot(xx, -self.c * xx, "--", label="s = 0")
        ax.set_xlabel("x1")
        ax.set_ylabel("x2")
        ax.set_title(f"Fig. 1.1: phase plane portrait ({self.switching})")
        ax.grid(True, alpha=0.3)
        ax.legend()
        figs["fig_1_1_phase_plane"] = fig
        fig = Figure(figsize=(6, 4), layout="constrained")
        ax = fig.add_subplot(1, 1, 1)
        ax.plot(logs["t_actuation"], logs["actuation"][0], lw=0.5)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("u")
        ax.set_title(f"Fig. 1.2: control input ({self.switching})")
        ax.grid(True, alpha=0.3)
        figs["fig_1_2_control"] = fig
        return ExperimentResult(m, [table], logs, figs, loop.diagram)
