"""The eight particle-impact benchmarks of Chung & Ooi (2011), "Benchmark tests for verifying
discrete element modelling codes at particle impact level", Granular Matter 13:643–656.

Parameters. Tests 1–4 use the paper's materials and conditions as transcribed in Yade's example
scripts of these benchmarks (Angelidakis, Chareyre & Caulk 2023, "Test1.py"–"Test4.py"): glass and
limestone (test 1), aluminium and magnesium alloys (2), alumina and cast iron (3), alumina and
aluminium alloy with μ = 0.092 and e = 0.98 (4, after the experiments of Kharaz et al. 2001,
Powder Technol. 120:281). Tests 5–8 follow PySPH's reproduction of the paper
(``pysph/examples/dem``): steel and polyethylene, v_n = 5 m/s, μ = 0.3, e = 1 (5); aluminium
alloy, nylon and copper spheres of R = 0.1 m at 0.2 m/s, μ = 0.4, e = 0.5 (6–8). The paper
itself was not available here. Where the sources gave no value or an odd one, a plausible value
is used and said so in the test: the radius of test 5 (PySPH: 10 µm; 10 mm here), the
tangential velocity of test 6 (0.5 m/s), a free large sphere in test 8. The rigid-body results
the oblique tests assert do not depend on radius, modulus or density.

What is compared:
- elastic normal impacts (1, 2, 8): the Hertz maximum overlap, maximum force and contact
  duration, and the rebound speed, within the issue's 0.5 %;
- restitution (3): the engine against an accurate integration of the same force law;
- oblique impacts (4–8): rigid-body impulse theory with Coulomb friction where the contact
  slides throughout the impact (|u₀|/v_n ≥ 7/2 μ (1 + e)); there the tangential impulse is
  exactly μ × the normal impulse. The normal restitution in these formulas is the one the
  engine produced (measured from the same run): the impulse theory takes e as an input, and how
  well each normal law realises a requested e is tested in test_restitution.py. In the sticking
  regime rigid-body theory does not apply to compliant spheres (Maw, Barber & Fawcett 1976,
  Wear 38:101): there the tests use the Coulomb bound |J_t| ≤ μ J_n, exact invariants
  (rolling or counter-rotating contacts that do not slip), the exact no-slip solution of the
  linear spring model, and an accurate no-slip integration of Hertz–Mindlin at small incidence.

Tolerances: the issue's 0.5 % for every analytic quantity. With ≥ 500 steps per contact the
integration error of velocity Verlet on these smooth elastic impacts is ~1e-6 (measured), so a
failure points to wrong physics, not to the time step.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import granum as gr
from granum.materials import damping_ratio_from_restitution
from granum.models.contact.hertz import damping_scale, hertz_normal_force

from . import reference as ref
from .impact import pair_impact, wall_impact

TOL = 0.005  # the criterion for analytic quantities (0.5 %)

# Table 1 of Chung & Ooi (2011), via the Yade transcription (see the module docstring)
GLASS = gr.Material("glass", density=2800.0, youngs_modulus=4.8e10, poisson_ratio=0.20)
LIMESTONE = gr.Material("limestone", density=2500.0, youngs_modulus=2.0e10, poisson_ratio=0.25)
AL_ALLOY_2 = gr.Material("al_alloy", density=2699.0, youngs_modulus=7.0e10, poisson_ratio=0.30)
MG_ALLOY = gr.Material("mg_alloy", density=1800.0, youngs_modulus=4.0e10, poisson_ratio=0.35)
ALUMINA = gr.Material("alumina", density=4000.0, youngs_modulus=3.8e11, poisson_ratio=0.23)
CAST_IRON = gr.Material("cast_iron", density=7000.0, youngs_modulus=1.0e11, poisson_ratio=0.25)
AL_ALLOY = gr.Material("al_alloy", density=2700.0, youngs_modulus=7.0e10, poisson_ratio=0.33)
# tests 5-8, via PySPH's scripts (copper's modulus there reads 1.2e11, aluminium's 7e11 in one
# script: a typo for the 7e10 of tests 2 and 4, used here)
STEEL = gr.Material("steel", density=7850.0, youngs_modulus=2.08e11, poisson_ratio=0.30)
POLYETHYLENE = gr.Material("polyethylene", density=1400.0, youngs_modulus=1.0e9,
                           poisson_ratio=0.40)
NYLON = gr.Material("nylon", density=1000.0, youngs_modulus=2.5e9, poisson_ratio=0.40)
COPPER = gr.Material("copper", density=8900.0, youngs_modulus=1.2e11, poisson_ratio=0.35)

STEPS_PER_CONTACT = 500


def rel(measured, expected):
    return abs(measured - expected) / abs(expected)


def modulus(material):
    return material.youngs_modulus


def plane_hertz(material, radius, speed):
    """Hertz prediction for a sphere on the rigid plane (R* = R, m* = m, E* = E / (1 - ν²))."""
    mass = ref.sphere_mass(radius, material.density)
    return ref.hertz_impact(speed, radius, mass,
                            ref.effective_modulus(material.youngs_modulus,
                                                  material.poisson_ratio)), mass


def contact_point_slip(velocity, angular_velocity, radius):
    """Velocity of the lowest point of a sphere on the floor (z = 0): v + ω × (-R ẑ)."""
    return np.asarray(velocity) + np.cross(angular_velocity, [0.0, 0.0, -radius])


def check_sliding_plane_rebound(v0, w0, v1, w1, radius, friction):
    """Compare a measured rebound from the floor with impulse theory (sliding throughout)."""
    restitution = v1[2] / -v0[2]
    pv, pw, ratio = ref.plane_impact_sliding(v0, w0, [0.0, 0.0, 1.0], radius, restitution,
                                             friction)
    assert ratio >= ref.sliding_threshold(restitution, friction)
    scale_v = np.linalg.norm(v0)
    # each component of v' and Rω' against theory, relative to the impact speed
    assert np.abs(v1 - pv).max() <= TOL * abs(pv[np.abs(pv).argmax()])
    assert np.abs(radius * (w1 - pw)).max() <= TOL * radius * np.abs(pw).max() + 1e-12 * scale_v
    return restitution, pv, pw


# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("material", [GLASS, LIMESTONE], ids=lambda m: m.name)
def test_1_elastic_normal_impact_of_two_identical_spheres(material):
    """Test 1: two identical spheres, R = 0.01 m, meet head-on at ±10 m/s (e = 1).

    Hertz with R* = R/2, m* = m/2, E* = E / (2 (1 - ν²)); the relative speed is 20 m/s."""
    radius, speed = 0.010, 10.0
    mass = ref.sphere_mass(radius, material.density)
    hertz = ref.hertz_impact(2.0 * speed, radius / 2.0, mass / 2.0,
                             ref.effective_modulus(modulus(material), material.poisson_ratio,
                                                   modulus(material), material.poisson_ratio))
    dt = hertz["contact_time"] / STEPS_PER_CONTACT
    gap = 2.0 * speed * dt * 10.5  # the spheres start gap/2 apart: five steps of approach
    velocities, _, log, _, _ = pair_impact(
        [material, material], [radius, radius],
        [[-radius - gap / 4, 0.0, 0.0], [radius + gap / 4, 0.0, 0.0]],
        [[speed, 0.0, 0.0], [-speed, 0.0, 0.0]], restitution=1.0, friction=0.35, dt=dt,
        duration=1.5 * hertz["contact_time"], record=True)
    assert rel(log.max_overlap(), hertz["max_overlap"]) <= TOL
    assert rel(log.max_force(), hertz["max_force"]) <= TOL
    assert rel(log.contact_time(), hertz["contact_time"]) <= TOL
    # elastic: each sphere rebounds at its impact speed, head-on, without spin
    assert rel(-velocities[0, 0], speed) <= TOL and rel(velocities[1, 0], speed) <= TOL
    assert np.abs(velocities[:, 1:]).max() <= 1e-9 * speed


@pytest.mark.parametrize("material", [AL_ALLOY_2, MG_ALLOY], ids=lambda m: m.name)
def test_2_elastic_normal_impact_of_a_sphere_with_a_rigid_plane(material):
    """Test 2: a sphere of R = 0.1 m hits a rigid plane at 0.2 m/s (e = 1)."""
    radius, speed = 0.10, 0.2
    hertz, _ = plane_hertz(material, radius, speed)
    dt = hertz["contact_time"] / STEPS_PER_CONTACT
    velocity, spin, log, sim = wall_impact(material, radius, [0.0, 0.0, -speed],
                                           restitution=1.0, friction=0.0, dt=dt,
                                           duration=1.5 * hertz["contact_time"], record=True)
    assert rel(log.max_overlap(), hertz["max_overlap"]) <= TOL
    assert rel(log.max_force(), hertz["max_force"]) <= TOL
    assert rel(log.contact_time(), hertz["contact_time"]) <= TOL
    assert rel(velocity[2], speed) <= TOL
    # Newton's third law at the wall: at every step the wall's load is the opposite of the
    # sphere's contact force (to round-off)
    wall = np.asarray(log.wall_force)
    assert np.abs(wall[:, 2] + np.asarray(log.normal_force)).max() <= 1e-12 * hertz["max_force"]
    assert np.abs(wall[:, :2]).max() <= 1e-12 * hertz["max_force"]


@pytest.mark.parametrize("material", [ALUMINA, CAST_IRON], ids=lambda m: m.name)
def test_3_normal_contact_with_different_restitution_coefficients(material):
    """Test 3: R = 2.5 mm at 3.9 m/s on a rigid plane, e ∈ {0.2, 0.4, 0.6, 0.8, 1.0}.

    Hertz–Mindlin's damping (Tsuji et al. 1992; β from the linear-oscillator map, no attraction)
    does not return exactly the requested e for a Hertzian spring whose dashpot may not pull:
    the produced e is compared with an accurate integration of the same force law
    (reference.reference_restitution), and with the exact e = 1.

    Tolerance: the engine's error is first order in dt (the dashpot sees the half-step
    velocity); measured 3.8e-4 at e = 0.2 with 500 steps per contact, halving with dt. The
    bound used, β ω dt (1 + e) with ω = π / t_c, is the first-order estimate of that lag
    (c dt / 2m* times the velocity change (1 + e) v, c = 2 β m* ω): 3.4e-3 at e = 0.2."""
    radius, speed = 0.0025, 3.9
    hertz, mass = plane_hertz(material, radius, speed)
    dt = hertz["contact_time"] / STEPS_PER_CONTACT
    modulus_eff = ref.effective_modulus(modulus(material), material.poisson_ratio)
    produced = []
    for e in (0.2, 0.4, 0.6, 0.8, 1.0):
        velocity, _, _, _ = wall_impact(material, radius, [0.0, 0.0, -speed], restitution=e,
                                        friction=0.0, dt=dt,
                                        duration=3.0 * hertz["contact_time"])
        measured = velocity[2] / speed
        beta = damping_ratio_from_restitution(e)
        expected = ref.reference_restitution(hertz_normal_force.py_func,
                                             (modulus_eff, damping_scale(2.0 * modulus_eff, beta)),
                                             False, speed, radius, mass,
                                             hertz["contact_time"])["restitution"]
        bound = beta * math.pi / STEPS_PER_CONTACT * (1.0 + e) + 1e-9
        assert abs(measured - expected) <= bound, (e, measured, expected)
        produced.append(measured)
    assert rel(produced[-1], 1.0) <= TOL
    # more damping, less rebound: the produced restitution rises with the requested one
    assert np.all(np.diff(produced) > 0.0)


# ---------------------------------------------------------------------------------------------
TEST4_ANGLES = (5.0, 10.0, 20.0, 30.0, 35.0, 40.0, 50.0, 60.0, 70.0, 80.0, 85.0)
TEST4 = {"radius": 0.0025, "speed": 3.9, "friction": 0.092, "restitution": 0.98}


@pytest.mark.parametrize("material", [ALUMINA, AL_ALLOY], ids=lambda m: m.name)
def test_4_oblique_impact_with_a_plane_at_constant_resultant_velocity(material):
    """Test 4: R = 2.5 mm, |v| = 3.9 m/s at incidence θ from the normal (5°–85°),
    μ = 0.092, e = 0.98, no initial spin.

    Sliding throughout (tan θ ≥ 7/2 μ (1 + e), θ ≥ 32.5°): tangential restitution
    e_t = v_t'/v_t = 1 - μ (1 + e) / tan θ, rebound spin |ω'| = 5 μ (1 + e) v_n / (2 R) and
    contact-patch rebound angle tan θ' = (tan θ - 7/2 μ (1 + e)) / e, all within 0.5 %. (The
    engine caps the tangential force at μ F_n at every step, so in this regime the discrete
    impulses obey the theory exactly: measured deviations are round-off, ~1e-14.)

    Sticking regime (θ < 32.5°): a compliant sphere does not simply roll off as rigid-body
    theory says (e_t = 5/7): its tangential spring oscillates during the contact (Maw et al.
    1976; see the no-slip test below). Checked here: Coulomb, |J_t| ≤ μ J_n, at every angle,
    and the normal restitution does not depend on θ (the normal law does not see the
    tangential motion), to 1e-5."""
    radius, speed = TEST4["radius"], TEST4["speed"]
    friction, restitution = TEST4["friction"], TEST4["restitution"]
    hertz, _ = plane_hertz(material, radius, speed)
    dt = hertz["contact_time"] / STEPS_PER_CONTACT
    threshold = ref.sliding_threshold(restitution, friction)
    normal_restitutions = []
    sliding = 0
    for degrees in TEST4_ANGLES:
        theta = math.radians(degrees)
        v0 = np.array([speed * math.sin(theta), 0.0, -speed * math.cos(theta)])
        v1, w1, _, _ = wall_impact(material, radius, v0, restitution=restitution,
                                   friction=friction, dt=dt,
                                   duration=3.0 * hertz["contact_time"])
        vn = -v0[2]
        e_n = v1[2] / vn
        normal_restitutions.append(e_n)
        # Coulomb: the tangential impulse never exceeds μ times the normal one
        impulse_ratio = abs(v1[0] - v0[0]) / (v1[2] - v0[2])
        assert impulse_ratio <= friction * (1.0 + 1e-9)
        if math.tan(theta) >= threshold * (1.0 + 1e-3):
            sliding += 1
            check_sliding_plane_rebound(v0, np.zeros(3), v1, w1, radius, friction)
            tangential_restitution = v1[0] / v0[0]
            assert rel(tangential_restitution,
                       1.0 - friction * (1.0 + e_n) / math.tan(theta)) <= TOL
            assert rel(abs(w1[1]), 2.5 * friction * (1.0 + e_n) * vn / radius) <= TOL
            slip = contact_point_slip(v1, w1, radius)[0]
            assert rel(math.atan2(slip, v1[2]),
                       math.atan((math.tan(theta) - 3.5 * friction * (1.0 + e_n)) / e_n)) <= TOL
    assert sliding == 7
    assert np.ptp(normal_restitutions) <= 1e-5


@pytest.mark.parametrize("material", [ALUMINA, AL_ALLOY], ids=lambda m: m.name)
def test_4_no_slip_limit_of_hertz_mindlin(material):
    """Test 4's sphere at a grazing θ = 0.25°, where Coulomb's limit is reached only in the last
    instants of the contact: the contact-point slip after the impact, u'/u₀, equals an accurate
    no-slip integration of the same Hertz and Mindlin laws (reference.plane_impact_no_slip)
    within 0.5 %. u'/u₀ ≈ 0.95 (alumina) and 0.86 (aluminium alloy) instead of rigid-body
    theory's 0 (rolling off): the tangential spring goes through nearly a whole oscillation
    while the sphere is in contact (Maw, Barber & Fawcett 1976).

    Tolerance: the reference's own error from ignoring the final slip is bounded by
    (7/2) ∫ max(|F_t| - μ F_n, 0) dt / m, asserted below 0.1 % of u₀; the engine's
    discretisation error is first order in dt, measured 0.07 % (alumina) and 0.05 %
    (aluminium alloy) at 2000 steps per contact (0.3 % at 500)."""
    radius, speed = TEST4["radius"], TEST4["speed"]
    friction, restitution = TEST4["friction"], TEST4["restitution"]
    hertz, mass = plane_hertz(material, radius, speed)
    dt = hertz["contact_time"] / 2000
    theta = math.radians(0.25)
    v0 = np.array([speed * math.sin(theta), 0.0, -speed * math.cos(theta)])
    v1, w1, _, _ = wall_impact(material, radius, v0, restitution=restitution, friction=friction,
                               dt=dt, duration=3.0 * hertz["contact_time"])
    shear = material.youngs_modulus / (2.0 * (1.0 + material.poisson_ratio))
    shear_eff = shear / (2.0 - material.poisson_ratio)  # rigid plane: G* = G / (2 - ν)
    beta = damping_ratio_from_restitution(restitution)
    modulus_eff = ref.effective_modulus(modulus(material), material.poisson_ratio)

    def stiffness(overlap):  # Mindlin: k_t = 8 G* √(R* δ)
        return 8.0 * shear_eff * math.sqrt(radius * overlap)

    def damping(overlap):  # the same restitution damping as the normal law's
        return 2.0 * math.sqrt(5.0 / 6.0) * beta * math.sqrt(stiffness(overlap) * mass)

    normal = (modulus_eff, damping_scale(2.0 * modulus_eff, beta))
    limit = ref.plane_impact_no_slip(hertz_normal_force.py_func, normal, stiffness,
                                     damping, -v0[2], v0[0], radius, mass,
                                     hertz["contact_time"], friction=friction)
    assert 3.5 * limit["excess"] / mass <= 0.2 * TOL * v0[0]
    slip = contact_point_slip(v1, w1, radius)[0]
    assert abs(slip / v0[0] - limit["slip_after"]) <= TOL


def test_4_sticking_regime_of_the_linear_model_is_exact():
    """No-slip benchmark with an exact solution: a linear spring k_n and a tangential spring of
    k_t = 2/7 k_n (granum.LinearTangential's default) make the contact point of a solid sphere
    on a plane oscillate at the normal frequency, since (2/7) m u̇ = F_t = -k_t ξ (Schäfer,
    Dippel & Wolf 1996, J. Phys. I France 6:5). Both springs load and unload in the same half
    period with F_t / F_n = (2/7) u₀ / v_n, so the contact sticks throughout when
    tan θ ≤ 7/2 μ, and the contact-point velocity comes out exactly reversed, u' = -u₀. With
    no initial spin: Δv_t = (2/7) Δu = -4/7 u₀ and R ω'_y = v_t' - u' = 10/7 u₀.
    Elastic (e = 1: no dashpots); test 4's alumina sphere, μ = 0.092, θ = 5°, 10°, 17°
    (tan θ up to 3.34 μ). Tolerance 0.5 % (the issue's); the measured error is ~1e-8."""
    material = ALUMINA
    radius, speed, friction = 0.0025, 3.9, 0.092
    mass = ref.sphere_mass(radius, material.density)
    stiffness = 1.0e6
    contact_time = math.pi * math.sqrt(mass / stiffness)
    dt = contact_time / STEPS_PER_CONTACT
    model = gr.ContactModel(normal=gr.Linear(stiffness=stiffness),
                            tangential=gr.LinearTangential())
    for degrees in (5.0, 10.0, 17.0):
        theta = math.radians(degrees)
        assert math.tan(theta) <= 3.5 * friction
        v0 = np.array([speed * math.sin(theta), 0.0, -speed * math.cos(theta)])
        v1, w1, _, _ = wall_impact(material, radius, v0, restitution=1.0, friction=friction,
                                   dt=dt, duration=2.0 * contact_time, contact=model,
                                   allow_large_time_step=True)
        u0 = v0[0]
        slip = contact_point_slip(v1, w1, radius)
        assert rel(slip[0], -u0) <= TOL
        assert rel(v1[0], v0[0] - 4.0 / 7.0 * u0) <= TOL
        assert rel(radius * w1[1], 10.0 / 7.0 * u0) <= TOL
        assert rel(v1[2], -v0[2]) <= TOL


# ---------------------------------------------------------------------------------------------
def test_5_oblique_impact_at_constant_normal_and_varying_tangential_velocity():
    """Test 5: v_n = 5 m/s, v_t from 0.5 to 50 m/s, μ = 0.3, e = 1, steel and polyethylene
    (radius 10 mm assumed: the normalised results do not depend on it).

    In Chung & Ooi's normalised variables, ψ = v_t / (μ v_n): sliding throughout for
    ψ ≥ 7/2 (1 + e) = 7, where the normalised rebound spin R ω' / (μ v_n) = -5/2 (1 + e) = -5
    is constant and the normalised contact-point rebound velocity
    u' / (μ v_n) = ψ - 7/2 (1 + e) grows linearly, all within 0.5 %. Below, Coulomb's bound."""
    radius, normal, friction = 0.010, 5.0, 0.3
    for material in (STEEL, POLYETHYLENE):
        hertz, _ = plane_hertz(material, radius, normal)
        dt = hertz["contact_time"] / STEPS_PER_CONTACT
        for tangential in (0.5, 2.5, 5.0, 12.5, 25.0, 50.0):
            v0 = np.array([tangential, 0.0, -normal])
            v1, w1, _, _ = wall_impact(material, radius, v0, restitution=1.0,
                                       friction=friction, dt=dt,
                                       duration=2.0 * hertz["contact_time"])
            e_n = v1[2] / normal
            assert rel(e_n, 1.0) <= TOL
            psi = tangential / (friction * normal)
            assert abs(v1[0] - v0[0]) / (v1[2] + normal) <= friction * (1.0 + 1e-9)
            if psi >= 3.5 * (1.0 + e_n) * (1.0 + 1e-3):
                check_sliding_plane_rebound(v0, np.zeros(3), v1, w1, radius, friction)
                # spin about -y for motion along +x on a floor (lowest point pushed back)
                assert rel(radius * w1[1] / (friction * normal), 2.5 * (1.0 + e_n)) <= TOL
                slip = contact_point_slip(v1, w1, radius)[0]
                assert rel(slip / (friction * normal), psi - 3.5 * (1.0 + e_n)) <= TOL


def test_6_oblique_impact_with_different_initial_angular_velocities():
    """Test 6: a sphere (R = 0.1 m, aluminium alloy and nylon) hits the plane at v_n = 0.2 m/s
    and v_t = 0.5 m/s (assumed) with spins ω_y from -20 to 20 rad/s; μ = 0.4, e = 0.5.

    The friction force opposes the slip of the contact point u₀ = v_t - R ω_y, not the motion
    of the centre: with enough top spin (R ω_y > v_t) friction pushes the sphere forward.
    Sliding throughout (|u₀| ≥ 7/2 μ (1 + e) v_n = 0.42 m/s): impulse theory within 0.5 %.
    ω_y = 5 rad/s makes u₀ = 0: a rolling sphere feels no tangential force, so v_t and ω stay
    exactly as they were (to 1e-9). Otherwise Coulomb's bound."""
    radius, normal, tangential, friction, restitution = 0.10, 0.2, 0.5, 0.4, 0.5
    for material in (AL_ALLOY, NYLON):
        hertz, _ = plane_hertz(material, radius, normal)
        dt = hertz["contact_time"] / STEPS_PER_CONTACT
        for spin in (-20.0, -5.0, 0.0, 3.0, 5.0, 10.0, 20.0):
            v0 = np.array([tangential, 0.0, -normal])
            w0 = np.array([0.0, spin, 0.0])
            v1, w1, _, _ = wall_impact(material, radius, v0, w0, restitution=restitution,
                                       friction=friction, dt=dt,
                                       duration=3.0 * hertz["contact_time"])
            e_n = v1[2] / normal
            u0 = contact_point_slip(v0, w0, radius)[0]
            assert abs(v1[0] - v0[0]) / (v1[2] + normal) <= friction * (1.0 + 1e-9)
            if u0 == 0.0:
                assert abs(v1[0] - v0[0]) <= 1e-9 * tangential
                assert abs(w1[1] - w0[1]) <= 1e-9 * abs(spin)
            elif abs(u0) >= ref.sliding_threshold(e_n, friction) * normal * (1.0 + 1e-3):
                check_sliding_plane_rebound(v0, w0, v1, w1, radius, friction)
                # friction acts against the slip: forward push when u0 < 0
                assert np.sign(v1[0] - v0[0]) == -np.sign(u0)


@pytest.mark.parametrize("material", [AL_ALLOY, COPPER], ids=lambda m: m.name)
def test_7_impact_of_two_identical_spheres_with_spin(material):
    """Test 7: two identical spheres (R = 0.1 m) meet head-on at ±0.2 m/s, μ = 0.4, e = 0.5.

    (a) Equal spin vectors ω ẑ on both: at the contact their surfaces move in opposite
        directions, slip 2 R ω; sliding throughout for 2 R ω ≥ 7/2 μ (1 + e) × 0.4 m/s
        (ω ≥ 4.2 rad/s): each sphere gains |Δv_t| = μ (1 + e) v and |Δω| = 5 μ (1 + e) v / 2R
        (impulse theory for a pair, reference.pair_impact_sliding), within 0.5 %; total linear
        momentum stays zero.
    (b) Opposite spins ±ω ẑ (counter-rotating like meshing gears): the surfaces move together,
        no slip, so no tangential force: spins and tangential velocities are unchanged to 1e-9.
    (c) Opposite tangential velocities ±v_t of the centres, no spin, sliding (2 v_t = 2.5 × the
        normal approach speed). Impulse theory assumes an instantaneous impact; here the
        centres slide past each other during the contact and the line of centres turns by
        φ ≈ 2 v_t t_c / 2R, which changes the impulses by O(φ) (measured 1.3 φ: 0.5 % at the
        paper's 0.2 m/s, where φ = 4e-3). This case therefore runs at ±0.02 m/s, φ ≈ 7e-4,
        measured deviation ≤ 0.1 %, and is held to the same 0.5 %.
    The normal restitution entering the theory is measured along the line of centres at
    separation.
    """
    radius, speed, friction, restitution = 0.10, 0.2, 0.4, 0.5
    mass = ref.sphere_mass(radius, material.density)
    modulus_eff = ref.effective_modulus(modulus(material), material.poisson_ratio,
                                        modulus(material), material.poisson_ratio)

    def collide(speed, v0, w0):
        """Spheres a few steps apart on the x axis, approaching at ±speed (+ v0, spins w0)."""
        hertz = ref.hertz_impact(2.0 * speed, radius / 2.0, mass / 2.0, modulus_eff)
        dt = hertz["contact_time"] / STEPS_PER_CONTACT
        gap = 2.0 * speed * dt * 10.5
        x = np.array([[-radius - gap / 2, 0.0, 0.0], [radius + gap / 2, 0.0, 0.0]])
        v0 = np.array([[speed, 0.0, 0.0], [-speed, 0.0, 0.0]]) + v0
        v1, w1, log, _, _ = pair_impact([material, material], [radius, radius], x, v0, w0,
                                        restitution=restitution, friction=friction, dt=dt,
                                        duration=3.0 * hertz["contact_time"], record=True)
        e_n = float((v1[1] - v1[0]) @ log.separation_normal()) / (2.0 * speed)
        return x, v0, v1, w1, e_n

    def check_sliding(x, v0, w0, v1, w1, e_n, speed):
        predicted = ref.pair_impact_sliding(x[0], v0[0], w0[0], radius, mass, x[1], v0[1],
                                            w0[1], radius, mass, e_n, friction)
        assert predicted[4] >= ref.sliding_threshold(e_n, friction)
        for got, want in ((v1[0], predicted[0]), (v1[1], predicted[2])):
            assert np.abs(got - want).max() <= TOL * np.abs(want).max()
        for got, want in ((w1[0], predicted[1]), (w1[1], predicted[3])):
            assert np.abs(got - want).max() <= TOL * np.abs(want).max()
        assert np.abs(mass * (v1[0] + v1[1])).max() <= 1e-12 * mass * speed

    for omega in (5.0, 10.0, 22.0):  # (a) same spin vector
        w0 = np.array([[0.0, 0.0, omega], [0.0, 0.0, omega]])
        x, v0, v1, w1, e_n = collide(speed, np.zeros((2, 3)), w0)
        check_sliding(x, v0, w0, v1, w1, e_n, speed)
        # each sphere's spin falls by 5 μ (1 + e) v / (2R)
        assert rel(omega - w1[0, 2], 2.5 * friction * (1.0 + e_n) * speed / radius) <= TOL
    for omega in (2.0, 10.0):  # (b) counter-rotating: no slip at the contact
        w0 = np.array([[0.0, 0.0, omega], [0.0, 0.0, -omega]])
        _, _, v1, w1, _ = collide(speed, np.zeros((2, 3)), w0)
        assert np.abs(w1 - w0).max() <= 1e-9 * omega
        assert np.abs(v1[:, 1:]).max() <= 1e-9 * speed
    slow = speed / 10.0  # (c) opposite tangential velocities
    tangential = 2.5 * slow
    shift = np.array([[0.0, tangential, 0.0], [0.0, -tangential, 0.0]])
    x, v0, v1, w1, e_n = collide(slow, shift, np.zeros((2, 3)))
    check_sliding(x, v0, np.zeros((2, 3)), v1, w1, e_n, slow)


@pytest.mark.parametrize("material", [AL_ALLOY, NYLON], ids=lambda m: m.name)
def test_8_impact_of_a_small_sphere_on_a_large_sphere(material):
    """Test 8: a sphere of R₁ = 0.1 m hits a free sphere of R₂ = 0.5 m (PySPH's 5:1; 125 times
    heavier) of the same material at rest, at 0.2 m/s.

    (a) Elastic (e = 1): Hertz with R* = R₁R₂/(R₁+R₂), m* = m₁m₂/(m₁+m₂) for the maximum
        overlap, force and duration, within 0.5 %; and the elastic exchange of momentum,
        v₁' = (m₁ - m₂)/(m₁ + m₂) v, v₂' = 2 m₁/(m₁ + m₂) v.
    (b) With spin ω₁ (μ = 0.4, e = 0.5) at 5–22 rad/s (slip R₁ ω₁ ≥ 0.42 m/s, sliding
        throughout): impulse theory for unequal spheres within 0.5 %; like a driven gear the
        large sphere starts to spin the other way (-ẑ), and friction pushes the two spheres
        sideways in opposite directions (the small one towards -y, against its surface
        motion at the contact)."""
    r1, r2, speed = 0.10, 0.50, 0.2
    m1, m2 = ref.sphere_mass(r1, material.density), ref.sphere_mass(r2, material.density)
    radius_eff, mass_eff = r1 * r2 / (r1 + r2), m1 * m2 / (m1 + m2)
    hertz = ref.hertz_impact(speed, radius_eff, mass_eff,
                             ref.effective_modulus(modulus(material), material.poisson_ratio,
                                                   modulus(material), material.poisson_ratio))
    dt = hertz["contact_time"] / STEPS_PER_CONTACT
    gap = speed * dt * 10.5
    x = np.array([[-r1 - gap, 0.0, 0.0], [r2, 0.0, 0.0]])
    v0 = np.array([[speed, 0.0, 0.0], [0.0, 0.0, 0.0]])
    v1, w1, log, _, _ = pair_impact([material, material], [r1, r2], x, v0, restitution=1.0,
                                    friction=0.4, dt=dt,
                                    duration=1.5 * hertz["contact_time"], record=True)
    assert rel(log.max_overlap(), hertz["max_overlap"]) <= TOL
    assert rel(log.max_force(), hertz["max_force"]) <= TOL
    assert rel(log.contact_time(), hertz["contact_time"]) <= TOL
    assert rel(v1[0, 0], (m1 - m2) / (m1 + m2) * speed) <= TOL
    assert rel(v1[1, 0], 2.0 * m1 / (m1 + m2) * speed) <= TOL

    friction, restitution = 0.4, 0.5
    for omega in (5.0, 10.0, 22.0):
        w0 = np.array([[0.0, 0.0, omega], [0.0, 0.0, 0.0]])
        v1, w1, log, _, _ = pair_impact([material, material], [r1, r2], x, v0, w0,
                                        restitution=restitution, friction=friction, dt=dt,
                                        duration=3.0 * hertz["contact_time"], record=True)
        e_n = float((v1[1] - v1[0]) @ log.separation_normal()) / speed
        predicted = ref.pair_impact_sliding(x[0], v0[0], w0[0], r1, m1, x[1], v0[1], w0[1], r2,
                                            m2, e_n, friction)
        assert predicted[4] >= ref.sliding_threshold(e_n, friction)
        for got, want in ((v1[0], predicted[0]), (v1[1], predicted[2]), (w1[0], predicted[1]),
                          (w1[1], predicted[3])):
            assert np.abs(got - want).max() <= TOL * np.abs(want).max()
        assert w1[1, 2] < 0.0 and v1[0, 1] < 0.0 < v1[1, 1]

