"""Coefficient of restitution produced by each damped normal law, e ∈ {0.1, 0.3, 0.5, 0.7, 0.9}.

A soybean-like sphere (R = 3.3 mm, ρ = 1200 kg/m³, E = 26 MPa, ν = 0.25: the example material
of the design notes) hits a rigid floor at 1 m/s without friction; e is measured as
-v_z' / v_z after the rebound.

References:
- Linear spring–dashpot with k_n, c_n from (t_c, e) (Schäfer, Dippel & Wolf 1996, J. Phys. I
  France 6:5, Eq. 17): with the dashpot free to pull (allow_attraction=True) the contact is a
  damped oscillator that ends at δ = 0 after half a period, and the restitution is e exactly.
- Hertz with the restitution damping of Tsuji et al. (1992) and the 2√(5/6) factor: also exact
  with attraction (Antypov & Elliott 2011, EPL 94:50004, showed that this damped Hertzian
  spring has an exact solution with a velocity-independent restitution; the integration below
  reproduces e to 1e-9).
- Kuwabara & Kono (1987): e falls with impact speed; here the dissipative constant is chosen
  (by root finding on the reference) to give each target e at 1 m/s.
- Every law, both attraction settings: an accurate integration of the same scalar force function
  (``law.force.py_func``, reference.reference_restitution; rtol 1e-10).
Clipping the force at zero ends the contact while the bodies still overlap and removes the
dashpot's pull, so the restitution rises (Thornton, Cummins & Cleary 2013, Powder Technol.
233:30): the tests check that direction for every law and e.

Tolerance (all): the engine's error is first order in dt. Velocity Verlet evaluates the dashpot
with the half-step velocity, which lags by a dt/2: the impulse error is (dt/2) ∫ c a dt ≤
(dt/2) (c_max / m*) (1 + e) v. The linear dashpot also switches on (and, with attraction, off)
between steps, each jump worth at most c v dt / 2. The bounds below are these estimates; with
2000 steps per contact they are 1.2e-4 to 3.5e-3, and the measured errors are about ten times
smaller (largest: 1.8e-4, linear with attraction at e = 0.5).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from scipy.optimize import brentq

import granum as gr
from granum.models.contact.hertz import damping_scale, hertz_normal_force
from granum.models.contact.kuwabara_kono import kuwabara_kono_normal_force
from granum.models.contact.linear import linear_normal_force

from . import reference as ref
from .impact import wall_impact

RESTITUTIONS = (0.1, 0.3, 0.5, 0.7, 0.9)
SOY = gr.Material("soybean", density=1200.0, youngs_modulus=2.6e7, poisson_ratio=0.25)
RADIUS, SPEED = 3.3e-3, 1.0
MASS = ref.sphere_mass(RADIUS, SOY.density)
MODULUS = ref.effective_modulus(SOY.youngs_modulus, SOY.poisson_ratio)
ELASTIC = ref.hertz_impact(SPEED, RADIUS, MASS, MODULUS)
CONTACT_TIME = ELASTIC["contact_time"]  # also the linear law's contact duration
STEPS_PER_CONTACT = 2000
DT = CONTACT_TIME / STEPS_PER_CONTACT


def damping_ratio(e):
    """β = -ln e / √(π² + ln² e), written out here rather than imported from the engine."""
    return -math.log(e) / math.sqrt(math.pi ** 2 + math.log(e) ** 2)


@functools.cache
def kk_constant(e):
    """Kuwabara–Kono dissipative constant A (s) that gives restitution e at 1 m/s (clipped)."""

    def miss(log_a):
        return ref.reference_restitution(kuwabara_kono_normal_force.py_func,
                                         (MODULUS, math.exp(log_a), -1.0, 0.5), False, SPEED,
                                         RADIUS, MASS, CONTACT_TIME)["restitution"] - e

    return math.exp(brentq(miss, math.log(1e-5 * CONTACT_TIME), math.log(3.0 * CONTACT_TIME),
                           xtol=1e-10))


def law(name, e, attraction):
    """(contact model, force function, its property tuple, first-order error bound on e)."""
    beta = damping_ratio(e)
    if name == "linear":
        part = gr.Linear(contact_time=CONTACT_TIME, allow_attraction=attraction)
        props = (beta, 0.0, CONTACT_TIME, -1.0)
        omega = math.pi / (CONTACT_TIME * math.sqrt(1.0 - beta ** 2))
        # lag (β ω dt (1+e)) + switch-on jump (β ω dt) + switch-off jump with attraction
        bound = beta * omega * DT * ((1.0 + e) + 1.0 + (e if attraction else 0.0))
        return (gr.ContactModel(normal=part, tangential=gr.LinearTangential()),
                linear_normal_force.py_func, props, bound)
    if name == "hertz":
        part = gr.Hertz(allow_attraction=attraction)
        # c_max / m* = 2 √(5/6) β ω_H, ω_H² = S_n(δ_max) / m* = 15/8 v² / δ_max²
        omega = math.sqrt(15.0 / 8.0) * SPEED / ELASTIC["max_overlap"]
        bound = math.sqrt(5.0 / 6.0) * beta * omega * DT * (1.0 + e)
        return (gr.ContactModel(normal=part, tangential=gr.Mindlin()),
                hertz_normal_force.py_func, (MODULUS, damping_scale(2.0 * MODULUS, beta)),
                bound)
    if name == "kuwabara_kono":
        constant = kk_constant(e)
        part = gr.KuwabaraKono(dissipative_constant=constant, allow_attraction=attraction)
        # c_n √δ_max / m*, c_n = 3/2 A k_n, k_n = 4/3 E* √R*
        viscous = 1.5 * constant * 4.0 / 3.0 * MODULUS * math.sqrt(RADIUS)
        bound = 0.5 * DT * viscous * math.sqrt(ELASTIC["max_overlap"]) / MASS * (1.0 + e)
        return (gr.ContactModel(normal=part, tangential=gr.Mindlin()),
                kuwabara_kono_normal_force.py_func, (MODULUS, constant, -1.0, 0.5), bound)
    raise ValueError(name)


@functools.cache
def engine_restitution(name, e, attraction, speed=SPEED):
    model, _, _, _ = law(name, e, attraction)
    velocity, _, _, _ = wall_impact(SOY, RADIUS, [0.0, 0.0, -speed], restitution=e,
                                    friction=0.0, dt=DT * (SPEED / speed) ** 0.2,
                                    duration=12.0 * CONTACT_TIME * (SPEED / speed) ** 0.2,
                                    contact=model)
    return velocity[2] / speed


@functools.cache
def reference_value(name, e, attraction, speed=SPEED):
    _, function, props, _ = law(name, e, attraction)
    return ref.reference_restitution(function, props, attraction, speed, RADIUS, MASS,
                                     CONTACT_TIME)["restitution"]


LAWS = ("linear", "hertz", "kuwabara_kono")


@pytest.mark.parametrize("e", RESTITUTIONS)
def test_linear_spring_dashpot_with_attraction_returns_e_exactly(e):
    """Linear law, contact_time given, allow_attraction=True: e_measured = e within the
    first-order bound 2 β ω dt (1 + e) + ... (module docstring; 1e-4 to 6e-4 here); the
    reference integration returns e to 1e-8 (the map is exact)."""
    _, _, _, bound = law("linear", e, True)
    assert abs(reference_value("linear", e, True) - e) <= 1e-8
    assert abs(engine_restitution("linear", e, True) - e) <= bound


@pytest.mark.parametrize("e", RESTITUTIONS)
def test_hertz_damping_with_attraction_returns_e_exactly(e):
    """Hertz with Tsuji damping and the 2√(5/6) factor, allow_attraction=True: the restitution
    is e (Antypov & Elliott 2011), reference to 1e-7, engine within its bound."""
    _, _, _, bound = law("hertz", e, True)
    assert abs(reference_value("hertz", e, True) - e) <= 1e-7
    assert abs(engine_restitution("hertz", e, True) - e) <= bound


@pytest.mark.parametrize("attraction", [False, True], ids=["clipped", "attraction"])
@pytest.mark.parametrize("name", LAWS)
def test_restitution_matches_accurate_integration_of_the_law(name, attraction):
    """Every law and attraction setting, e ∈ {0.1, ..., 0.9}: engine = reference within the
    first-order bound."""
    for e in RESTITUTIONS:
        _, _, _, bound = law(name, e, attraction)
        measured = engine_restitution(name, e, attraction)
        expected = reference_value(name, e, attraction)
        assert abs(measured - expected) <= bound, (e, measured, expected, bound)


@pytest.mark.parametrize("name", LAWS)
def test_clipping_the_force_at_zero_raises_the_restitution(name):
    """A dashpot that may not pull returns more energy: e(clipped) > e(attraction) for every
    e, by more than the two error bounds together (so the difference is resolved)."""
    for e in RESTITUTIONS:
        clipped = engine_restitution(name, e, False)
        pulled = engine_restitution(name, e, True)
        margin = law(name, e, False)[3] + law(name, e, True)[3]
        assert clipped - pulled > margin, (e, clipped, pulled)
        assert reference_value(name, e, False) > reference_value(name, e, True)


@pytest.mark.parametrize("e", [0.3, 0.7])
def test_hertz_restitution_does_not_depend_on_impact_speed(e):
    """Tsuji damping (c ∝ δ^{1/4}) makes the restitution of a Hertzian contact independent of
    the impact speed (Tsuji et al. 1992; Antypov & Elliott 2011): at 0.1, 1 and 10 m/s the
    clipped law's e agrees within the error bounds (dt scaled with t_c ∝ v^{-1/5})."""
    _, _, _, bound = law("hertz", e, False)
    values = [engine_restitution("hertz", e, False, speed) for speed in (0.1, 1.0, 10.0)]
    assert np.ptp(values) <= 2.0 * bound
    assert abs(reference_value("hertz", e, False, 0.1)
               - reference_value("hertz", e, False, 10.0)) <= 1e-8


def test_kuwabara_kono_restitution_falls_with_impact_speed():
    """Kuwabara–Kono: 1 - e grows as v^{1/5} for weak dissipation (Kuwabara & Kono 1987;
    Brilliantov et al. 1996, Phys. Rev. E 53:5382; Schwager & Pöschel 1998, Phys. Rev. E 57:650,
    whose expansion e = 1 - C₁ x + C₂ x² with x ∝ A v^{1/5}, C₂/C₁² ≈ 0.60, puts the next-order
    correction to the exponent at ~0.6 (1 - e)/ln 10 ≈ 0.003 for 1 - e ≈ 0.01 here).
    The dissipative constant giving e = 0.99 at 1 m/s is used at 0.1 and 10 m/s; the measured
    exponent d ln(1-e) / d ln v is 0.2 within 0.01 and e falls monotonically."""
    e = 0.99
    values = [engine_restitution("kuwabara_kono", e, False, speed) for speed in (0.1, 1.0, 10.0)]
    assert values[0] > values[1] > values[2]
    exponent = math.log((1.0 - values[2]) / (1.0 - values[0])) / math.log(100.0)
    assert abs(exponent - 0.2) <= 0.01
