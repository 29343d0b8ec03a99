"""The adaptive critic V = h(w, x̄) (6.3.21): automatic derivatives, the compiled evaluator and the
minimum-norm weight update (6.3.24)-(6.3.26), including its degenerate case."""

import numpy as np
import pydrake.symbolic as sym
import pytest

from drake_smc.optimal.controller import OptimalSlidingModeController
from drake_smc.optimal.critic import Critic, compile_expressions
from drake_smc.optimal.weight_update import minimum_norm_weight_rate


def _central_gradient(fun, z, h=1e-6):
    g = np.empty_like(z)
    for i in range(z.size):
        dz = np.zeros_like(z)
        dz[i] = h
        g[i] = (fun(z + dz) - fun(z - dz)) / (2 * h)
    return g


@pytest.mark.parametrize("m", [2, 3, 4])
def test_step4_candidate_gradients_match_finite_differences(m):
    critic = Critic(m, m)
    rng = np.random.default_rng(m)
    for _ in range(5):
        w, xbar = rng.normal(size=m) * 3, rng.normal(size=m)
        V, dh_dw, dh_dx = critic.evaluate(w, xbar)
        lin = w @ xbar
        assert V == pytest.approx(0.5 * lin**2 + 0.5 * w @ w, rel=1e-14)
        fd_w = _central_gradient(lambda z, xbar=xbar: critic.value(z, xbar), w)
        fd_x = _central_gradient(lambda z, w=w: critic.value(w, z), xbar)
        np.testing.assert_allclose(dh_dw, fd_w, rtol=1e-7, atol=1e-8)
        np.testing.assert_allclose(dh_dx, fd_x, rtol=1e-7, atol=1e-8)
        # the closed forms (6.6.9)-(6.6.10)
        np.testing.assert_allclose(dh_dx, lin * w, rtol=1e-13)
        np.testing.assert_allclose(dh_dw, lin * xbar + w, rtol=1e-13)


def test_step4_candidate_satisfies_6_4_4():
    critic = Critic(3, 3)
    _, _, dh_dx = critic.evaluate(np.array([20.0, 3.0, 5.75]), np.zeros(3))
    np.testing.assert_array_equal(dh_dx, 0.0)


def test_user_critic_with_nonpolynomial_terms_matches_finite_differences():
    def h(w, x):
        return (
            0.5 * (w[0] * x[0] + w[1] * x[1]) ** 2
            + 0.25 * w[2] ** 2 * x[0] ** 4
            + sym.sqrt(1 + w[0] ** 2) * sym.cos(x[1]) ** 2
            + sym.exp(-(w[1] ** 2)) * sym.tanh(x[0])
        )

    critic = Critic(3, 2, h)
    rng = np.random.default_rng(7)
    for _ in range(5):
        w, x = rng.normal(size=3), rng.normal(size=2)
        _, dh_dw, dh_dx = critic.evaluate(w, x)
        np.testing.assert_allclose(dh_dw, _central_gradient(lambda z, x=x: critic.value(z, x), w), rtol=1e-6, atol=1e-8)
        np.testing.assert_allclose(dh_dx, _central_gradient(lambda z, w=w: critic.value(w, z), x), rtol=1e-6, atol=1e-8)


def test_compiled_function_equals_drake_evaluate():
    a, b = sym.Variable("a"), sym.Variable("b")
    exprs = [
        a**2 * b / 3 - sym.sin(a) * sym.max(a, b),
        sym.abs(a - b) + sym.min(a, 2 * b) ** 3,
        sym.log(1 + a**2) + sym.atan2(a, b) - sym.sqrt(b**2 + 1),
    ]
    fn = compile_expressions(exprs, [np.array([a]), np.array([b])])
    for av, bv in [(1.3, 0.7), (-0.4, 2.0), (0.0, -1.5)]:
        expected = [e.Evaluate({a: av, b: bv}) for e in exprs]
        np.testing.assert_allclose(fn(np.array([av]), np.array([bv])), expected, rtol=1e-14)


def test_critic_rejects_unsupported_or_foreign_terms():
    x_other = sym.Variable("other")
    with pytest.raises(ValueError, match="neither a weight nor an augmented state"):
        Critic(2, 2, lambda w, x: w[0] * x[0] + x_other)
    with pytest.raises(ValueError, match="unsupported expression kind"):
        Critic(2, 2, lambda w, x: sym.if_then_else(x[0] > 0, w[0], w[1]))
    with pytest.raises(ValueError, match="one weight per augmented state"):
        Critic(3, 2)


def test_minimum_norm_update_solves_6_3_25_with_least_norm():
    rng = np.random.default_rng(3)
    S, r = rng.normal(size=4), 0.37
    w_dot = minimum_norm_weight_rate(S, r)
    assert S @ w_dot == pytest.approx(r, rel=1e-13)
    # any other solution w_dot + n with S n = 0 is longer
    n = rng.normal(size=4)
    n -= (S @ n) / (S @ S) * S
    assert np.linalg.norm(w_dot) < np.linalg.norm(w_dot + n)
    np.testing.assert_allclose(w_dot, np.linalg.pinv(S[None, :]) @ [r], rtol=1e-12)


def test_degenerate_update_does_not_divide_by_zero():
    with np.errstate(all="raise"):
        np.testing.assert_array_equal(minimum_norm_weight_rate(np.zeros(3), 2.0), 0.0)
        tiny = np.array([1e-7, 0.0, 0.0])  # |S|² = 1e-14 below the 1e-9 threshold
        w_dot = minimum_norm_weight_rate(tiny, 2.0)
        assert np.all(np.isfinite(w_dot))
        assert np.linalg.norm(w_dot) <= 2.0 / np.sqrt(1e-9)
        np.testing.assert_allclose(w_dot, tiny * 2.0 / 1e-9)
    # continuous at the threshold
    s_at = np.array([np.sqrt(1e-9), 0.0])
    np.testing.assert_allclose(
        minimum_norm_weight_rate(s_at * (1 + 1e-9), 1.0), minimum_norm_weight_rate(s_at * (1 - 1e-9), 1.0), rtol=1e-6
    )


def test_controller_derivatives_stay_finite_when_the_critic_gradient_vanishes():
    # w = 0 makes S = ∂h/∂w = (w·x̄)x̄ + w = 0 exactly.
    ctrl = OptimalSlidingModeController(
        c=[], M=5.0, epsilon=0.1, f=lambda x, t: -(x[0] ** 3), L=lambda x: 0.5 * x[0] ** 2, w0=[0.0, 0.0]
    )
    ctx = ctrl.CreateDefaultContext()
    ctrl.SetInitialState(ctx, [0.1])
    ctrl.get_input_port().FixValue(ctx, [0.1])
    with np.errstate(all="raise"):
        xdot = ctrl.EvalTimeDerivatives(ctx).CopyToVector()
    assert np.all(np.isfinite(xdot))
    np.testing.assert_array_equal(xdot[1:], 0.0)  # ẇ = Sᵀ r / threshold = 0
