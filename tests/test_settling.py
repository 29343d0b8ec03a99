"""Settling-time formulas (drake_smc.settling) vs hand values, the thesis's Table 5.1, and rejected
inputs; the witness-measured settling time of (5.3.3) vs the exact integral."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from drake_smc.experiments.terminal_sliding import THESIS_TABLE_5_1
from drake_smc.second_order import measure_settling_time
from drake_smc.settling import (
    alpha_from_bound,
    check_series_convergence,
    nftsm_series_t2,
    nftsm_series_terms,
    nftsm_settling_time,
    nftsm_settling_time_exact,
    ntsm_settling_time,
    reduced_sliding_rate,
    tsm_settling_time,
)

P, Q, BETA = 5, 3, 5.0


def test_tsm_and_ntsm_formulas_by_hand():
    # (5.2.3): p/(β(p-q)) |x|^{(p-q)/p} with p=5, q=3, β=5, x=32: 5/10 * 32^{0.4} = 0.5 * 4
    assert tsm_settling_time(32.0, 5.0, 5, 3) == pytest.approx(2.0)
    # (5.3.9): |x|^{1-q/p}/(β^{q/p}(1-q/p)); x=32, β=32: 4 / (8 * 0.4) = 1.25
    assert ntsm_settling_time(-32.0, 32.0, 5, 3) == pytest.approx(1.25)


def test_series_terms_by_hand_and_alternating():
    x0 = 5.0
    alpha = alpha_from_bound(5.0, P, Q)
    assert alpha == pytest.approx(5.0 ** (-2 / 3))
    a = nftsm_series_terms(x0, alpha, BETA, P, Q, 3)
    # a_1 = C(-3/5, 1) α x^{e1}/(e1 β^{3/5}), e1 = 5/3 - 3/5 - 1 + 1 = 16/15
    e1 = 5 / 3 - 3 / 5
    a1 = -0.6 * alpha * x0**e1 / (e1 * BETA**0.6)
    assert a[0] == pytest.approx(a1)
    e2 = 2 * 5 / 3 - 3 / 5 - 2 + 1
    a2 = (-0.6 * -1.6 / 2) * alpha**2 * x0**e2 / (e2 * BETA**0.6)
    assert a[1] == pytest.approx(a2)
    assert a[0] < 0 < a[1] and a[2] < 0  # alternating, a_1 < 0 (proof after (5.3.14))
    assert nftsm_series_t2(x0, alpha, BETA, P, Q, 3) == pytest.approx(a.sum())
    assert nftsm_settling_time(x0, alpha, BETA, P, Q, 1) == ntsm_settling_time(x0, BETA, P, Q)


def test_exact_settling_time_is_the_integral_5_3_5():
    for x0, alpha in ((5.0, 0.3), (-2.0, 0.63), (1.0, 0.0)):
        integrand = lambda x, a=alpha: 1.0 / (BETA**0.6 * (x + a * x ** (5 / 3)) ** 0.6)  # noqa: E731
        ref = quad(integrand, 0.0, abs(x0), limit=200)[0]
        assert nftsm_settling_time_exact(x0, alpha, BETA, P, Q) == pytest.approx(ref, rel=1e-6)


@pytest.mark.parametrize("x0", sorted(THESIS_TABLE_5_1))
def test_table_5_1_formula_and_ntsm_within_2_percent(x0):
    formula_thesis, actual_thesis, ntsm_thesis = THESIS_TABLE_5_1[x0]
    alpha = alpha_from_bound(abs(x0), P, Q)
    assert nftsm_settling_time(x0, alpha, BETA, P, Q, 3) == pytest.approx(formula_thesis, rel=0.02)
    assert ntsm_settling_time(x0, BETA, P, Q) == pytest.approx(ntsm_thesis, rel=0.02)
    exact = nftsm_settling_time_exact(x0, alpha, BETA, P, Q)
    if x0 == 10.0:
        # thesis 2.1019 s is 4 % above the exact 2.019 s: a digit typo (docs/thesis_notes.md (terminal sliding modes))
        assert exact == pytest.approx(2.019, rel=2e-4)
    else:
        assert exact == pytest.approx(actual_thesis, rel=0.02)
    # NFTSM settles faster than NTSM (5.3.15) and the series converges to the integral
    assert exact < ntsm_settling_time(x0, BETA, P, Q)
    errs = [abs(nftsm_settling_time(x0, alpha, BETA, P, Q, n) - exact) for n in (3, 10, 50, 400)]
    assert errs[0] > errs[1] > errs[2] > errs[3]
    assert errs[3] < 1e-3


def test_measured_settling_time_matches_the_integral():
    # witness at |x1| = tol: exact time is the integral from tol to |x1(0)|
    x0, tol = -4.0, 1e-6
    alpha = alpha_from_bound(4.0, P, Q)
    measured = measure_settling_time(x0, alpha, BETA, P, Q, tolerance=tol)
    remaining = nftsm_settling_time_exact(tol, alpha, BETA, P, Q)  # from tol down to 0
    expected = nftsm_settling_time_exact(x0, alpha, BETA, P, Q) - remaining
    assert measured == pytest.approx(expected, abs=2e-4)
    assert measured == pytest.approx(THESIS_TABLE_5_1[x0][1], rel=0.02)
    ntsm = measure_settling_time(x0, 0.0, BETA, P, Q, tolerance=tol)
    assert ntsm == pytest.approx(ntsm_settling_time(x0, BETA, P, Q) - ntsm_settling_time(tol, BETA, P, Q), abs=2e-4)


def test_reduced_rate_is_odd_and_ntsm_limit():
    assert reduced_sliding_rate(2.0, 0.3, BETA, P, Q) == pytest.approx(-reduced_sliding_rate(-2.0, 0.3, BETA, P, Q))
    assert reduced_sliding_rate(32.0, 0.0, 32.0, P, Q) == pytest.approx(-8.0 * 8.0)
    assert reduced_sliding_rate(0.0, 0.3, BETA, P, Q) == 0.0


def test_rejected_inputs_name_the_condition():
    with pytest.raises(ValueError, match=r"\(5.3.12\).*ratio"):
        check_series_convergence(5.0, alpha_from_bound(4.0, P, Q), P, Q)  # |x1(0)| > ρ
    with pytest.raises(ValueError, match=r"\(5.3.12\)"):
        nftsm_settling_time(10.0, 1.0, BETA, P, Q)
    assert check_series_convergence(5.0, alpha_from_bound(5.0, P, Q), P, Q) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="p/q"):
        ntsm_settling_time(1.0, BETA, 7, 3)
    with pytest.raises(ValueError, match="odd"):
        nftsm_settling_time(1.0, 0.5, BETA, 6, 3)
    with pytest.raises(ValueError, match="beta"):
        ntsm_settling_time(1.0, -1.0, P, Q)
    with pytest.raises(ValueError, match="x1_initial"):
        ntsm_settling_time(0.0, BETA, P, Q)
    with pytest.raises(ValueError, match="terms"):
        nftsm_settling_time(1.0, 0.5, BETA, P, Q, 0)
    with pytest.raises(ValueError, match="rho"):
        alpha_from_bound(-1.0, P, Q)
    with pytest.raises(ValueError, match="alpha"):
        check_series_convergence(1.0, -0.1, P, Q)
    assert math.isfinite(nftsm_settling_time(5.0, alpha_from_bound(5.0, P, Q), BETA, P, Q, 2000))
    assert np.all(np.isfinite(nftsm_series_terms(5.0, alpha_from_bound(5.0, P, Q), BETA, P, Q, 5000)))
