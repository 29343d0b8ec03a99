"""drake_smc.simulation: the divergence stop, per step or after the run."""

import math

import numpy as np
import pytest
from pydrake.systems.primitives import LinearSystem

from drake_smc.simulation import SimulationDiverged, simulate


def _growth():
    """ẋ = x, x(0) = 1: |x| passes the default bound 1e6 at t = ln 1e6 ≈ 13.8 s."""
    system = LinearSystem(A=[[1.0]], B=np.zeros((1, 0)), C=np.zeros((0, 1)), D=np.zeros((0, 0)))
    context = system.CreateDefaultContext()
    context.SetContinuousState([1.0])
    return system, context


def test_per_step_monitor_stops_where_the_state_leaves_the_bound():
    system, context = _growth()
    with pytest.raises(SimulationDiverged, match=r"diverged at t = ") as info:
        simulate(system, 20.0, context=context)
    assert info.value.time == pytest.approx(math.log(1e6), abs=0.05)
    assert abs(info.value.state[0]) > 1e6


def test_without_the_monitor_the_final_state_is_checked():
    system, context = _growth()
    with pytest.raises(SimulationDiverged, match="final state") as info:
        simulate(system, 20.0, context=context, check_every_step=False)
    assert info.value.time == pytest.approx(20.0)
    system, context = _growth()
    out = simulate(system, 5.0, context=context, check_every_step=False)  # e^5 < 1e6: fine
    assert out.simulated_time == pytest.approx(5.0)
