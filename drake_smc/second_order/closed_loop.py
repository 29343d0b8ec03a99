"""Compose plant + regulator (+ optional zero-order hold for a sampled controller) + loggers."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import Context, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LogVectorOutput, VectorLogSink, ZeroOrderHold

from drake_smc.second_order.plant import SecondOrderPlant
from drake_smc.validation import as_finite_vector, require_positive


@dataclass
class ClosedLoop:
    diagram: Diagram
    plant: SecondOrderPlant
    controller: LeafSystem
    state_log: VectorLogSink
    actuation_log: VectorLogSink  # the u the plant received (after the hold, if any)
    sliding_log: VectorLogSink

    def initial_context(self, x0) -> Context:
        """A fresh root context with the plant state set to ``x0 = [x1(0), x2(0)]``."""
        x0 = as_finite_vector("x0", x0, 2)
        context = self.diagram.CreateDefaultContext()
        self.plant.set_initial_state(self.plant.GetMyMutableContextFromRoot(context), x0)
        return context

    def logs(self, context: Context) -> dict[str, np.ndarray]:
        """Logged arrays: ``t`` (N,), ``state`` (2, N), ``actuation`` (1, M) with ``t_actuation``,
        ``sliding_variable`` with ``t_sliding_variable``."""
        xs = self.state_log.FindLog(context)
        us = self.actuation_log.FindLog(context)
        ss = self.sliding_log.FindLog(context)
        return {
            "t": xs.sample_times().copy(),
            "state": xs.data().copy(),
            "t_actuation": us.sample_times().copy(),
            "actuation": us.data().copy(),
            "t_sliding_variable": ss.sample_times().copy(),
            "sliding_variable": ss.data().copy(),
        }


def make_closed_loop(
    plant: SecondOrderPlant,
    controller: LeafSystem,
    *,
    control_period: float = 0.0,
    logging_period: float = 0.0,
    name: str = "second_order_loop",
) -> ClosedLoop:
    """Wire ``controller.actuation → [ZeroOrderHold(control_period)] → plant.actuation`` and
    ``plant.state → controller.estimated_state``; log state, applied u and s.

    ``control_period > 0`` samples the controller (a digital implementation; the chattering of a
    ``sgn`` law then has a definite switching period), ``0`` keeps it continuous.
    """
    require_positive("control_period (s)", control_period, allow_zero=True)
    require_positive("logging_period (s)", logging_period, allow_zero=True)
    builder = DiagramBuilder()
    builder.AddNamedSystem("plant", plant)
    builder.AddNamedSystem("controller", controller)
    builder.Connect(plant.GetOutputPort("state"), controller.GetInputPort("estimated_state"))
    u_port = controller.GetOutputPort("actuation")
    if control_period > 0:
        hold = builder.AddNamedSystem("zero_order_hold", ZeroOrderHold(control_period, 1))
        builder.Connect(u_port, hold.get_input_port())
        u_port = hold.get_output_port()
    builder.Connect(u_port, plant.GetInputPort("actuation"))
    state_log = LogVectorOutput(plant.GetOutputPort("state"), builder, logging_period)
    state_log.set_name("state_logger")
    actuation_log = LogVectorOutput(u_port, builder, logging_period)
    actuation_log.set_name("actuation_logger")
    s_port = controller.GetOutputPort("sliding_variable")
    sliding_log = LogVectorOutput(s_port, builder, logging_period)
    sliding_log.set_name("sliding_variable_logger")
    diagram = builder.Build()
    diagram.set_name(name)
    return ClosedLoop(diagram, plant, controller, state_log, actuation_log, sliding_log)
