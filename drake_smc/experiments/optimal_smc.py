"""Chapter 6 experiments: optimal SMC Examples 1-2 (§6.6, Tables 6.1-6.3, Figs 6.1-6.4) and the
micro-robot tracking case study (§6.7, Table 6.5)."""

import dataclasses as dc
import itertools
import math

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from drake_smc.experiments.base import ExperimentResult, RunSettings, Table
from drake_smc.optimal.comparison import (
    BoundaryLayerSlidingModeController,
    HjbOptimalController,
    hjb_value_example1,
)
from drake_smc.optimal.controller import OptimalSlidingModeController
from drake_smc.optimal.cost import RunningCost, state_cost
from drake_smc.optimal.examples_systems import (
    AddSinusoidalDisturbance,
    Example1Plant,
    Example2Plant,
    example1_drift,
    example2_drift,
)
from drake_smc.optimal.tracking import (
    TrackingDesign,
    TrackingModelParameters,
    initialize_tracking_context,
    make_tracking_diagram,
)
from drake_smc.simulation import SimulationDiverged, simulate
from drake_smc.validation import as_finite_vector, require_choice, require_positive

# "hjb": the positive-definite HJB solution; "hjb_as_printed": (6.6.23) literally (wrong root for
# x < 0, see drake_smc.optimal.comparison). Both are Example 1 only.
CONTROLLERS = ("smc", "optimal_smc", "hjb", "hjb_as_printed")
CONTROLLER_LABELS = {
    "smc": "SMC",
    "optimal_smc": "Optimal SMC",
    "hjb": "HJB",
    "hjb_as_printed": "HJB (6.6.23 as printed)",
}
_HJB = ("hjb", "hjb_as_printed")
DIVERGENCE_BOUND = 1e3  # any |state| (x, φ, w, J) beyond this ends a run as diverged


@dc.dataclass
class Disturbance:
    """``ζ(t) = a sin(ω t) + b cos(ω t)`` (the cases of Tables 6.1-6.3)."""

    a: float = 0.0
    b: float = 0.0
    omega: float = 4.0 * math.pi  # rad/s

    def label(self) -> str:
        w = "4πt" if math.isclose(self.omega, 4 * math.pi) else ("t" if self.omega == 1.0 else f"{self.omega:g}t")
        parts = []
        if self.a:
            parts.append(f"{self.a:g} sin({w})")
        if self.b:
            parts.append(f"{self.b:g} cos({w})")
        return "ζ = " + (" + ".join(parts) if parts else "0")


@dc.dataclass
class ExampleDesign:
    """Parameters of one §6.6 example (defaults: Example 1's values from the text after (6.6.23))."""

    x0: list[float] = dc.field(default_factory=lambda: [0.1])
    # optimal SMC (6.3.3)-(6.3.26)
    c: list[float] = dc.field(default_factory=list)
    M: float = 5.0
    epsilon: float = 0.1
    w0: list[float] = dc.field(default_factory=lambda: [10.0, 12.0])
    # conventional SMC (6.6.17)/(6.6.32)
    smc_k: float = 5.0
    smc_epsilon: float = 0.1
    smc_lambda: list[float] = dc.field(default_factory=list)


def example_design(example: int) -> ExampleDesign:
    """The thesis's parameters: Example 1 (after 6.6.23) or Example 2 (after 6.6.32)."""
    if example == 1:
        return ExampleDesign()
    if example == 2:
        return ExampleDesign(
            x0=[0.01, 0.0],
            c=[10.0],
            M=1.0,
            epsilon=0.01,
            w0=[20.0, 3.0, 5.75],
            smc_k=1.0,
            smc_epsilon=0.01,
            smc_lambda=[10.0],
        )
    raise ValueError(f"example must be 1 or 2, got {example}")


def _controller(example: int, name: str, design: ExampleDesign):
    drift = example1_drift if example == 1 else example2_drift
    if name == "optimal_smc":
        return OptimalSlidingModeController(
            c=design.c, M=design.M, epsilon=design.epsilon, f=drift, L=state_cost, w0=design.w0
        )
    if name == "smc":
        return BoundaryLayerSlidingModeController(
            lam=design.smc_lambda, k=design.smc_k, epsilon=design.smc_epsilon, f=drift
        )
    return HjbOptimalController(as_printed=(name == "hjb_as_printed"))


def make_example_diagram(
    example: int,
    controller: str,
    disturbance: Disturbance,
    design: ExampleDesign,
    logging_period: float | None = None,
) -> tuple[Diagram, dict]:
    """Plant (6.6.1)/(6.6.26) + ζ source + one controller + the in-diagram cost [J_1, J_2].

    With ``logging_period`` (s) also loggers of state, control, ζ (and the critic's outputs), in
    ``handles["loggers"]``.
    """
    require_choice("controller", controller, CONTROLLERS)
    if controller in _HJB and example != 1:
        raise ValueError(f"controller {controller!r} (6.6.23) exists for example 1 only")
    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("plant", Example1Plant(design.x0[0]) if example == 1 else Example2Plant(design.x0))
    zeta = AddSinusoidalDisturbance(builder, disturbance.a, disturbance.b, disturbance.omega)
    ctrl = builder.AddNamedSystem("controller", _controller(example, controller, design))
    cost = builder.AddNamedSystem("cost", RunningCost(len(design.x0), 1))
    builder.Connect(plant.get_output_port(), ctrl.get_input_port())
    builder.Connect(ctrl.GetOutputPort("control"), plant.GetInputPort("actuation"))
    builder.Connect(zeta, plant.GetInputPort("disturbance"))
    builder.Connect(plant.get_output_port(), cost.GetInputPort("state"))
    builder.Connect(ctrl.GetOutputPort("control"), cost.GetInputPort("control"))
    handles: dict = {"plant": plant, "controller": ctrl, "cost": cost, "loggers": {}}
    if logging_period is not None:
        ports = {"state": plant.get_output_port(), "control": ctrl.GetOutputPort("control"), "disturbance": zeta}
        if isinstance(ctrl, OptimalSlidingModeController):
            for name in ("critic_state", "critic_value", "sliding_surface"):
                ports[name] = ctrl.GetOutputPort(name)
        for name, port in ports.items():
            logger = LogVectorOutput(port, builder, logging_period)
            logger.set_name(f"{name}_logger")
            handles["loggers"][name] = logger
    diagram = builder.Build()
    diagram.set_name(f"example{example}_{controller}")
    return diagram, handles


def initialize_example_context(diagram: Diagram, handles: dict, x0: np.ndarray):
    """Default context with the plant at x(0) and, for the optimal SMC, φ(0) of Theorem 6.3.1."""
    ctx = diagram.CreateDefaultContext()
    plant = handles["plant"]
    plant.GetMyMutableContextFromRoot(ctx).SetContinuousState(np.asarray(x0, dtype=float))
    ctrl = handles["controller"]
    if isinstance(ctrl, OptimalSlidingModeController):
        ctrl.SetInitialState(ctrl.GetMyMutableContextFromRoot(ctx), x0)
    return ctx


# Thesis values, per example and disturbance (a, b, ω): {controller: (J1, J2)}; valid for the
# thesis's initial state and gains (Example 1: x(0) = 0.1; Example 2: x(0) = (0.01, 0)) over 10 s.
_W1 = 4.0 * math.pi
THESIS_J = {
    1: {
        (0.0, 0.0, _W1): {"smc": (41.7678, 0.0260), "optimal_smc": (1.7364, 0.1929), "hjb": (0.7236, 0.3652)},
        (0.01, 0.0, _W1): {"smc": (41.8784, 0.0263), "optimal_smc": (1.8497, 0.2074), "hjb": (0.9196, 0.4636)},
        (0.0, 0.01, _W1): {"smc": (41.9140, 0.0265), "optimal_smc": (1.9202, 0.2138), "hjb": (0.9455, 0.4766)},
        (0.1, 0.0, _W1): {"smc": (49.0422, 0.0278), "optimal_smc": (2.6011, 0.2910), "hjb": (1.5147, 0.7628)},
        (0.0, 0.1, _W1): {"smc": (47.4824, 0.0271), "optimal_smc": (2.5052, 0.2666), "hjb": (1.4328, 0.7208)},
    },
    2: {
        (0.01, 0.02, 1.0): {"smc": (13.0684, 0.0274), "optimal_smc": (7.6162, 0.0571)},
        (0.02, 0.01, 1.0): {"smc": (13.0055, 0.0280), "optimal_smc": (7.6265, 0.0598)},
        (0.0, 0.01, 1.0): {"smc": (12.8628, 0.0281), "optimal_smc": (7.5374, 0.0603)},
        (0.01, 0.0, 1.0): {"smc": (12.6294, 0.0246), "optimal_smc": (7.3033, 0.0595)},
        (0.02, 0.02, 1.0): {"smc": (13.2034, 0.0273), "optimal_smc": (7.7225, 0.0569)},
    },
}
# The thesis's "Average" rows (Table 6.1/6.2 and 6.3), as printed.
THESIS_AVERAGE = {
    1: {"smc": (44.4170, 0.0267), "optimal_smc": (2.1225, 0.2343), "hjb": (1.10724, 0.5578)},
    2: {"smc": (12.9539, 0.0271), "optimal_smc": (7.5612, 0.0587)},
}


def thesis_cases(example: int) -> list[Disturbance]:
    return [Disturbance(a, b, w) for (a, b, w) in THESIS_J[example]]


def _thesis_lookup(example: int, d: Disturbance) -> dict | None:
    for (a, b, w), vals in THESIS_J[example].items():
        if math.isclose(a, d.a) and math.isclose(b, d.b) and math.isclose(w, d.omega):
            return vals
    return None


@dc.dataclass
class OptimalSmcExample:
    """§6.6 Example 1 (Tables 6.1, 6.2; Figs 6.1, 6.2) or Example 2 (Table 6.3; Figs 6.3, 6.4).

    Every controller is run on every disturbance case for ``duration`` seconds; J_1 and J_2 are
    integrated inside the diagram. Figures show the case ``figure_case``.
    """

    example: int = 1
    # empty: every design of the example (1: smc, optimal_smc, hjb, hjb_as_printed; 2: smc, optimal_smc)
    controllers: list[str] = dc.field(default_factory=list)
    # empty: the five cases of the thesis's table for this example
    disturbances: list[Disturbance] = dc.field(default_factory=list)
    # empty: the thesis's x(0) (Example 1: 0.1; Example 2: (0.01, 0))
    x0: list[float] = dc.field(default_factory=list)
    figure_case: int = 0

    def design(self) -> ExampleDesign:
        d = example_design(self.example)
        if self.x0:
            d = dc.replace(d, x0=list(self.x0))
        return d

    def controller_names(self) -> list[str]:
        if self.controllers:
            return list(self.controllers)
        return list(CONTROLLERS) if self.example == 1 else ["smc", "optimal_smc"]

    def cases(self) -> list[Disturbance]:
        return list(self.disturbances) if self.disturbances else thesis_cases(self.example)

    def validate(self) -> None:
        if self.example not in (1, 2):
            raise ValueError(f"experiment.example must be 1 or 2, got {self.example}")
        for c in self.controllers:
            require_choice("experiment.controllers", c, CONTROLLERS)
        for c in self.controllers:
            if c in _HJB and self.example != 1:
                raise ValueError(f"experiment.controllers: {c!r} (6.6.23) exists for example 1 only")
        n = 1 if self.example == 1 else 2
        if self.x0:
            as_finite_vector("experiment.x0", self.x0, n)
        for i, d in enumerate(self.disturbances):
            as_finite_vector(f"experiment.disturbances[{i}]", [d.a, d.b, d.omega])
            require_positive(f"experiment.disturbances[{i}].omega", d.omega)
        if not (0 <= self.figure_case < len(self.cases())):
            raise ValueError(f"experiment.figure_case must be in [0, {len(self.cases()) - 1}], got {self.figure_case}")

    def run(self, settings: RunSettings) -> ExperimentResult:
        self.validate()
        controllers = self.controller_names()
        design = self.design()
        cases = self.cases()
        run_cases = list(range(len(cases)))
        if settings.quick:  # smoke runs: just the figure case
            run_cases = [self.figure_case]
        thesis_x0 = example_design(self.example).x0
        compare = np.allclose(design.x0, thesis_x0) and math.isclose(settings.duration, 10.0)
        J: dict[tuple[int, str], np.ndarray] = {}
        metrics: dict = {"duration_s": settings.duration, "x0": list(design.x0)}
        logs: dict[str, np.ndarray] = {}
        diagram = None
        for i in run_cases:
            for ctrl_name in controllers:
                period = settings.logging_period if i == self.figure_case else None
                diagram, handles = make_example_diagram(self.example, ctrl_name, cases[i], design, period)
                ctx = initialize_example_context(diagram, handles, design.x0)
                key = f"case{i}_{ctrl_name}"
                cost = handles["cost"]
                try:
                    out = simulate(
                        diagram, settings.duration, settings.simulator, context=ctx, state_bound=DIVERGENCE_BOUND
                    )
                    J[(i, ctrl_name)] = cost.GetOutputPort("cost").Eval(cost.GetMyContextFromRoot(ctx)).copy()
                    metrics[f"wall_time_s_{key}"] = out.wall_time
                    metrics[f"diverged_at_s_{key}"] = None
                except SimulationDiverged as err:
                    # the as-printed HJB law (6.6.23) escapes for x < 0: report when, and J = inf
                    J[(i, ctrl_name)] = np.array([math.inf, math.inf])
                    metrics[f"diverged_at_s_{key}"] = float(err.time)
                x_final = handles["plant"].get_output_port().Eval(handles["plant"].GetMyContextFromRoot(ctx))
                metrics[f"J1_{key}"] = float(J[(i, ctrl_name)][0])
                metrics[f"J2_{key}"] = float(J[(i, ctrl_name)][1])
                metrics[f"final_abs_x1_{key}"] = float(abs(x_final[0]))
                thesis = _thesis_lookup(self.example, cases[i]) if compare else None
                tkey = _thesis_key(ctrl_name)
                if thesis and tkey in thesis:
                    metrics[f"thesis_J1_{key}"], metrics[f"thesis_J2_{key}"] = thesis[tkey]
                if ctrl_name == "hjb" and cases[i].a == 0.0 and cases[i].b == 0.0 and design.x0[0] != 0:
                    # (6.6.22): J over [0, T] + J*(x(T)) = J*(x(0)) when ζ = 0
                    jstar0 = hjb_value_example1(design.x0[0])
                    tail = hjb_value_example1(float(x_final[0]))
                    metrics["hjb_value_function_J_star_x0"] = jstar0
                    metrics["hjb_value_identity_relative_error"] = abs(J[(i, ctrl_name)][0] + tail - jstar0) / jstar0
                if handles["loggers"]:
                    for name, logger in handles["loggers"].items():
                        log = logger.FindLog(ctx)
                        logs[f"t_{ctrl_name}_{name}"] = log.sample_times().copy()
                        logs[f"{name}_{ctrl_name}"] = log.data().copy()
        _ordering_metrics(metrics, J, run_cases, controllers)
        # The thesis's averages are over its own five cases: comparable only when we ran exactly those.
        thesis_averages = compare and len(run_cases) == len(THESIS_J[self.example]) and not self.disturbances
        tables = _example_tables(
            self.example, cases, run_cases, controllers, J, compare, thesis_averages, settings.duration
        )
        for ctrl_name in controllers:
            for k, idx in (("J1", 0), ("J2", 1)):
                vals = [J[(i, ctrl_name)][idx] for i in run_cases]
                metrics[f"{k}_average_{ctrl_name}"] = float(np.mean(vals))
                if thesis_averages:
                    metrics[f"thesis_{k}_average_{ctrl_name}"] = THESIS_AVERAGE[self.example][_thesis_key(ctrl_name)][
                        idx
                    ]
        diverged = {c: metrics.get(f"diverged_at_s_case{self.figure_case}_{c}") for c in controllers}
        figures = _example_figures(self.example, logs, controllers, cases[self.figure_case], diverged)
        return ExperimentResult(metrics=metrics, tables=tables, logs=logs, figures=figures, diagram=diagram)


def _ordering_metrics(metrics: dict, J: dict, run_cases: list[int], controllers: list[str]) -> None:
    """The orderings the thesis claims (text after Tables 6.1-6.2 and 6.3), checked per case:
    J_1 ascending HJB, optimal SMC, SMC; J_2 ascending SMC, optimal SMC, HJB."""
    j1_order = [c for c in ("hjb", "optimal_smc", "smc") if c in controllers]
    j2_order = [c for c in ("smc", "optimal_smc", "hjb") if c in controllers]
    # (the as-printed HJB law is reported separately; the claim is about the optimal HJB control)
    if len(j1_order) < 2:
        return
    ok1 = all(J[(i, a)][0] < J[(i, b)][0] for i in run_cases for a, b in itertools.pairwise(j1_order))
    ok2 = all(J[(i, a)][1] < J[(i, b)][1] for i in run_cases for a, b in itertools.pairwise(j2_order))
    metrics["J1_ascending_order"] = " < ".join(j1_order)
    metrics["J1_order_holds_all_cases"] = bool(ok1)
    metrics["J2_ascending_order"] = " < ".join(j2_order)
    metrics["J2_order_holds_all_cases"] = bool(ok2)


def _thesis_key(controller: str) -> str:
    """The thesis's column for a controller: both HJB laws share its one "HJB" column."""
    return "hjb" if controller in _HJB else controller


def _example_tables(example, cases, run_cases, controllers, J, compare, thesis_averages, duration) -> list[Table]:
    def thesis_val(i, c, k):
        vals = _thesis_lookup(example, cases[i]) if compare else None
        c = _thesis_key(c)
        return vals[c][k] if vals and c in vals else float("nan")

    def thesis_average(c, k):
        return THESIS_AVERAGE[example][_thesis_key(c)][k] if thesis_averages else float("nan")

    note = (
        f"Ours: J integrated inside the diagram over [0, {duration:g}] s. Thesis values apply to the "
        "thesis's x(0) over 10 s (otherwise n/a). See docs/thesis_notes.md (optimal SMC) for why they differ."
    )
    if example == 1:
        out = []
        for name, k, sym_ in (("Table 6.1", 0, "J1"), ("Table 6.2", 1, "J2")):
            cols = ["Case"]
            for c in controllers:
                cols += [f"{CONTROLLER_LABELS[c]} {sym_} ours", f"{CONTROLLER_LABELS[c]} {sym_} thesis"]
            rows = []
            for i in run_cases:
                row = [cases[i].label()]
                for c in controllers:
                    row += [float(J[(i, c)][k]), thesis_val(i, c, k)]
                rows.append(row)
            avg = ["Average"]
            for c in controllers:
                avg += [float(np.mean([J[(i, c)][k] for i in run_cases])), thesis_average(c, k)]
            rows.append(avg)
            title = f"{sym_} (dimensionless cost) for the three controls, Example 1"
            out.append(Table(name=name, title=title, columns=cols, rows=rows, notes=note))
        return out
    cols = ["Case"]
    for c in controllers:
        for sym_ in ("J1", "J2"):
            cols += [f"{CONTROLLER_LABELS[c]} {sym_} ours", f"{CONTROLLER_LABELS[c]} {sym_} thesis"]
    rows = []
    for i in run_cases:
        row = [cases[i].label()]
        for c in controllers:
            for k in (0, 1):
                row += [float(J[(i, c)][k]), thesis_val(i, c, k)]
        rows.append(row)
    avg = ["Average"]
    for c in controllers:
        for k in (0, 1):
            avg += [float(np.mean([J[(i, c)][k] for i in run_cases])), thesis_average(c, k)]
    rows.append(avg)
    return [
        Table(name="Table 6.3", title="J1 and J2 for the two controls, Example 2", columns=cols, rows=rows, notes=note)
    ]


def _example_figures(example: int, logs: dict, controllers: list[str], case: Disturbance, diverged: dict) -> dict:
    from matplotlib.figure import Figure

    figs = {}
    names = ("fig_6_1_states", "fig_6_2_controls") if example == 1 else ("fig_6_3_states", "fig_6_4_controls")
    n = 1 if example == 1 else 2
    fig = Figure(figsize=(8, 3.2 * n))
    axes = [fig.add_subplot(n, 1, k + 1) for k in range(n)]
    bounded = [0.0] * n
    for c in controllers:
        if f"state_{c}" not in logs:
            continue
        t = logs[f"t_{c}_state"]
        label = CONTROLLER_LABELS[c]
        if diverged.get(c) is not None:
            label += f" (diverges, |x| > {DIVERGENCE_BOUND:g} at t = {diverged[c]:.2f} s)"
        for k in range(n):
            axes[k].plot(t, logs[f"state_{c}"][k], label=label)
            if diverged.get(c) is None and logs[f"state_{c}"][k].size:
                bounded[k] = max(bounded[k], float(np.max(np.abs(logs[f"state_{c}"][k]))))
    if any(v is not None for v in diverged.values()):
        for ax, b in zip(axes, bounded):
            if b > 0:
                ax.set_ylim(-1.5 * b, 1.5 * b)  # keep the bounded responses readable
    labels = ["state x"] if n == 1 else ["position x1 (rad)", "velocity x2 (rad/s)"]
    for ax, lab in zip(axes, labels):
        ax.set_ylabel(lab)
        ax.grid(True)
        ax.legend()
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title(f"Example {example}: evolution of states, {case.label()}")
    fig.tight_layout()
    figs[names[0]] = fig

    # full view, then a zoom on the steady part (t >= 1 s), as the thesis's zoomed panels
    fig = Figure(figsize=(8, 6))
    ax, zoom = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    ubound, steady = 0.0, 0.0
    for c in controllers:
        if f"control_{c}" not in logs:
            continue
        t, u = logs[f"t_{c}_control"], logs[f"control_{c}"][0]
        for a in (ax, zoom):
            a.plot(t, u, label=CONTROLLER_LABELS[c])
        if diverged.get(c) is None and u.size:
            ubound = max(ubound, float(np.max(np.abs(u))))
            late = t >= min(1.0, 0.5 * t[-1])
            if np.any(late):
                steady = max(steady, float(np.max(np.abs(u[late]))))
    if any(v is not None for v in diverged.values()) and ubound > 0:
        ax.set_ylim(-1.5 * ubound, 1.5 * ubound)
    if steady > 0:
        zoom.set_ylim(-1.5 * steady, 1.5 * steady)
    first = controllers[0]
    if f"disturbance_{first}" in logs:
        for a in (ax, zoom):
            a.plot(logs[f"t_{first}_disturbance"], -logs[f"disturbance_{first}"][0], "k:", label="-ζ")
    ylabel = "control input u" if example == 1 else "control input u (rad/s²)"
    for a in (ax, zoom):
        a.set_ylabel(ylabel)
        a.grid(True)
    zoom.set_xlabel("time (s)")
    zoom.set_title("zoom: after the transient")
    ax.legend()
    ax.set_title(f"Example {example}: control inputs, {case.label()}")
    fig.tight_layout()
    figs[names[1]] = fig

    if "critic_state_optimal_smc" in logs:
        fig = Figure(figsize=(8, 5))
        ax1, ax2 = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
        t = logs["t_optimal_smc_critic_state"]
        z = logs["critic_state_optimal_smc"]
        for k in range(1, z.shape[0]):
            ax1.plot(t, z[k], label=f"w{k}")
        ax1.set_ylabel("critic weights w")
        ax1.legend()
        ax1.grid(True)
        tv = logs["t_optimal_smc_critic_value"]
        ax2.plot(tv, logs["critic_value_optimal_smc"][0], label="V = h(w, x̄)")
        ax2.set_ylabel("critic value V")
        ax2.set_xlabel("time (s)")
        ax2.grid(True)
        ax1.set_title(f"Example {example}: optimal SMC critic, {case.label()}")
        fig.tight_layout()
        figs[f"example{example}_critic"] = fig
    return figs


# ---------------------------------------------------------------------------------------------
# §6.7: tracking case study on the simplified micro-robot model
# ---------------------------------------------------------------------------------------------
@dc.dataclass
class OptimalSmcTracking:
    """§6.7.3: optimal SMC tracking of x_d = 0.01 sin(5.5t/2), z_d = 0.01 cos(5.5t/2) on the
    simplified micro-robot model (6.7.7)-(6.7.9); the figures of Table 6.5."""

    model: TrackingModelParameters = dc.field(default_factory=TrackingModelParameters)
    design: TrackingDesign = dc.field(default_factory=TrackingDesign)
    # window at the end of the run over which the "final" errors are taken, s
    final_window: float = 1.0
    gradient_limit_mT_per_m: float = 80.0  # the MRI bound quoted in §6.7.4 (checked, not imposed)

    def validate(self) -> None:
        self.model.validate()
        self.design.validate()
        require_positive("experiment.final_window", self.final_window)
        require_positive("experiment.gradient_limit_mT_per_m", self.gradient_limit_mT_per_m)

    def run(self, settings: RunSettings) -> ExperimentResult:
        self.validate()
        diagram, h = make_tracking_diagram(self.model, self.design, settings.logging_period)
        ctx = initialize_tracking_context(diagram, h, self.design)
        out = simulate(diagram, settings.duration, settings.simulator, context=ctx)
        logs: dict[str, np.ndarray] = {}
        for name, logger in h["loggers"].items():
            log = logger.FindLog(ctx)
            logs[name] = log.data().copy()
            logs.setdefault("t", log.sample_times().copy())
        t = logs["t"]
        e = logs["state"] - logs["desired_state"]
        window = t >= t[-1] - min(self.final_window, 0.5 * t[-1])
        u_mT = logs["magnetic_gradient"] * 1e3
        k = h["coefficients"]
        J = [c.GetOutputPort("cost").Eval(c.GetMyContextFromRoot(ctx)) for c in h["costs"]]
        metrics = {
            "duration_s": settings.duration,
            "wall_time_s": out.wall_time,
            "realtime_factor": out.realtime_factor,
            "final_abs_error_x_um": float(np.max(np.abs(e[0, window])) * 1e6),
            "final_abs_error_z_um": float(np.max(np.abs(e[2, window])) * 1e6),
            "initial_abs_error_x_um": float(abs(e[0, 0]) * 1e6),
            "initial_abs_error_z_um": float(abs(e[2, 0]) * 1e6),
            "max_abs_gradient_x_mT_per_m": float(np.max(np.abs(u_mT[0]))),
            "max_abs_gradient_z_mT_per_m": float(np.max(np.abs(u_mT[1]))),
            "gradient_within_limit": bool(np.max(np.abs(u_mT)) <= self.gradient_limit_mT_per_m),
            "initial_abs_error_control_x_m_per_s2": float(abs(logs["error_control"][0, 0])),
            "initial_abs_error_control_z_m_per_s2": float(abs(logs["error_control"][1, 0])),
            "final_abs_error_control_x_m_per_s2": float(np.max(np.abs(logs["error_control"][0, window]))),
            "final_abs_error_control_z_m_per_s2": float(np.max(np.abs(logs["error_control"][1, window]))),
            "max_abs_sliding_surface_x": float(np.max(np.abs(logs["sliding_surface_x"]))),
            "max_abs_sliding_surface_z": float(np.max(np.abs(logs["sliding_surface_z"]))),
            "J_e1": float(J[0][0]),
            "J_e2": float(J[1][0]),
            "a1_per_s": k.a1,
            "a2_per_m": k.a2,
            "a4_m_per_s2_per_T_per_m": k.a4,
            "b1_per_s": k.b1,
            "b2_per_m": k.b2,
            "b4_m_per_s2_per_T_per_m": k.b4,
            "apparent_gravity_m_per_s2": k.apparent_gravity,
            "thesis_max_abs_gradient_bound_mT_per_m": 80.0,
        }
        table = Table(
            name="Table 6.5",
            title="Details of the simulation study (optimal SMC tracking, simplified micro-robot model)",
            columns=["Quantity", "x axis (S1)", "z axis (S2)", "Thesis"],
            rows=[
                [
                    "initial abs. position error (µm)",
                    metrics["initial_abs_error_x_um"],
                    metrics["initial_abs_error_z_um"],
                    "-",
                ],
                [
                    f"max abs. position error, last {self.final_window:g} s (µm)",
                    metrics["final_abs_error_x_um"],
                    metrics["final_abs_error_z_um"],
                    "converges (plots only)",
                ],
                [
                    "max abs. gradient (mT/m)",
                    metrics["max_abs_gradient_x_mT_per_m"],
                    metrics["max_abs_gradient_z_mT_per_m"],
                    "< 80",
                ],
                [
                    f"max abs. ū_e, last {self.final_window:g} s (m/s²)",
                    metrics["final_abs_error_control_x_m_per_s2"],
                    metrics["final_abs_error_control_z_m_per_s2"],
                    "→ 0",
                ],
                ["max abs. s (m/s)", metrics["max_abs_sliding_surface_x"], metrics["max_abs_sliding_surface_z"], "-"],
                ["J_e over the run", metrics["J_e1"], metrics["J_e2"], "-"],
            ],
            notes="The thesis's Table 6.5 is a set of plots; the figures here reproduce them. "
            "Model coefficients derived in docs/optimal_smc_tracking_model.md.",
        )
        figures = _tracking_figures(logs)
        return ExperimentResult(metrics=metrics, tables=[table], logs=logs, figures=figures, diagram=diagram)


def _tracking_figures(logs: dict) -> dict:
    from matplotlib.figure import Figure

    t = logs["t"]
    x, xd = logs["state"], logs["desired_state"]
    figs = {}

    def single(name, title, ylabel, series):
        fig = Figure(figsize=(8, 3.5))
        ax = fig.add_subplot(1, 1, 1)
        for y, label, style in series:
            ax.plot(t if len(y) == len(t) else y[0], y if len(y) == len(t) else y[1], style, label=label)
        ax.set_title(title)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(ylabel)
        ax.grid(True)
        ax.legend()
        fig.tight_layout()
        figs[name] = fig

    single(
        "fig_6_5a_position_x",
        "Position trajectories along x-axis",
        "x (mm)",
        [(x[0] * 1e3, "robot", "-"), (xd[0] * 1e3, "reference x_d", "--")],
    )
    single(
        "fig_6_5b_position_z",
        "Position trajectories along z-axis",
        "z (mm)",
        [(x[2] * 1e3, "robot", "-"), (xd[2] * 1e3, "reference z_d", "--")],
    )
    fig = Figure(figsize=(5, 5))
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(x[0] * 1e3, x[2] * 1e3, label="robot")
    ax.plot(xd[0] * 1e3, xd[2] * 1e3, "--", label="reference")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    ax.set_title("The X-Z trajectory")
    ax.set_aspect("equal")
    ax.grid(True)
    ax.legend()
    fig.tight_layout()
    figs["fig_6_5c_xz_trajectory"] = fig
    single(
        "fig_6_5d_sliding_surfaces",
        "The sliding surfaces",
        "s (m/s)",
        [(logs["sliding_surface_x"][0], "s_1", "-"), (logs["sliding_surface_z"][0], "s_2", "-")],
    )
    single(
        "fig_6_5e_gradient_x",
        "Control input along x-direction",
        "∇B_x (mT/m)",
        [(logs["magnetic_gradient"][0] * 1e3, "u_1", "-")],
    )
    single(
        "fig_6_5f_gradient_z",
        "Control input along z-direction",
        "∇B_z (mT/m)",
        [(logs["magnetic_gradient"][1] * 1e3, "u_2", "-")],
    )
    single("fig_6_5g_error_control_x", "Plot of ū_e1", "ū_e1 (m/s²)", [(logs["error_control"][0], "ū_e1", "-")])
    single("fig_6_5h_error_control_z", "Plot of ū_e2", "ū_e2 (m/s²)", [(logs["error_control"][1], "ū_e2", "-")])
    return figs
