"""Compose the closed loop of Fig. 3.1: reference → controller → MRI limit → plant → observer.

``make_micro_robot_diagram(config) -> (diagram, handles)``; ``handles`` names the subsystems and the
loggers (``VectorLogSink``) of the plant state, the estimate, the reference, the commanded and the
applied gradients, the adaptive states and the forces.
"""

import dataclasses as dc
from typing import Any

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, LogVectorOutput, Sine, TrajectorySource

from drake_smc.microrobot.adaptive_smc import AdaptiveSmc, AdaptiveSmcConfig
from drake_smc.microrobot.afsmc import AdaptiveFuzzySmc, AfsmcConfig
from drake_smc.microrobot.backstepping import AdaptiveBackstepping, AdaptiveBacksteppingConfig
from drake_smc.microrobot.gradient_limit import MRI_GRADIENT_BOUND, add_gradient_limit
from drake_smc.microrobot.model import MicroRobotModel
from drake_smc.microrobot.observer import HighGainObserver
from drake_smc.microrobot.parameters import MicroRobotParameters
from drake_smc.microrobot.plant import MicroRobotPlant
from drake_smc.microrobot.reference import CentrelineReference, reference_trajectory
from drake_smc.validation import (
    as_finite_vector,
    require_choice,
    require_in_range,
    require_positive,
)

ControllerConfig = AfsmcConfig | AdaptiveSmcConfig | AdaptiveBacksteppingConfig
CONTROLLER_NAMES = {
    "afsmc": AfsmcConfig,
    "adaptive_smc": AdaptiveSmcConfig,
    "backstepping": AdaptiveBacksteppingConfig,
}
FEEDBACK_MODES = ("observer", "true_state")


def controller_config(spec: str | ControllerConfig) -> ControllerConfig:
    """A controller config from its name ("afsmc" | "adaptive_smc" | "backstepping") or itself."""
    if isinstance(spec, str):
        require_choice("controller", spec, CONTROLLER_NAMES)
        return CONTROLLER_NAMES[spec]()
    if not isinstance(spec, AfsmcConfig | AdaptiveSmcConfig | AdaptiveBacksteppingConfig):
        raise ValueError(
            f"controller: expected one of {sorted(CONTROLLER_NAMES)} or a controller config, got {spec!r}"
        )
    return spec


@dc.dataclass
class ObserverConfig:
    gain: float = 800.0  # L (Table 3.1)
    coefficients: list[float] = dc.field(default_factory=lambda: [-20.0, -20.0, -20.0, -20.0])
    initial_estimate: list[float] = dc.field(default_factory=lambda: [0.001, 0.001, 0.002, 0.001])
    model_based: bool = True


@dc.dataclass
class MicroRobotDiagramConfig:
    params: MicroRobotParameters = dc.field(default_factory=MicroRobotParameters)
    controller: Any = dc.field(default_factory=AfsmcConfig)  # a ControllerConfig or its name
    reference: CentrelineReference = dc.field(default_factory=CentrelineReference)
    duration: float = 5.0  # s, length of the reference trajectory
    initial_state: list[float] = dc.field(default_factory=lambda: [0.001, 0.0, 0.002, 0.0])
    permittivity_initial_error: float = 0.3  # ε̂(0) = (1 + this) ε
    disturbance: bool = True  # D = (A sin ωt, A cos ωt) of section 3.4
    disturbance_amplitude: float = 0.01  # m/s²
    disturbance_frequency: float = 4.0 * np.pi  # rad/s
    gradient_limit: str = "scaling"  # "scaling" (3.4.1) | "per_axis" | "none"
    gradient_bound: float = MRI_GRADIENT_BOUND  # T/m
    feedback: str = "observer"  # "observer" | "true_state"
    observer: ObserverConfig = dc.field(default_factory=ObserverConfig)
    contact_memory: bool = True
    logging_period: float = 1e-3  # s; 0 = every step

    def validate(self) -> None:
        self.params.validate()
        controller_config(self.controller).validate()
        self.reference.validate()
        require_positive("duration", self.duration)
        as_finite_vector("initial_state", self.initial_state, 4)
        require_in_range("permittivity_initial_error", self.permittivity_initial_error, -0.9, 10.0)
        require_positive("disturbance_amplitude", self.disturbance_amplitude, allow_zero=True)
        require_positive("disturbance_frequency", self.disturbance_frequency, allow_zero=True)
        require_choice("gradient_limit", self.gradient_limit, ("scaling", "per_axis", "none"))
        require_positive("gradient_bound", self.gradient_bound)
        require_choice("feedback", self.feedback, FEEDBACK_MODES)
        require_positive("logging_period", self.logging_period, allow_zero=True)


def make_controller(model: MicroRobotModel, spec, theta_initial: float):
    cfg = controller_config(spec)
    if isinstance(cfg, AfsmcConfig):
        return AdaptiveFuzzySmc(model, cfg, theta_initial)
    if isinstance(cfg, AdaptiveSmcConfig):
        return AdaptiveSmc(model, cfg, theta_initial)
    return AdaptiveBackstepping(model, cfg, theta_initial)


def make_micro_robot_diagram(
    config: MicroRobotDiagramConfig | None = None,
) -> tuple[Diagram, dict[str, Any]]:
    cfg = config or MicroRobotDiagramConfig()
    cfg.validate()
    builder = DiagramBuilder()
    plant = builder.AddNamedSystem(
        "plant", MicroRobotPlant(cfg.params, cfg.initial_state, contact_memory=cfg.contact_memory)
    )
    model = plant.model
    # separate model instances: each keeps its own per-time cache
    ctrl_model = model  # shared: plant, controller and observer reuse its per-time cache
    theta0 = 1.0 / ((1.0 + cfg.permittivity_initial_error) * cfg.params.relative_permittivity)
    controller = builder.AddNamedSystem(
        "controller", make_controller(ctrl_model, cfg.controller, theta0)
    )
    traj = reference_trajectory(model, cfg.reference, cfg.duration)
    source = builder.AddNamedSystem("reference", TrajectorySource(traj, output_derivative_order=2))
    demux = builder.AddNamedSystem("reference_split", Demultiplexer([4, 2]))
    builder.Connect(source.get_output_port(), demux.get_input_port())
    builder.Connect(demux.get_output_port(0), controller.GetInputPort("desired_state"))
    builder.Connect(demux.get_output_port(1), controller.GetInputPort("desired_acceleration"))
    applied = add_gradient_limit(
        builder,
        controller.GetOutputPort("magnetic_gradient"),
        cfg.gradient_limit,
        cfg.gradient_bound,
    )
    builder.Connect(applied, plant.get_magnetic_gradient_input_port())
    if cfg.disturbance:
        a, w = cfg.disturbance_amplitude, cfg.disturbance_frequency
        dist = builder.AddNamedSystem("disturbance", Sine([a, a], [w, w], [0.0, np.pi / 2], True))
        builder.Connect(dist.get_output_port(0), plant.get_disturbance_input_port())
    observer = None
    if cfg.feedback == "observer":
        oc = cfg.observer
        observer = builder.AddNamedSystem(
            "observer",
            HighGainObserver(
                model, oc.gain, oc.coefficients, oc.initial_estimate, model_based=oc.model_based
            ),
        )
        builder.Connect(plant.GetOutputPort("position"), observer.GetInputPort("position"))
        builder.Connect(applied, observer.GetInputPort("magnetic_gradient"))
        builder.Connect(
            controller.GetOutputPort("parameter_estimate"),
            observer.GetInputPort("parameter_estimate"),
        )
        builder.Connect(
            observer.GetOutputPort("estimated_state"), controller.GetInputPort("estimated_state")
        )
    else:
        builder.Connect(plant.GetOutputPort("state"), controller.GetInputPort("estimated_state"))
    period = cfg.logging_period
    loggers = {
        "state": LogVectorOutput(plant.GetOutputPort("state"), builder, period),
        "reference": LogVectorOutput(source.get_output_port(), builder, period),
        "commanded_gradient": LogVectorOutput(
            controller.GetOutputPort("magnetic_gradient"), builder, period
        ),
        "applied_gradient": LogVectorOutput(applied, builder, period),
        "adaptive_state": LogVectorOutput(
            controller.GetOutputPort("adaptive_state"), builder, period
        ),
    }
    if observer is not None:
        loggers["estimated_state"] = LogVectorOutput(
            observer.GetOutputPort("estimated_state"), builder, period
        )
    if controller.HasOutputPort("sliding_surface"):
        loggers["sliding_surface"] = LogVectorOutput(
            controller.GetOutputPort("sliding_surface"), builder, period
        )
    for name, logger in loggers.items():
        logger.set_name(f"log_{name}")
    diagram = builder.Build()
    diagram.set_name("micro_robot_closed_loop")
    handles = {
        "plant": plant,
        "controller": controller,
        "observer": observer,
        "loggers": loggers,
        "model": model,
        "trajectory": traj,
    }
    return diagram, handles
