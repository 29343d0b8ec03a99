"""Chapter-3 experiments on the MRI-guided micro-robot: tracking (Figs 3.3-3.10, Table 3.2) and the
steady-state vertical gradient against the force balance (3.4.2)."""

import dataclasses as dc

import numpy as np
from matplotlib.figure import Figure

from drake_smc.experiments.base import ExperimentResult, RunSettings, Table
from drake_smc.metrics import mean_abs, time_average, total_variation_rate
from drake_smc.microrobot import forces
from drake_smc.microrobot.afsmc import AfsmcConfig
from drake_smc.microrobot.diagram import (
    CONTROLLER_NAMES,
    IMPLEMENTATIONS,
    ControllerConfig,
    MicroRobotDiagramConfig,
    make_micro_robot_diagram,
)
from drake_smc.microrobot.gradient_limit import GRADIENT_LIMIT_MODES, MRI_GRADIENT_BOUND
from drake_smc.microrobot.parameters import MATERIALS, WALL_MOTIONS, MicroRobotParameters
from drake_smc.microrobot.reference import CentrelineReference
from drake_smc.simulation import simulate
from drake_smc.validation import require_choice, require_in_range, require_positive

# Table 3.2: (e_x µm, e_z µm, u_x mT/m, u_z mT/m) per material, backstepping and AFSMC.
THESIS_TABLE_3_2 = {
    "backstepping": {
        "permendur": (14.77, 70.99, 12.5, 36.1),
        "ndfeb35": (14.48, 60.91, 19.8, 51.6),
        "alfenol": (14.61, 72.59, 38.4, 85.6),
        "supermalloy": (15.01, 74.69, 30.7, 96.6),
        "fe3o4": (15.32, 56.9, 70.3, 117.1),
    },
    "afsmc": {
        "permendur": (8.76, 4.56, 12.9, 36.3),
        "ndfeb35": (8.75, 4.53, 20.4, 51.7),
        "alfenol": (8.68, 4.49, 39.8, 85.3),
        "supermalloy": (8.79, 4.57, 32.1, 96.6),
        "fe3o4": (8.71, 4.54, 71.6, 117.0),
    },
}
METRIC_KEYS = (
    "mean_error_x_um",
    "mean_error_z_um",
    "mean_gradient_x_mT_per_m",
    "mean_gradient_z_mT_per_m",
)


def controller_label(cfg) -> str:
    """The controller's name in ``CONTROLLER_NAMES`` ("afsmc" | "adaptive_smc" | "backstepping")."""
    return next(name for name, kind in CONTROLLER_NAMES.items() if isinstance(cfg, kind))


_LABELS = {
    "afsmc": "AFSMC",
    "adaptive_smc": "adaptive SMC (sgn)",
    "backstepping": "adaptive backstepping",
}


@dc.dataclass
class _Run:
    label: str
    t: np.ndarray
    state: np.ndarray  # (4, N)
    reference: np.ndarray  # (6, N)
    estimate: np.ndarray | None
    applied: np.ndarray  # (2, N) T/m
    commanded: np.ndarray
    adaptive: np.ndarray
    surface: np.ndarray | None
    wall_time: float
    diagram: object

    @property
    def error(self) -> np.ndarray:
        return np.vstack([self.state[0] - self.reference[0], self.state[2] - self.reference[1]])

    @property
    def velocity_error(self) -> np.ndarray:
        return np.vstack([self.state[1] - self.reference[2], self.state[3] - self.reference[3]])


@dc.dataclass
class MicroRobotTracking:
    """One closed-loop tracking run of the micro-robot along the vessel's centre line (section 3.4)."""

    material: str = "permendur"  # a key of Table 3.3 (MATERIALS)
    controller: ControllerConfig = dc.field(default_factory=AfsmcConfig)
    # Controllers (by name) run with the same settings and overlaid on the figures (Figs 3.3/3.4, 3.9/3.10).
    compare_with: list[str] = dc.field(default_factory=list)
    disturbance: bool = True  # D = (0.01 sin 4πt, 0.01 cos 4πt) m/s²
    gradient_limit: str = "scaling"  # "scaling" (3.4.1) | "per_axis" | "none"
    gradient_bound: float = MRI_GRADIENT_BOUND  # T/m
    observer: bool = True  # False feeds the true state to the controller
    reference: CentrelineReference = dc.field(default_factory=CentrelineReference)
    permittivity_initial_error: float = 0.3  # ε̂(0) = (1 + this) ε
    wall_motion: str = "upper"  # "upper" | "symmetric" (see MicroRobotParameters)
    steady_start: float = 1.0  # s: steady-state metrics are taken after this time
    # "python" (LeafSystems) | "symbolic": AFSMC runs as SymbolicVectorSystems evaluated in C++ (same
    # equations, contact on its loading branch only; drake_smc.microrobot.symbolic); other controllers
    # always run as Python LeafSystems
    implementation: str = "python"

    def validate(self) -> None:
        require_choice("material", self.material, MATERIALS)
        require_choice("implementation", self.implementation, IMPLEMENTATIONS)
        self.controller.validate()
        for name in self.compare_with:
            require_choice("compare_with", name, CONTROLLER_NAMES)
        require_choice("gradient_limit", self.gradient_limit, GRADIENT_LIMIT_MODES)
        require_positive("gradient_bound", self.gradient_bound)
        self.reference.validate()
        require_in_range("permittivity_initial_error", self.permittivity_initial_error, -0.9, 10.0)
        require_choice("wall_motion", self.wall_motion, WALL_MOTIONS)
        require_positive("steady_start", self.steady_start, allow_zero=True)

    def parameters(self) -> MicroRobotParameters:
        return MicroRobotParameters(wall_motion=self.wall_motion).with_material(self.material)

    def diagram_config(self, controller, duration: float, logging_period: float) -> MicroRobotDiagramConfig:
        return MicroRobotDiagramConfig(
            params=self.parameters(),
            controller=controller,
            reference=self.reference,
            duration=duration,
            permittivity_initial_error=self.permittivity_initial_error,
            disturbance=self.disturbance,
            gradient_limit=self.gradient_limit,
            gradient_bound=self.gradient_bound,
            feedback="observer" if self.observer else "true_state",
            logging_period=logging_period,
            # One contact model for every compared run: the symbolic AFSMC has the loading branch only.
            contact_memory=self.implementation != "symbolic",
            implementation="symbolic"
            if self.implementation == "symbolic" and isinstance(controller, AfsmcConfig)
            else "python",
        )

    def _simulate(self, controller, settings: RunSettings) -> _Run:
        cfg = self.diagram_config(controller, settings.duration, settings.logging_period)
        diagram, h = make_micro_robot_diagram(cfg)
        out = simulate(diagram, settings.duration, settings.simulator)
        logs = {k: v.FindLog(out.context) for k, v in h["loggers"].items()}
        t = logs["state"].sample_times()
        est = logs["estimated_state"].data() if "estimated_state" in logs else None
        surf = logs["sliding_surface"].data() if "sliding_surface" in logs else None
        return _Run(
            controller_label(controller),
            t,
            logs["state"].data(),
            logs["reference"].data(),
            est,
            logs["applied_gradient"].data(),
            logs["commanded_gradient"].data(),
            logs["adaptive_state"].data(),
            surf,
            out.wall_time,
            diagram,
        )

    def run(self, settings: RunSettings) -> ExperimentResult:
        self.validate()
        main = self._simulate(self.controller, settings)
        others = [
            self._simulate(CONTROLLER_NAMES[name](), settings) for name in self.compare_with if name != main.label
        ]
        params = self.parameters()
        per_run = [self._metrics(run, params) for run in (main, *others)]
        metrics = dict(per_run[0])
        for other, other_metrics in zip(others, per_run[1:]):
            for k, v in other_metrics.items():
                if not k.startswith("thesis_"):
                    metrics[f"{other.label}_{k}"] = v
        table = self._table([main, *others], per_run)
        logs = {
            "t": main.t,
            "state": main.state,
            "reference": main.reference,
            "applied_gradient": main.applied,
            "commanded_gradient": main.commanded,
            "adaptive_state": main.adaptive,
        }
        if main.estimate is not None:
            logs["estimated_state"] = main.estimate
        if main.surface is not None:
            logs["sliding_surface"] = main.surface
        for other in others:
            logs[f"{other.label}_state"] = other.state
            logs[f"{other.label}_applied_gradient"] = other.applied
        return ExperimentResult(
            metrics=metrics,
            tables=[table],
            logs=logs,
            figures=self._figures(main, others, params),
            diagram=main.diagram,
        )

    # ---- metrics ----------------------------------------------------------------------------
    def _metrics(self, run: _Run, params: MicroRobotParameters) -> dict:
        t = run.t
        e = mean_abs(t, run.error) * 1e6
        u = mean_abs(t, run.applied) * 1e3
        norm = np.linalg.norm(run.applied, axis=0)
        steady = t >= self.steady_start
        m = {
            "controller": run.label,
            "material": self.material,
            "mean_error_x_um": float(e[0]),
            "mean_error_z_um": float(e[1]),
            "mean_gradient_x_mT_per_m": float(u[0]),
            "mean_gradient_z_mT_per_m": float(u[1]),
            "max_gradient_mT_per_m": float(norm.max() * 1e3),
            "max_gradient_x_mT_per_m": float(np.abs(run.applied[0]).max() * 1e3),
            "max_gradient_z_mT_per_m": float(np.abs(run.applied[1]).max() * 1e3),
            "permittivity_true": params.relative_permittivity,
            "permittivity_initial": (1 + self.permittivity_initial_error) * params.relative_permittivity,
            "permittivity_final": float(1.0 / run.adaptive[-1, -1]),
            "wall_time_s": run.wall_time,
        }
        m["permittivity_error_percent"] = 100 * (m["permittivity_final"] / m["permittivity_true"] - 1)
        if steady.sum() > 2:
            es = mean_abs(t, run.error, self.steady_start) * 1e6
            m["steady_mean_error_x_um"], m["steady_mean_error_z_um"] = float(es[0]), float(es[1])
            tv = total_variation_rate(t, run.applied, self.steady_start)
            m["chattering_x_T_per_m_s"], m["chattering_z_T_per_m_s"] = float(tv[0]), float(tv[1])
            uz = run.applied[1, steady] * 1e3
            m["steady_gradient_z_min_mT_per_m"] = float(uz.min())
            m["steady_gradient_z_max_mT_per_m"] = float(uz.max())
        tv_all = total_variation_rate(t, run.applied)
        m["chattering_all_x_T_per_m_s"], m["chattering_all_z_T_per_m_s"] = (
            float(tv_all[0]),
            float(tv_all[1]),
        )
        thesis = THESIS_TABLE_3_2.get(run.label, {}).get(self.material)
        if thesis is not None:
            for k, v in zip(METRIC_KEYS, thesis):
                m[f"thesis_{k}"] = v
        return m

    def _table(self, runs: list[_Run], per_run: list[dict]) -> Table:
        cols = ["controller"]
        for k, unit in zip(("e_x", "e_z", "u_x", "u_z"), ("µm", "µm", "mT/m", "mT/m")):
            cols += [f"mean |{k}| ({unit}) ours", f"mean |{k}| ({unit}) thesis"]
        cols += ["max |u| (mT/m)", "ε̂ final (-)", "chattering u_x after steady_start (T/m/s)"]
        rows = []
        for run, m in zip(runs, per_run):
            row = [_LABELS[run.label]]
            for k in METRIC_KEYS:
                row += [m[k], m.get(f"thesis_{k}", float("nan"))]
            row += [
                m["max_gradient_mT_per_m"],
                m["permittivity_final"],
                m.get("chattering_x_T_per_m_s", float("nan")),
            ]
            rows.append(row)
        return Table(
            name="Table 3.2 (row)" if len(runs) == 1 else "Figs 3.3-3.10",
            title=f"Micro-robot tracking, {MATERIALS[self.material].name}, disturbance "
            f"{'on' if self.disturbance else 'off'}, gradient limit {self.gradient_limit}",
            columns=cols,
            rows=rows,
            notes="Means are time averages over the whole run (transient included); thesis values from "
            "Table 3.2 where it has the material and controller.",
        )

    # ---- figures ------------------------------------------------------------------------------
    def _figures(self, main: _Run, others: list[_Run], params) -> dict:
        from drake_smc.microrobot.model import MicroRobotModel

        model = MicroRobotModel(params)
        runs = [main, *others]
        figs = {}
        # Figs 3.3/3.4: trajectories in the vessel
        fig = Figure(figsize=(8, 4))
        ax = fig.add_subplot()
        xs = np.linspace(min(r.state[0].min() for r in runs), max(r.state[0].max() for r in runs), 200)
        zw = model.centreline(xs)[0] - 0.5 * model.D  # the lower wall
        ax.plot(xs * 1e3, zw * 1e3, color="0.3", label="lower wall")
        ax.plot(xs * 1e3, (zw + model.D) * 1e3, color="0.4", label="upper wall (nominal D)")
        ax.plot(main.reference[0] * 1e3, main.reference[1] * 1e3, "k--", label="reference (centre line)")
        for r in runs:
            ax.plot(r.state[0] * 1e3, r.state[2] * 1e3, label=_LABELS[r.label])
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("z (mm)")
        ax.set_title("Figs 3.3/3.4: reference and actual trajectories")
        ax.legend(fontsize=7)
        figs["fig_3_3_trajectory"] = fig
        # Fig 3.5/3.6: position and velocity errors
        for name, attr, scale, unit in (
            ("fig_3_5_position_error", "error", 1e6, "µm"),
            ("fig_3_6_velocity_error", "velocity_error", 1e3, "mm/s"),
        ):
            fig = Figure(figsize=(8, 5))
            axes = fig.subplots(2, 1, sharex=True)
            for r in runs:
                data = getattr(r, attr)
                for i, axis in enumerate("xz"):
                    axes[i].plot(r.t, data[i] * scale, label=_LABELS[r.label])
                    axes[i].set_ylabel(f"e_{axis} ({unit})")
            axes[1].set_xlabel("t (s)")
            axes[0].legend(fontsize=7)
            fig.suptitle(name.replace("_", " "))
            figs[name] = fig
        # Fig 3.7: ε̂
        fig = Figure(figsize=(7, 3.5))
        ax = fig.add_subplot()
        for r in runs:
            ax.plot(r.t, 1.0 / r.adaptive[-1], label=_LABELS[r.label])
        ax.axhline(params.relative_permittivity, color="k", ls="--", label="true ε")
        ax.set_ylim(0, 3 * params.relative_permittivity)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("ε̂ (-)")
        ax.set_title("Fig 3.7: estimated dielectric constant of blood")
        ax.legend(fontsize=7)
        figs["fig_3_7_permittivity"] = fig
        # Fig 3.8: sliding surfaces
        with_s = [r for r in runs if r.surface is not None]
        if with_s:
            fig = Figure(figsize=(8, 5))
            axes = fig.subplots(2, 1, sharex=True)
            for r in with_s:
                for i in range(2):
                    axes[i].plot(r.t, r.surface[i] * 1e3, label=_LABELS[r.label])
                    axes[i].set_ylabel(f"s_{i + 1} (mm/s)")
            axes[1].set_xlabel("t (s)")
            axes[0].legend(fontsize=7)
            fig.suptitle("Fig 3.8: sliding surfaces (from the estimated state)")
            figs["fig_3_8_sliding_surfaces"] = fig
        # Figs 3.9/3.10: control inputs
        fig = Figure(figsize=(8, 5))
        axes = fig.subplots(2, 1, sharex=True)
        for r in runs:
            for i, axis in enumerate("xz"):
                axes[i].plot(r.t, r.applied[i] * 1e3, lw=0.7, label=_LABELS[r.label])
                axes[i].set_ylabel(f"u_{axis} = ∇B_{axis} (mT/m)")
        # scale to the signals after the reaching phase (the AFSMC's first ms reaches ~600 mT/m)
        for i in range(2):
            late = np.concatenate([r.applied[i, r.t >= min(0.02, 0.5 * r.t[-1])] for r in runs]) * 1e3
            lo, hi = np.percentile(late, [0.5, 99.5]) if late.size else (-1.0, 1.0)
            pad = 0.25 * max(hi - lo, 1.0)
            axes[i].set_ylim(lo - pad, hi + pad)
        axes[1].set_xlabel("t (s)")
        axes[0].legend(fontsize=7)
        fig.suptitle("Figs 3.9/3.10: applied magnetic gradients (axes scaled to t ≥ 20 ms)")
        figs["fig_3_9_control_inputs"] = fig
        return figs


def force_balance_gradient(params: MicroRobotParameters, with_ratio: bool = True) -> float:
    """Vertical gradient balancing the apparent weight (3.4.2), T/m: (ρ - ρ_f) g / (τ_m M) with the
    ferromagnetic ratio of the magnetic force (2.2.19), or (ρ - ρ_f) g / M as (3.4.2) prints it."""
    ratio = params.ferromagnetic_ratio if with_ratio else 1.0
    weight_per_volume = forces.apparent_weight(1.0, params.density, params.blood_density, params.gravity)  # N/m³
    return weight_per_volume / (ratio * params.magnetization)


@dc.dataclass
class MicroRobotSteadyGradient:
    """The steady-state vertical gradient of an AFSMC run against the force balance (3.4.2)."""

    material: str = "permendur"
    steady_start: float = 1.0  # s
    disturbance: bool = True
    gradient_limit: str = "none"

    def validate(self) -> None:
        require_choice("material", self.material, MATERIALS)
        require_positive("steady_start", self.steady_start, allow_zero=True)
        require_choice("gradient_limit", self.gradient_limit, GRADIENT_LIMIT_MODES)

    def run(self, settings: RunSettings) -> ExperimentResult:
        self.validate()
        tracking = MicroRobotTracking(
            material=self.material,
            disturbance=self.disturbance,
            gradient_limit=self.gradient_limit,
            steady_start=self.steady_start,
        )
        run = tracking._simulate(AfsmcConfig(), settings)
        params = tracking.parameters()
        t, uz = run.t, run.applied[1]
        start = min(self.steady_start, 0.5 * t[-1])
        keep = t >= start
        metrics = {
            "material": self.material,
            "steady_start_s": start,
            "steady_gradient_z_mean_mT_per_m": float(time_average(t[keep], uz[keep])[0] * 1e3),
            "steady_gradient_z_min_mT_per_m": float(uz[keep].min() * 1e3),
            "steady_gradient_z_max_mT_per_m": float(uz[keep].max() * 1e3),
            "balance_with_ratio_mT_per_m": force_balance_gradient(params, True) * 1e3,
            "balance_as_printed_mT_per_m": force_balance_gradient(params, False) * 1e3,
            "thesis_balance_as_printed_mT_per_m": 34.23 if self.material == "permendur" else None,
            "thesis_steady_gradient_z_min_mT_per_m": 34.6 if self.material == "permendur" else None,
            "thesis_steady_gradient_z_max_mT_per_m": 35.9 if self.material == "permendur" else None,
        }
        metrics = {k: v for k, v in metrics.items() if v is not None}
        rows = []
        for key, mat in MATERIALS.items():
            p = MicroRobotParameters().with_material(key)
            rows.append(
                [
                    mat.name,
                    force_balance_gradient(p, False) * 1e3,
                    force_balance_gradient(p, True) * 1e3,
                    THESIS_TABLE_3_2["afsmc"][key][3],
                    THESIS_TABLE_3_2["backstepping"][key][3],
                ]
            )
        table = Table(
            name="Eq. (3.4.2)",
            title="Vertical gradient balancing the apparent weight vs the thesis's mean u_z (Table 3.2)",
            columns=[
                "material",
                "(ρ-ρ_f)g/M (mT/m), as (3.4.2) prints",
                "(ρ-ρ_f)g/(τ_m M) (mT/m), with τ_m",
                "Table 3.2 AFSMC mean u_z (mT/m) thesis",
                "Table 3.2 backstepping mean u_z (mT/m) thesis",
            ],
            rows=rows,
            notes=f"Simulated AFSMC steady u_z ({MATERIALS[self.material].name}, t >= {start:g} s): "
            f"{metrics['steady_gradient_z_min_mT_per_m']:.2f} to {metrics['steady_gradient_z_max_mT_per_m']:.2f}"
            f" mT/m, mean {metrics['steady_gradient_z_mean_mT_per_m']:.2f} mT/m; thesis 34.6 to 35.9 mT/m "
            "(Permendur).",
        )
        fig = Figure(figsize=(7, 3.5))
        ax = fig.add_subplot()
        ax.plot(t, uz * 1e3, label="AFSMC u_z")
        ax.axhline(metrics["balance_with_ratio_mT_per_m"], color="k", ls="--", label="(ρ-ρ_f)g/(τ_m M)")
        ax.axhline(
            metrics["balance_as_printed_mT_per_m"],
            color="r",
            ls=":",
            label="(ρ-ρ_f)g/M (3.4.2) as printed",
        )
        ax.set_ylim(
            0.8 * metrics["balance_as_printed_mT_per_m"],
            1.3 * metrics["balance_with_ratio_mT_per_m"],
        )
        ax.set_xlabel("t (s)")
        ax.set_ylabel("u_z (mT/m)")
        ax.legend(fontsize=7)
        ax.set_title("Steady vertical gradient vs force balance (3.4.2)")
        return ExperimentResult(
            metrics=metrics,
            tables=[table],
            logs={"t": t, "applied_gradient": run.applied},
            figures={"steady_gradient": fig},
            diagram=run.diagram,
        )
