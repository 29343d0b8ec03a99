"""Sliding surfaces and switching functions (drake_smc.sliding) against hand values."""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.symbolic import Expression, Variable

from drake_smc.sliding import (
    boundary_layer,
    check_terminal_exponents,
    fast_tsm_surface,
    linear_surface,
    nftsm_surface,
    nftsm_surface_matrix,
    ntsm_surface,
    saturation,
    sgn,
    sig,
    tsm_surface,
)


def test_sig_hand_values_scalar_and_vector():
    assert sig(-8.0, 1 / 3) == pytest.approx(-2.0)
    assert sig(8.0, 1 / 3) == pytest.approx(2.0)
    assert sig(0.0, 5 / 3) == 0.0
    assert sig(-2.0, 2.0) == pytest.approx(-4.0)  # odd, unlike x**2
    assert sig(3.0, 1.0) == pytest.approx(3.0)
    v = sig(np.array([-8.0, 0.0, 27.0]), 1 / 3)
    np.testing.assert_allclose(v, [-2.0, 0.0, 3.0])
    assert v.shape == (3,)
    m = sig(np.array([[-1.0, 4.0], [0.25, -0.25]]), 0.5)
    np.testing.assert_allclose(m, [[-1.0, 2.0], [0.5, -0.5]])
    np.testing.assert_allclose(sig([1, -4], 0.5), [1.0, -2.0])  # lists of ints too
    assert sig(np.float64(-1.0), 5 / 3) == pytest.approx(-1.0)


def test_sig_autodiff_value_and_derivative():
    # d/dx sig^a(x) = a |x|^(a-1) for x != 0, on both sides
    for x0 in (-2.0, 0.7):
        y = sig(AutoDiffXd(x0, [1.0]), 1.5)
        assert y.value() == pytest.approx(math.copysign(abs(x0) ** 1.5, x0))
        assert y.derivatives()[0] == pytest.approx(1.5 * abs(x0) ** 0.5)
    arr = sig(np.array([AutoDiffXd(-1.0, [1.0]), AutoDiffXd(4.0, [1.0])]), 0.5)
    assert [a.value() for a in arr] == pytest.approx([-1.0, 2.0])


def test_switching_functions_symbolic_evaluate_to_float_values():
    x = Variable("x")
    e = Expression(x)
    for value in (-3.0, -0.004, 0.0, 0.02, 5.0):
        env = {x: value}
        assert sig(e, 5 / 3).Evaluate(env) == pytest.approx(sig(value, 5 / 3))
        assert sgn(e).Evaluate(env) == sgn(value)
        assert boundary_layer(e, 0.01).Evaluate(env) == pytest.approx(boundary_layer(value, 0.01))
        assert saturation(e, 0.01).Evaluate(env) == pytest.approx(saturation(value, 0.01))
    assert sig(x, 2.0).Evaluate({x: -3.0}) == pytest.approx(-9.0)  # a bare Variable works too


def test_sgn_boundary_layer_saturation_hand_values():
    assert (sgn(-2.0), sgn(0.0), sgn(1e-12)) == (-1.0, 0.0, 1.0)
    np.testing.assert_array_equal(sgn(np.array([-3.0, 0.0, 2.0])), [-1.0, 0.0, 1.0])
    assert sgn(AutoDiffXd(-0.5, [1.0])) == -1.0
    # s/(|s|+ε): 0.01/(0.01+0.01) = 0.5, -> sgn for |s| >> ε
    assert boundary_layer(0.01, 0.01) == pytest.approx(0.5)
    assert boundary_layer(-0.03, 0.01) == pytest.approx(-0.75)
    assert boundary_layer(1e6, 0.01) == pytest.approx(1.0, abs=1e-7)
    np.testing.assert_allclose(boundary_layer(np.array([-0.01, 0.0]), 0.01), [-0.5, 0.0])
    ad = boundary_layer(AutoDiffXd(0.0, [1.0]), 0.01)
    assert ad.derivatives()[0] == pytest.approx(100.0)  # slope 1/ε at 0
    # σ_ε (6.3.5): s/ε inside, ±1 outside, continuous at ±ε
    assert saturation(0.005, 0.01) == pytest.approx(0.5)
    assert saturation(0.01, 0.01) == pytest.approx(1.0)
    assert saturation(-7.0, 0.01) == -1.0
    np.testing.assert_allclose(saturation(np.array([-1.0, 0.0025, 3.0]), 0.01), [-1.0, 0.25, 1.0])
    assert saturation(AutoDiffXd(0.002, [1.0]), 0.01).value() == pytest.approx(0.2)


def test_linear_surface_lambda_multiplies_the_error():
    # (1.1.2) s = ė + c e; (4.4.13) S = ė + λ e with λ diagonal
    assert linear_surface(2.0, 1.0, 3.0) == pytest.approx(7.0)
    np.testing.assert_allclose(linear_surface(np.array([1.0, -1.0]), np.array([0.5, 0.5]), [2.0, 4.0]), [2.5, -3.5])


def test_terminal_surfaces_hand_values():
    p, q = 5, 3
    # (5.2.2) s = x2 + β x1^{q/p}: x1 = -32 -> (-32)^{3/5} = -8
    assert tsm_surface(-32.0, 1.0, 2.0, p, q) == pytest.approx(1.0 - 16.0)
    # (5.2.5) s = x2 + α x1 + β x1^{q/p}
    assert fast_tsm_surface(32.0, 1.0, 0.5, 2.0, p, q) == pytest.approx(1.0 + 16.0 + 16.0)
    # (5.2.7) s = x1 + (1/β) sig^{p/q}(x2): x2 = -8 -> (-8)^{5/3} = -32
    assert ntsm_surface(1.0, -8.0, 4.0, p, q) == pytest.approx(1.0 - 8.0)
    # (5.3.2) with the 5.4.1 numbers: s(x(0)) for x(0) = (-0.05, 1), α = 0.63, β = 5
    expected = -0.05 - 0.63 * 0.05 ** (5 / 3) + 0.2 * 1.0
    assert nftsm_surface(-0.05, 1.0, 0.63, 5.0, p, q) == pytest.approx(expected)
    # vector surfaces accept arrays elementwise
    x1 = np.array([-32.0, 0.0, 1.0])
    out = tsm_surface(x1, np.zeros(3), 1.0, p, q)
    np.testing.assert_allclose(out, [-8.0, 0.0, 1.0])


def test_nftsm_surface_matrix_matches_scalar_form():
    e = np.array([0.1, -0.2, 0.0, 0.3])
    ed = np.array([0.5, 0.1, -0.4, 0.0])
    alpha = np.array([5.0, 4.0, 3.0, 2.0])
    beta = np.array([5.0, 2.0, 1.0, 4.0])
    S = nftsm_surface_matrix(e, ed, alpha, 1.0 / beta, 5, 3)
    assert S.shape == (4,)
    for i in range(4):
        assert S[i] == pytest.approx(nftsm_surface(e[i], ed[i], alpha[i], beta[i], 5, 3))
    # AutoDiff entries pass through (for ToAutoDiffXd of a controller built on it)
    ad = nftsm_surface_matrix(
        np.array([AutoDiffXd(0.1, [1.0, 0.0])]), np.array([AutoDiffXd(0.5, [0.0, 1.0])]), [5.0], [0.2], 5, 3
    )
    d = ad[0].derivatives()
    assert d[0] == pytest.approx(1.0 + 5.0 * 5 / 3 * 0.1 ** (2 / 3))
    assert d[1] == pytest.approx(0.2 * 5 / 3 * 0.5 ** (2 / 3))


def test_check_terminal_exponents():
    check_terminal_exponents(5, 3)
    check_terminal_exponents(7, 3, nonsingular=False)
    with pytest.raises(ValueError, match=r"1\.0 < p/q < 2\.0"):
        check_terminal_exponents(7, 3)
    with pytest.raises(ValueError, match="odd"):
        check_terminal_exponents(4, 3)
    with pytest.raises(ValueError, match="p/q"):
        check_terminal_exponents(3, 5, nonsingular=False)
