"""Chapter-2 force terms against hand-computed values (SI units), the normalised forms (3.2.3) and
the parameter checks. Hand values: Table 3.1 (Permendur, r = 350 µm, D = 3 mm) unless stated."""

import dataclasses as dc
import math

import numpy as np
import pytest

from drake_smc.experiments.micro_robot import force_balance_gradient
from drake_smc.microrobot import forces
from drake_smc.microrobot.model import MicroRobotModel
from drake_smc.microrobot.parameters import MATERIALS, MicroRobotParameters, material

R = 350e-6  # m
V = 4.0 / 3.0 * math.pi * R**3  # 1.79594e-10 m³
RHO = 0.95 * 8200 + 0.05 * 1500  # 7865 kg/m³
MASS = V * RHO  # 1.41251e-6 kg


def test_wall_effect_ratio_hand_value():
    # λ = 0.7/3 = 0.23333; λ^1.5 = 0.11271; (λ/0.29)^1.5 = 0.72171 → β = 0.88729/1.72171
    assert forces.wall_effect_ratio(R, 3e-3) == pytest.approx(0.515351, rel=1e-5)
    assert forces.wall_effect_ratio(0.0, 3e-3) == pytest.approx(1.0)


def test_blood_viscosity_hand_values():
    # d = 3000 µm: c = -0.8, η_0.45 = 3.19993, d²/(d-1.1)² = 1.000734 → η = 16.019 mPa·s
    assert forces.viscosity_shape(3e-3) == pytest.approx(-0.8, abs=1e-12)
    assert forces.relative_viscosity_045(3e-3) == pytest.approx(3.199932, rel=1e-6)
    assert forces.blood_viscosity(3e-3, 0.45, 5e-3) == pytest.approx(0.0160195, rel=1e-5)
    # d = 10 µm, h_d = 0.3: c = -1.05670, η_0.45 = 3.89240, g = 1.262467 → η = 18.2905 mPa·s
    assert forces.viscosity_shape(10e-6) == pytest.approx(-1.056697, rel=1e-5)
    assert forces.blood_viscosity(10e-6, 0.3, 5e-3) == pytest.approx(0.0182905, rel=1e-5)
    # plasma alone (h_d = 0) in a wide vessel is η_plasma·d²/(d-1.1)²
    assert forces.blood_viscosity(3e-3, 0.0, 5e-3) == pytest.approx(5e-3 * (3000 / 2998.9) ** 2, rel=1e-9)


def test_reynolds_drag_coefficient_and_drag_force_hand_values():
    beta, eta, w = 0.5153508, 0.0160195, 0.025
    re = forces.reynolds_number(R, 1060.0, w, beta, eta)
    assert re == pytest.approx(2.246946, rel=1e-5)  # 2 r ρ_f |w| / (β η)
    assert forces.drag_coefficient(re) == pytest.approx(13.48214, rel=1e-5)
    # (2.2.3): ½ ρ_f (|w|/β)² π r² C_d = 6.47135e-6 N, opposing w
    fd = forces.drag_force([w, 0.0], R, 1060.0, eta, beta)
    assert fd == pytest.approx([-6.47135e-6, 0.0], rel=1e-5, abs=1e-18)
    # direction: opposite the relative velocity, for any direction
    fd2 = forces.drag_force([0.0, -w], R, 1060.0, eta, beta)
    assert fd2 == pytest.approx([0.0, 6.47135e-6], rel=1e-5, abs=1e-18)
    assert forces.drag_force([0.0, 0.0], R, 1060.0, eta, beta) == pytest.approx([0.0, 0.0])


def test_pulsatile_flow_and_diameter():
    # t = 0, φ_f = π/2: sin = 1 → V_f (1 + a_f) = 0.025·2.15 = 0.05375 m/s on the axis, D(0) = 3.3 mm
    d0 = forces.vessel_diameter(0.0, 3e-3, 0.1, 2 * math.pi, math.pi / 2)
    assert d0 == pytest.approx(3.3e-3)
    v = forces.pulsatile_blood_velocity(0.0, 0.0, d0, 0.025, 1.15, 2 * math.pi, math.pi / 2)
    assert v == pytest.approx(0.05375)
    # half-way to the wall: parabolic profile 1 - 0.25
    assert forces.pulsatile_blood_velocity(0.0, d0 / 4, d0, 0.025, 1.15, 2 * math.pi, math.pi / 2) == pytest.approx(
        0.75 * 0.05375
    )
    # t = 0.5 s: sin(π + π/2) = -1 → V_f (1 - 1.15) < 0 (reversed flow), D = 2.7 mm
    assert forces.vessel_diameter(0.5, 3e-3, 0.1, 2 * math.pi, math.pi / 2) == pytest.approx(2.7e-3)
    assert forces.pulsatile_blood_velocity(0.5, 0.0, 2.7e-3, 0.025, 1.15, 2 * math.pi, math.pi / 2) == pytest.approx(
        -0.00375
    )


def test_apparent_weight_and_magnetic_force_hand_values():
    assert forces.robot_density(0.95, 8200.0, 1500.0) == pytest.approx(7865.0)
    # V (ρ - ρ_f) g = 1.79594e-10 m³ · 6805 kg/m³ · 9.81 m/s² = 1.19892e-5 N
    assert forces.apparent_weight(V, RHO, 1060.0, 9.81) == pytest.approx(1.198919e-5, rel=1e-6)
    # τ_m V M ∇B with ∇B = (10, 36) mT/m: (3.32699e-6, 1.19771e-5) N
    fm = forces.magnetic_force([0.010, 0.036], V, 0.95, 1.95e6)
    assert fm == pytest.approx([3.326986e-6, 1.197715e-5], rel=1e-6)


def test_contact_force_loading_unloading_hand_values():
    # k = (4√r/3)/((1-0.27²)/1e9 + (1-0.45²)/1e6) = 31241.9 N/m^1.5
    k = forces.hertz_stiffness(R, 1e9, 0.27, 1e6, 0.45)
    assert k == pytest.approx(31241.90, rel=1e-6)
    # loading at δ = 1 µm: k δ^1.5 = 3.12419e-5 N
    assert forces.contact_force(1e-6, k, 0.0) == pytest.approx(3.124190e-5, rel=1e-6)
    # unloading from δ_m = 2 µm to δ = 1 µm, q = 2: k δ_m^1.5 (1/2)² = 2.20914e-5 N, below loading
    unload = forces.contact_force(1e-6, k, 2e-6, 0.0, 2.0)
    assert unload == pytest.approx(2.209136e-5, rel=1e-6)
    assert unload < forces.contact_force(1e-6, k, 0.0)
    # the branches meet at δ_m and nothing acts without deformation
    assert forces.contact_force(2e-6, k, 2e-6) == pytest.approx(forces.contact_force(2e-6, k, 0.0))
    assert forces.contact_force(-1e-6, k, 2e-6) == 0.0
    np.testing.assert_allclose(forces.contact_force(np.array([0.0, 1e-6]), k, 0.0), [0.0, 3.124190e-5], rtol=1e-6)


def test_van_der_waals_force_is_minus_gradient_of_potential():
    # hand value at h = 1 µm: (2 A_h/(3r)) / (h̄²(2+h̄)²) = 2.32668e-11 N
    f = forces.van_der_waals_force(1e-6, R, 4e-19)
    assert f == pytest.approx(2.326681e-11, rel=1e-6)
    # (2.2.16): F = -dV/dh, attraction (V increases with h) -- central difference
    h, dh = 1e-6, 1e-10
    dv = (forces.van_der_waals_potential(h + dh, R, 4e-19) - forces.van_der_waals_potential(h - dh, R, 4e-19)) / (
        2 * dh
    )
    assert dv == pytest.approx(f, rel=1e-6)
    # floored at the cut-off: finite in contact
    assert forces.van_der_waals_force(-1e-6, R, 4e-19, 0.4e-9) == forces.van_der_waals_force(0.4e-9, R, 4e-19, 0.4e-9)


def test_hays_charge_and_electrostatic_force_hand_values():
    # 4π r² · 30 (0.035)^-0.3 µC = 1.26254e-4 µC = 1.26254e-10 C
    q = forces.hays_charge(R)
    assert q == pytest.approx(1.262545e-10, rel=1e-6)
    # q² / (4π ε ε_0 (r+h)²) at h = 0.65 mm (r + h = 1 mm), ε = 77: 1.86056e-6 N
    assert forces.electrostatic_force(0.65e-3, R, q, 77.0) == pytest.approx(1.860563e-6, rel=1e-6)
    # ∝ 1/ε: what makes (3.2.2) linear in θ = 1/ε
    assert forces.electrostatic_force(0.65e-3, R, q, 38.5) == pytest.approx(2 * 1.860563e-6, rel=1e-6)


def test_normalised_forms_are_forces_over_mass():
    beta, eta = 0.5153508, 0.0160195
    w = np.array([0.02, -0.004])
    np.testing.assert_allclose(
        forces.normalised_drag(w, R, RHO, 1060.0, eta, beta),
        forces.drag_force(w, R, 1060.0, eta, beta) / MASS,
        rtol=1e-12,
    )
    assert forces.normalised_van_der_waals(1e-6, R, RHO, 4e-19) == pytest.approx(
        forces.van_der_waals_force(1e-6, R, 4e-19) / MASS, rel=1e-10
    )
    k = forces.hertz_stiffness(R, 1e9, 0.27, 1e6, 0.45)
    assert forces.normalised_contact(1e-6, R, RHO, k) == pytest.approx(forces.contact_force(1e-6, k, 0.0) / MASS)
    q = forces.hays_charge(R)
    coeff = forces.normalised_electrostatic_coefficient(R, RHO, q)
    assert coeff / (77.0 * 1e-3**2) == pytest.approx(forces.electrostatic_force(0.65e-3, R, q, 77.0) / MASS)


def test_model_terms_match_the_force_functions():
    """The fast model (used by plant, observer and controllers) against forces.py, straight vessel."""
    p = MicroRobotParameters(centreline_amplitude=0.0)
    m = MicroRobotModel(p)
    t, x, vx, z, vz = 0.3, 0.004, 0.012, 0.0019, -0.002
    tm = m.terms(t, x, vx, z, vz)
    d_t = forces.vessel_diameter(t, 3e-3, 0.1, 2 * math.pi, math.pi / 2)
    h1, h2 = z - R, d_t - z - R  # upper wall moves ("upper")
    assert tm[9] == pytest.approx(h1) and tm[10] == pytest.approx(h2)
    vf = forces.pulsatile_blood_velocity(t, z - d_t / 2, d_t, 0.025, 1.15, 2 * math.pi, math.pi / 2)
    eta = forces.blood_viscosity(d_t, 0.45, 5e-3)
    beta = forces.wall_effect_ratio(R, d_t)
    fd = forces.drag_force([vx - vf, vz], R, 1060.0, eta, beta) / MASS
    assert tm[0:2] == pytest.approx(tuple(fd), rel=1e-9)
    assert tm[2] == pytest.approx(-forces.apparent_weight(V, RHO, 1060.0) / MASS)
    vdw = (forces.van_der_waals_force(h1, R, 4e-19) - forces.van_der_waals_force(h2, R, 4e-19)) / MASS
    assert tm[6] == pytest.approx(-vdw, rel=1e-9)  # net attraction towards the nearer (lower) wall
    q = forces.hays_charge(R)
    el = (forces.electrostatic_force(h1, R, q, 77.0) - forces.electrostatic_force(h2, R, q, 77.0)) / MASS
    assert tm[8] == pytest.approx(-el, rel=1e-9)
    # (3.2.2): f + g θ is the passive acceleration, g θ the electrostatic part
    f2, f4, g2, g4 = m.f_and_g(t, x, vx, z, vz)
    assert (f4 + g4 * m.theta) == pytest.approx(m.acceleration(t, x, vx, z, vz)[1], rel=1e-12)
    assert (f2 + g2 * m.theta) == pytest.approx(m.acceleration(t, x, vx, z, vz)[0], rel=1e-12)
    assert g4 * m.theta == pytest.approx(tm[8], rel=1e-12)


def test_materials_of_table_3_3_and_force_balance_3_4_2():
    assert set(MATERIALS) == {"permendur", "ndfeb35", "alfenol", "supermalloy", "fe3o4"}
    assert material("fe3o4").magnetization == 0.35e6 and material("fe3o4").density == 5200.0
    p = MicroRobotParameters().with_material("ndfeb35")
    assert p.magnetization == 1.23e6 and p.density == pytest.approx(0.95 * 7500 + 75)
    # (3.4.2) as printed gives the thesis's 34.23 mT/m for Permendur; with τ_m it is 36.04 mT/m
    assert force_balance_gradient(MicroRobotParameters(), with_ratio=False) * 1e3 == pytest.approx(34.23, abs=0.01)
    assert force_balance_gradient(MicroRobotParameters(), with_ratio=True) * 1e3 == pytest.approx(36.04, abs=0.01)
    with pytest.raises(ValueError, match="material"):
        material("unobtainium")


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"radius": 1.4e-3}, "radius"),  # 2.8 mm robot > 2.7 mm narrowest vessel
        ({"polymer_density": -10.0}, "polymer_density"),
        ({"magnetic_density": -8200.0}, "magnetic_density"),
        ({"hematocrit": 1.0}, "hematocrit"),
        ({"hematocrit": -0.1}, "hematocrit"),
        ({"wall_motion": "both"}, "wall_motion"),
        ({"unloading_exponent": 3.0}, "unloading_exponent"),
    ],
)
def test_non_physical_parameters_are_rejected(change, match):
    with pytest.raises(ValueError, match=match):
        dc.replace(MicroRobotParameters(), **change).validate()
    with pytest.raises(ValueError, match=match):
        MicroRobotModel(dc.replace(MicroRobotParameters(), **change))
