"""Adaptive backstepping control of the micro-robot, the comparison controller of section 3.4.

Derived for model (3.2.2) in docs/adaptive_backstepping.md. Per axis (x shown):

    e_1 = x̂_1 - x_d,  α_1 = ẋ_d - k_1 e_1,  e_2 = x̂_2 - α_1
    U_1 = -f_2 - g_2 θ̂ + ẍ_d - k_1 (x̂_2 - ẋ_d) - e_1 - k_2 e_2
    θ̂̇  = γ (e_2 g_2 + e_4 g_4)

V = ½ Σ (e_1² + e_2²) + θ̃²/(2γ) gives V̇ = -Σ (k_1 e_1² + k_2 e_2²) + Σ e_2 D (no robust term).
"""

import dataclasses as dc

from drake_smc.microrobot.controller_base import MicroRobotController
from drake_smc.microrobot.model import MicroRobotModel
from drake_smc.validation import require_positive


@dc.dataclass
class AdaptiveBacksteppingConfig:
    k1: float = 20.0  # 1/s (section 3.4)
    k2: float = 20.0  # 1/s
    gamma: float = 10.0  # γ, same units as AfsmcConfig.gamma (ours; see the notes)

    def validate(self) -> None:
        require_positive("k1", self.k1)
        require_positive("k2", self.k2)
        require_positive("gamma", self.gamma, allow_zero=True)


class AdaptiveBackstepping(MicroRobotController):
    """Continuous state (θ̂). Extra output ``backstepping_error`` (e_2, e_4) (the virtual-control
    errors, the counterpart of the SMC's sliding surfaces)."""

    def __init__(
        self,
        model: MicroRobotModel,
        config: AdaptiveBacksteppingConfig | None = None,
        theta_initial: float | None = None,
    ):
        cfg = config or AdaptiveBacksteppingConfig()
        cfg.validate()
        super().__init__(model, [], theta_initial, "controller")
        self.config = cfg
        self._k1, self._k2, self._gamma = float(cfg.k1), float(cfg.k2), float(cfg.gamma)
        self.DeclareVectorOutputPort("backstepping_error", 2, self.CalcBacksteppingError)

    def _z2(self, xh, xd):
        e1, de1, e3, de3 = self.errors(xh, xd)
        return e1, de1, de1 + self._k1 * e1, e3, de3, de3 + self._k1 * e3

    def _control(self, t, xh, xd, ad, adaptive):
        e1, de1, z2, e3, de3, z4 = self._z2(xh, xd)
        th = adaptive[0]
        f2, f4, g2, g4 = self.model.f_and_g(t, *xh)
        k1, k2 = self._k1, self._k2
        u1 = -f2 - g2 * th + ad[0] - k1 * de1 - e1 - k2 * z2
        u2 = -f4 - g4 * th + ad[1] - k1 * de3 - e3 - k2 * z4
        return u1, u2

    def _adaptation(self, t, xh, xd, adaptive):
        _, _, z2, _, _, z4 = self._z2(xh, xd)
        g2, g4 = self.model.g_only(t, xh[0], xh[2])
        return [self._gamma * (z2 * g2 + z4 * g4)]

    def CalcBacksteppingError(self, context, output):
        _, _, z2, _, _, z4 = self._z2(self._xh.Eval(context).tolist(), self._xd.Eval(context).tolist())
        output.SetFromVector([z2, z4])
