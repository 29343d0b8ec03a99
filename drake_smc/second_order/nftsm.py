"""NFTSM control (5.4.1) on the surface (5.3.2) for the second-order plant (5.2.1) with g = 1.

``u = -(f(x) + β (q/p) sig^{2-p/q}(x2) (α (p/q) |x1|^{p/q-1} + 1) + (k + ζ) sgn(s))`` with
``s = x1 + α sig^{p/q}(x1) + (1/β) sig^{p/q}(x2)``. With ``1 < p/q < 2`` every power is positive,
so the law is bounded wherever the state is (no singularity, remark after (5.4.6)). Section 5.4.1
replaces ``sgn(s)`` by the boundary layer ``s/(|s|+ε)``, ε = 0.01.
"""

from __future__ import annotations

import math

from drake_smc.second_order._controller_base import SecondOrderRegulator
from drake_smc.sliding import check_terminal_exponents
from drake_smc.validation import require_positive


def nftsm_control(
    x1: float,
    x2: float,
    alpha: float,
    beta: float,
    p: int,
    q: int,
    gain: float,
    eps: float = 0.0,
    f: float = 0.0,
) -> tuple[float, float]:
    """Control law (5.4.1) and sliding variable (5.3.2): returns ``(u, s)``.

    ``gain`` is ``k + ζ``; ``eps = 0`` uses ``sgn(s)``, ``eps > 0`` the boundary layer
    ``s/(|s|+ε)``; ``f`` is the known drift ``f(x)`` of (5.2.1) at this state (``g = 1``).
    """
    a = p / q
    ax1 = abs(x1)
    ax2 = abs(x2)
    s = x1 + alpha * math.copysign(ax1**a, x1) + math.copysign(ax2**a, x2) / beta
    switch = s / (abs(s) + eps) if eps > 0 else (1.0 if s > 0 else (-1.0 if s < 0 else 0.0))
    # β (q/p) sig^{2-p/q}(x2) (α (p/q) |x1|^{p/q-1} + 1), the equivalent-control term
    equivalent = beta / a * math.copysign(ax2 ** (2.0 - a), x2) * (alpha * a * ax1 ** (a - 1) + 1)
    u = -(f + equivalent + gain * switch)
    return u, s


class NftsmController(SecondOrderRegulator):
    """LeafSystem wrapper of :func:`nftsm_control` for the plant with ``f = -a3 x1^3``."""

    def __init__(
        self,
        alpha: float,
        beta: float,
        p: int,
        q: int,
        k: float,
        zeta: float,
        eps: float = 0.01,
        cubic_coefficient: float = 0.0,
    ):
        check_terminal_exponents(p, q)
        require_positive("alpha", alpha, allow_zero=True)
        require_positive("beta", beta)
        require_positive("k", k)
        require_positive("zeta", zeta, allow_zero=True)
        require_positive("eps (boundary layer width)", eps, allow_zero=True)
        super().__init__("nftsm_controller")
        self.alpha, self.beta, self.p, self.q = float(alpha), float(beta), int(p), int(q)
        self.gain = float(k) + float(zeta)
        self.eps = float(eps)
        self.cubic_coefficient = float(cubic_coefficient)

    def _law(self, x1: float, x2: float) -> tuple[float, float]:
        f = -self.cubic_coefficient * x1 * x1 * x1
        return nftsm_control(x1, x2, self.alpha, self.beta, self.p, self.q, self.gain, self.eps, f)
