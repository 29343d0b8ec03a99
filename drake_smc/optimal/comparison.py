"""Comparison designs of §6.6: conventional boundary-layer SMC (6.6.17), (6.6.32) and the
analytic HJB optimal control of Example 1 (6.6.20)-(6.6.23)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from pydrake.systems.framework import BasicVector, Context, LeafSystem
from scipy.integrate import quad

from drake_smc.sliding import boundary_layer
from drake_smc.validation import as_finite_vector, require_positive


# ---------------------------------------------------------------------------------------------
# Conventional SMC with the boundary layer s/(|s| + ε)
# ---------------------------------------------------------------------------------------------
def boundary_layer_smc_law(
    x: np.ndarray, f_x: float, lam: np.ndarray, k: float, epsilon: float
) -> float:
    """``u = -f(x) - Σ λ_i x_{i+1} - k s/(|s| + ε)`` with ``s = Σ λ_i x_i + x_n``.

    n = 1 (``lam`` empty, s = x, f = -x³) is (6.6.17) ``u = x³ - k s/(|s|+ε)``; n = 2 (s = x_2 + λ x_1,
    f = -10 sin x_1) is (6.6.32) ``u = 10 sin x_1 - λ x_2 - k s/(|s|+ε)``.
    """
    n = len(x)
    s = float(np.dot(lam, x[: n - 1]) + x[n - 1])
    return -f_x - float(np.dot(lam, x[1:])) - k * boundary_layer(s, epsilon)


class BoundaryLayerSlidingModeController(LeafSystem):
    """Conventional SMC (6.6.15) with the boundary-layer smoothing (6.6.17)/(6.6.32).

    Input ``estimated_state`` (n), output ``control`` (1). ``f(x)`` is the plant's known drift.
    """

    def __init__(
        self, *, lam: np.ndarray | list[float], k: float, epsilon: float, f: Callable[[np.ndarray], float]
    ):
        super().__init__()
        self._lam = as_finite_vector("lam", lam) if len(np.atleast_1d(lam)) else np.zeros(0)
        require_positive("k", k)
        require_positive("epsilon", epsilon)
        self._k, self._eps, self._f = float(k), float(epsilon), f
        n = self._lam.size + 1
        self._x_port = self.DeclareVectorInputPort("estimated_state", n)
        self.DeclareVectorOutputPort("control", 1, self.CalcControl)
        self.set_name("boundary_layer_smc")

    def CalcControl(self, context: Context, output: BasicVector) -> None:
        x = self._x_port.Eval(context)
        output.SetAtIndex(0, boundary_layer_smc_law(x, self._f(x), self._lam, self._k, self._eps))


# ---------------------------------------------------------------------------------------------
# Analytic HJB solution of Example 1: ẋ = -x³ + u, J = ∫ ½x² + u² dt
# ---------------------------------------------------------------------------------------------
def hjb_value_gradient_example1(x: float) -> float:
    """``∇J = -2 (x³ - √(x⁶ + ½x²))`` (6.6.22), the root of (6.6.21) that makes J positive definite."""
    return -2.0 * (x**3 - math.sqrt(x**6 + 0.5 * x * x))


def hjb_control_example1(x: float) -> float:
    """``u* = -½ ∇J = x³ - √(x⁶ + ½x²)`` (6.6.20), (6.6.23).

    Note ``u* = x³ - |x|√(x⁴ + ½)``: for x < 0 it is positive, as it must be (the thesis's form is
    valid for both signs because of the square root).
    """
    return x**3 - math.sqrt(x**6 + 0.5 * x * x)


def hjb_value_example1(x0: float) -> float:
    """Value function ``J*(x0) = ∫₀^{x0} ∇J dx`` of (6.6.22) (adaptive quadrature, rtol 1e-12)."""
    val, _ = quad(hjb_value_gradient_example1, 0.0, x0, epsabs=0.0, epsrel=1e-12, limit=200)
    return float(val)


class HjbOptimalController(LeafSystem):
    """The analytic HJB controller (6.6.23) of Example 1 as a system: ``estimated_state`` -> ``control``."""

    def __init__(self):
        super().__init__()
        self._x_port = self.DeclareVectorInputPort("estimated_state", 1)
        self.DeclareVectorOutputPort("control", 1, self.CalcControl)
        self.set_name("hjb_controller")

    def CalcControl(self, context: Context, output: BasicVector) -> None:
        output.SetAtIndex(0, hjb_control_example1(self._x_port.Eval(context)[0]))
