"""Timoshenko beam bond: guided shear, pure bending, axial and twist against beam theory, the
Euler–Bernoulli limit of a slender beam and Cowper's shear coefficient."""

import math

import pytest

from granum.models.bond import BeamBond, beam_bond_update, shear_coefficient

YOUNGS = 1.0e8  # Pa (a soft straw wall)
POISSON = 0.3
RADIUS = 1.0e-3  # sphere radius, m; R̄ = R with λ̄ = 1
LENGTH = 2.0e-3  # touching spheres: L = 2R, a stubby beam where shear matters (Φ ≈ 2.2)
DT = 1.0e-6
STEPS = 100
X = (1.0, 0.0, 0.0)
ZERO = (0.0, 0.0, 0.0)
ROUND_OFF = 1e-12  # STEPS equal increments: ≤ STEPS ulps (≈ 2e-14) of rounding, with margin

LAW = BeamBond(youngs_modulus=YOUNGS, poisson_ratio=POISSON, tensile_strength=1e6,
               shear_strength=1e6)
# the closed forms, written out here from beam theory (not read from the module)
AREA = math.pi * RADIUS**2
INERTIA = math.pi * RADIUS**4 / 4.0
POLAR = math.pi * RADIUS**4 / 2.0
SHEAR_MODULUS = YOUNGS / (2.0 * (1.0 + POISSON))
KAPPA = 6.0 * (1.0 + POISSON) / (7.0 + 6.0 * POISSON)  # Cowper 1966, solid circle
PHI = 12.0 * YOUNGS * INERTIA / (KAPPA * SHEAR_MODULUS * AREA * LENGTH**2)


def drive(velocity=ZERO, angular_velocity=ZERO):
    stiffnesses = LAW.stiffnesses(LAW.bond_radius(RADIUS, RADIUS), LENGTH)
    state = (0.0,) * 8 + X
    for _ in range(STEPS):
        out = beam_bond_update(*X, *velocity, *angular_velocity, 0.0, DT, *stiffnesses, RADIUS,
                               *state)
        state = out[:11]
    return state, out[11], out[12]


def test_guided_shear_gives_timoshenko_force():
    offset = 1.0e-6  # m, ends offset without rotating (clamped–clamped, guided)
    state, _, tau = drive(velocity=(0.0, 0.0, offset / (STEPS * DT)))
    expected = 12.0 * YOUNGS * INERTIA / (LENGTH**3 * (1.0 + PHI)) * offset
    assert state[3] == pytest.approx(-expected, rel=ROUND_OFF)
    assert tau == pytest.approx(expected / AREA, rel=ROUND_OFF)
    assert PHI == pytest.approx(2.2, abs=0.05)  # shear halves the stubby bond's stiffness


def test_pure_end_rotation_gives_e_i_theta_over_l():
    rotation = 1.0e-3  # rad, relative end rotation about y (uniform moment)
    state, sigma, _ = drive(angular_velocity=(0.0, rotation / (STEPS * DT), 0.0))
    assert state[6] == pytest.approx(-YOUNGS * INERTIA * rotation / LENGTH, rel=ROUND_OFF)
    # rim strain R̄ θ / L, so σ = E R̄ θ / L
    assert sigma == pytest.approx(YOUNGS * RADIUS * rotation / LENGTH, rel=ROUND_OFF)


def test_axial_and_twist_stiffness():
    stretch = 1.0e-7
    state, sigma, _ = drive(velocity=(stretch / (STEPS * DT), 0.0, 0.0))
    assert state[0] == pytest.approx(-YOUNGS * AREA * stretch / LENGTH, rel=ROUND_OFF)
    assert sigma == pytest.approx(YOUNGS * stretch / LENGTH, rel=ROUND_OFF)  # σ = E ε
    twist = 1.0e-3
    state, _, tau = drive(angular_velocity=(twist / (STEPS * DT), 0.0, 0.0))
    assert state[4] == pytest.approx(-SHEAR_MODULUS * POLAR * twist / LENGTH, rel=ROUND_OFF)
    assert tau == pytest.approx(SHEAR_MODULUS * RADIUS * twist / LENGTH, rel=ROUND_OFF)


def test_slender_beam_reaches_euler_bernoulli():
    ratios = []
    for slenderness in (10.0, 100.0, 1000.0):
        length = slenderness * RADIUS
        phi = LAW.shear_deformation(RADIUS, length)
        shear = LAW.stiffnesses(RADIUS, length)[1]
        euler_bernoulli = 12.0 * YOUNGS * INERTIA / length**3
        ratios.append(shear / euler_bernoulli)
        # Φ = 3 (E/G) (R̄/L)² / κ falls as L⁻²: the same constant at every length (round-off)
        assert phi * slenderness**2 == pytest.approx(3.0 * 2.0 * (1.0 + POISSON) / KAPPA,
                                                     rel=1e-12)
    # 1 / (1 + Φ): Φ = 8.8e-2, 8.8e-4, 8.8e-6 at L/R̄ = 10, 100, 1000
    assert ratios[0] < ratios[1] < ratios[2] < 1.0
    assert ratios[2] == pytest.approx(1.0, abs=1e-5)  # Φ = 8.8e-6 at L = 1000 R̄
    assert 1.0 - ratios[0] == pytest.approx(0.081, abs=0.002)  # Φ/(1+Φ) with Φ = 0.088


def test_cowper_shear_coefficient():
    assert shear_coefficient(0.0) == pytest.approx(6.0 / 7.0, rel=1e-15)
    assert shear_coefficient(0.3) == pytest.approx(7.8 / 8.8, rel=1e-15)
    assert shear_coefficient(0.5) == pytest.approx(0.9, rel=1e-15)  # the incompressible limit
    assert LAW.shear_modulus == pytest.approx(SHEAR_MODULUS, rel=1e-15)
