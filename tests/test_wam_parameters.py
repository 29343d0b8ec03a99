"""WAM parameter sets (thesis Tables 4.1-4.2, eqs 4.3.11-4.3.16)."""

import numpy as np
import pytest

from drake_smc.wam.newton_euler import NewtonEulerWam
from drake_smc.wam.parameters import (
    PARAMETER_SET_NAMES,
    WamParameters,
    dh_transform,
    get_parameters,
)

# Table 4.2 as printed (mm): columns r_{i,c_i} and r_{i,i+1}, derived in the thesis from
# r_{i+1,c_i} via (4.3.11)-(4.3.12). We derive them from the D-H table and compare.
TABLE_4_2_R_I_CI_MM = np.array(
    [
        [0.3506, 132.6795, 0.6286],
        [-0.223, -21.3924, 13.3754],
        [6.2435, -332.0922, 0.0252],
        [-38.7105, -0.001, 111.0633],
    ]
)
TABLE_4_2_R_I_I1_MM = np.array([[0, 0, 0], [0, 0, 0], [45, -550, 0], [-45, 0, 0]])


def test_names_and_default():
    assert PARAMETER_SET_NAMES == ("thesis", "barrett_wam4")
    assert get_parameters().name == "thesis"
    assert get_parameters("barrett_wam4").name == "barrett_wam4"


def test_unknown_name_lists_known_names():
    with pytest.raises(ValueError, match=r"thesis.*barrett_wam4"):
        get_parameters("wam7")


def test_link_vectors_reproduce_table_4_2():
    p = get_parameters("thesis")
    np.testing.assert_allclose(p.link_vectors * 1e3, TABLE_4_2_R_I_I1_MM, atol=1e-9)
    np.testing.assert_allclose(p.com_from_joint * 1e3, TABLE_4_2_R_I_CI_MM, atol=1e-9)


def test_units_are_si():
    p = get_parameters("thesis")
    # 4.3.13: I_1[0,0] = 95157.4294 kg·mm² = 0.0951574294 kg·m²; COM of link 1 y = 132.6795 mm.
    assert p.inertia[0, 0, 0] == pytest.approx(0.0951574294, rel=1e-12)
    assert p.com[0, 1] == pytest.approx(0.1326795, rel=1e-12)
    np.testing.assert_allclose(p.masses, [8.3936, 4.8487, 1.7251, 1.0912])
    assert p.gravity == 9.81
    # Table 4.1, and the D-H transform 4.3.1 gives R_1^0 of (4.3.2) at theta_1 = 0.3.
    T = dh_transform(*p.dh[0, :3], 0.3)
    c, s = np.cos(0.3), np.sin(0.3)
    np.testing.assert_allclose(T[:3, :3], [[c, 0, -s], [s, 0, c], [0, -1, 0]], atol=1e-15)


def test_barrett_set_differs_only_in_link4_com():
    t, b = get_parameters("thesis"), get_parameters("barrett_wam4")
    for key in ("dh", "masses", "inertia", "torque_limits", "position_lower", "position_upper"):
        np.testing.assert_array_equal(getattr(t, key), getattr(b, key))
    np.testing.assert_array_equal(t.com[:3], b.com[:3])
    np.testing.assert_allclose(b.com[3] * 1e3, [11.7534, -0.1092, 135.9144], rtol=1e-12)
    np.testing.assert_allclose(t.com[3] * 1e3, [6.2895, -0.001, 111.0633], rtol=1e-12)


def test_limits():
    p = get_parameters()
    np.testing.assert_allclose(p.position_lower, [-2.6, -2.0, -2.8, -0.9])
    np.testing.assert_allclose(p.position_upper, [2.6, 2.0, 2.8, 3.1])
    np.testing.assert_allclose(p.torque_limits, [25.0, 20.0, 15.0, 15.0])
    # Barrett's torque limits must hold the arm against gravity anywhere inside the limits.
    ne = NewtonEulerWam(p)
    rng = np.random.default_rng(3)
    G = np.array([ne.gravity(q) for q in rng.uniform(p.position_lower, p.position_upper, (500, 4))])
    assert np.all(np.abs(G).max(axis=0) < p.torque_limits)


def test_arrays_are_read_only():
    p = get_parameters()
    with pytest.raises(ValueError):
        p.masses[0] = 1.0


def test_scaled_mass_matrix_scales_linearly():
    """Masses and COM inertias x s (COM unchanged): M(q) and G(q) scale by exactly s."""
    p = get_parameters()
    s = p.scaled(mass_scale=1.3)
    assert s.name != p.name
    np.testing.assert_allclose(s.masses, 1.3 * p.masses)
    q = [0.3, -0.7, 1.1, 1.9]
    a, b = NewtonEulerWam(p), NewtonEulerWam(s)
    np.testing.assert_allclose(b.mass_matrix(q), 1.3 * a.mass_matrix(q), rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(b.gravity(q), 1.3 * a.gravity(q), rtol=1e-12, atol=1e-12)
    # COM scale alone changes G (the first moment) proportionally: G is linear in m_i r_i.
    c = p.scaled(com_scale=0.0)
    np.testing.assert_allclose(c.com, 0.0)


@pytest.mark.parametrize(
    "changes, match",
    [
        ({"masses": [1.0, 2.0, 3.0]}, "masses"),
        ({"masses": [1.0, -2.0, 3.0, 4.0]}, "masses"),
        ({"com": np.zeros((4, 2))}, "com"),
        ({"inertia": np.tile(np.diag([1.0, 1.0, 3.0]), (4, 1, 1))}, "physical"),
        ({"position_lower": [3.0, 0, 0, 0]}, "position_lower"),
        ({"torque_limits": [1.0, 1.0, np.nan, 1.0]}, "torque_limits"),
    ],
)
def test_bad_parameters_raise(changes, match):
    with pytest.raises(ValueError, match=match):
        get_parameters().replace(**changes)


def test_bad_scale_raises():
    with pytest.raises(ValueError, match="mass_scale"):
        get_parameters().scaled(mass_scale=-1.0)


def test_is_a_frozen_dataclass():
    assert isinstance(get_parameters(), WamParameters)
    with pytest.raises(AttributeError):
        get_parameters().name = "x"
