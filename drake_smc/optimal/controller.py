"""Optimal sliding mode control from a continuous-time single-network adaptive critic (§6.3-6.5).

:class:`OptimalSlidingModeController` is one LeafSystem for the class (6.3.1) of any order n:

    ẋ_i = x_{i+1} (i < n),   ẋ_n = f(x) + u + ζ,      cost J = ∫ L(x) + u² dt (6.3.2).

Its continuous state is ``[φ, w_1..w_m]``: the dynamic term φ of the surface (6.3.3) and the critic
weights. The nine steps of the design procedure (§6.5) map onto the code as marked ("Step k").
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from drake_smc.optimal.augmented import (
    augmented_drift,
    f_bar,
    hjb_residual_rhs,
    input_vector,
    lyapunov_rate,
    optimal_phi_rate,
)
from drake_smc.optimal.critic import Critic
from drake_smc.optimal.surface import initial_phi, integral_surface
from drake_smc.optimal.weight_update import DEFAULT_DEGENERACY_THRESHOLD, minimum_norm_weight_rate
from drake_smc.sliding import saturation
from drake_smc.validation import as_finite_vector, require_positive

DriftFunction = Callable[[np.ndarray, float], float]  # f(x, t); t for tracking-error plants (6.7.5)
StateCost = Callable[[np.ndarray], float]  # L(x) >= 0


class OptimalSlidingModeController(LeafSystem):
    """Continuous-time SNAC optimal SMC (6.3.3)-(6.3.26) for a plant of the class (6.3.1).

    Args:
        c: the n-1 surface constants c_1..c_{n-1} of (6.3.3) (empty for n = 1).
        M: switching gain, M > max|ζ| (step 2).
        epsilon: boundary-layer width ε of σ_ε (6.3.5) (step 2); η = M/ε.
        f: nominal drift ``f(x, t)`` with f(0, t) = 0 (the ``t`` argument serves tracking-error
            plants, where f depends on the reference; regulation problems ignore it).
        L: state cost ``L(x) >= 0`` of (6.3.2).
        w0: initial critic weights w(0).
        critic: ``h(w, x̄)`` (6.3.21); default the step-4 candidate ``½(w·x̄)² + ½|w|²``, which needs
            ``len(w0) == n + 1``.
        degeneracy_threshold: lower bound on ``S Sᵀ`` in the pseudo-inverse (6.3.26); below it the
            update is ``ẇ = Sᵀ r / threshold`` (no division by ~0; see
            :func:`~drake_smc.optimal.weight_update.minimum_norm_weight_rate`).

    Ports: input ``estimated_state`` (n); outputs ``control`` (u, 1), ``sliding_surface`` (s, 1),
    ``critic_value`` ([V, V̇ of (6.4.3), v*], 3) and ``critic_state`` ([φ, w], state-only).
    """

    def __init__(
        self,
        *,
        c: np.ndarray | list[float],
        M: float,
        epsilon: float,
        f: DriftFunction,
        L: StateCost,
        w0: np.ndarray | list[float],
        critic: Critic | None = None,
        degeneracy_threshold: float = DEFAULT_DEGENERACY_THRESHOLD,
    ):
        super().__init__()
        # Step 1: the sliding surface (6.3.3) s = Σ c_i x_i + x_n + φ.
        self._c = as_finite_vector("c", c) if len(np.atleast_1d(c)) else np.zeros(0)
        n = self._c.size + 1
        self._n = n
        # Step 2: M > max|ζ| and the boundary-layer width ε; η = M/ε.
        require_positive("M", M)
        require_positive("epsilon", epsilon)
        require_positive("degeneracy_threshold", degeneracy_threshold)
        self._M, self._eps, self._eta = float(M), float(epsilon), float(M) / float(epsilon)
        # Step 3: F(x̄), G (6.3.11) and f̄ (6.3.13) come from drake_smc.optimal.augmented.
        self._G = input_vector(n)
        if not callable(f) or not callable(L):
            raise ValueError("f and L must be callables f(x, t) -> float and L(x) -> float")
        self._f, self._L = f, L
        # Step 4: the critic V = h(w, x̄); Step 5: its partial derivatives (done inside Critic).
        w0 = as_finite_vector("w0", w0)
        self._critic = critic or Critic(n + 1, n + 1)
        if self._critic.num_augmented_states != n + 1:
            raise ValueError(
                f"critic: expects {self._critic.num_augmented_states} augmented states, the plant "
                f"order n = {n} needs n + 1 = {n + 1}"
            )
        if w0.size != self._critic.num_weights:
            raise ValueError(f"w0: expected {self._critic.num_weights} weights, got {w0.size}")
        self._w0 = w0
        self._threshold = float(degeneracy_threshold)

        # Default state [φ = 0, w0]; SetInitialState applies Theorem 6.3.1 for a given x(0).
        self._state_index = self.DeclareContinuousState(BasicVector(np.concatenate(([0.0], w0))))
        self._x_port = self.DeclareVectorInputPort("estimated_state", n)
        self.DeclareVectorOutputPort("control", 1, self.CalcControl)
        self.DeclareVectorOutputPort("sliding_surface", 1, self.CalcSlidingSurface)
        self.DeclareVectorOutputPort("critic_value", 3, self.CalcCriticValue)
        self.DeclareStateOutputPort("critic_state", self._state_index)
        self.set_name("optimal_smc")

    # -- helpers -------------------------------------------------------------------------------
    @property
    def order(self) -> int:
        return self._n

    @property
    def critic(self) -> Critic:
        return self._critic

    def _terms(self, context: Context):
        """Everything the callbacks need at this context, computed once per call."""
        x = self._x_port.Eval(context)
        z = context.get_continuous_state_vector().CopyToVector()
        phi, w = z[0], z[1:]
        xbar = np.append(x, phi)
        s = integral_surface(x, self._c, phi)
        fx = self._f(x, context.get_time())
        fbar = f_bar(fx, xbar, self._c, self._eta)
        V, dh_dw, lam = self._critic.evaluate(w, xbar)
        g_lam = lam[-1] - lam[-2]  # Gᵀλ with G = [0, …, -1, 1]
        v = optimal_phi_rate(fbar, g_lam)  # Step 7: v* (6.3.16)
        return x, xbar, w, s, fx, fbar, V, dh_dw, lam, g_lam, v

    # -- Steps 6-7: weight update and φ̇ = v* ---------------------------------------------------
    def DoCalcTimeDerivatives(self, context: Context, derivatives) -> None:
        x, xbar, w, s, fx, fbar, V, S, lam, g_lam, v = self._terms(context)
        F = augmented_drift(xbar, self._c, self._eta)
        r = hjb_residual_rhs(self._L(x), lam, F, fbar, g_lam)  # (6.3.24)-(6.3.25)
        w_dot = minimum_norm_weight_rate(S, r, self._threshold)  # Step 6: (6.3.26)
        derivatives.get_mutable_vector().SetFromVector(np.concatenate(([v], w_dot)))

    # -- Step 8: the control law -----------------------------------------------------------------
    def CalcControl(self, context: Context, output: BasicVector) -> None:
        x, _, _, s, fx, _, _, _, _, _, v = self._terms(context)
        # (6.3.4) with φ̇ = v*; inside |s| <= ε this is exactly (6.3.8).
        u = -np.dot(self._c, x[1:]) - fx - v - self._M * saturation(s, self._eps)
        output.SetAtIndex(0, u)

    def CalcSlidingSurface(self, context: Context, output: BasicVector) -> None:
        x = self._x_port.Eval(context)
        phi = context.get_continuous_state_vector().GetAtIndex(0)
        output.SetAtIndex(0, integral_surface(x, self._c, phi))

    def CalcCriticValue(self, context: Context, output: BasicVector) -> None:
        x, _, _, _, _, _, V, _, _, g_lam, v = self._terms(context)
        output.SetFromVector([V, lyapunov_rate(self._L(x), g_lam), v])

    # -- Step 9: φ(0) so that s(0) = 0 -------------------------------------------------------------
    def SetInitialState(self, context: Context, x0: np.ndarray, w0: np.ndarray | None = None) -> None:
        """Set φ(0) = -Σ c_i x_i(0) - x_n(0) (Theorem 6.3.1) and w(0) (default the constructor's)."""
        x0 = as_finite_vector("x0", x0, self._n)
        w = self._w0 if w0 is None else as_finite_vector("w0", w0, self._w0.size)
        context.get_mutable_continuous_state_vector().SetFromVector(
            np.concatenate(([initial_phi(x0, self._c)], w))
        )
