"""Physics checks of the bonded particle model through the engine (issue #11, "Checks"): two
bonded spheres and cantilever chains run with ``Simulation.run``, their settled displacements,
rotations and break loads against the bonds' closed forms and Timoshenko beam theory.

The law-level tests (tests/models/bond/) call the pure update functions; these go through the
whole step: the bond pass, the lever arms of its forces, the mass damping, ``fix_particles``,
``set_external_load``, the integrator and the breakage records.

Set-up shared by every check here: spheres of radius R = 1 mm, centres 2.02 R apart, so their
surfaces are 0.02 R apart and the ordinary contact law (Hertz–Mindlin) never acts beside an
intact bond (the bonds are made with add_bonds' default tolerance 0.05 R); zero gravity; the
loads are small (strains ~1e-5 to 1e-3), so the geometric non-linearity of the large-rotation
update is of order (strain)² and below every tolerance. Quasi-static states are reached with the
mass damping ``sim.bonds.mass_damping`` γ: an undamped structure would oscillate about the static
state (up to twice the static deflection); with γ a mode of angular frequency ω decays at rate
γ/2 (ω > γ/2) or ~ω²/γ (overdamped), so γ ≈ 2 ω_lowest with ~25/ω_lowest of simulated time
settles to < 1e-9 of the load step (the step counts are set from that).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import granum as gr

R = 1e-3  # sphere radius (m)
SPACING = 2.02 * R  # centre distance: a 0.02 R gap, so no contact acts beside the bond
LEVER = 0.5 * SPACING  # bond centre to either sphere centre (equal spheres)
DENSITY = 1000.0
E_BOND, NU_BOND = 1e8, 0.3  # the beam bond's material
G_BOND = E_BOND / (2.0 * (1.0 + NU_BOND))
KAPPA = 6.0 * (1.0 + NU_BOND) / (7.0 + 6.0 * NU_BOND)  # Cowper (1966), solid circle
AREA, INERTIA = math.pi * R**2, math.pi * R**4 / 4.0  # bond section, R̄ = R (λ̄ = 1)
POLAR = 2.0 * INERTIA
STRONG = 1e12  # strengths (Pa) no stiffness check comes near
CONTACT = gr.Material("grain", DENSITY, 1e7, 0.3)  # the contact law's material (Hertz–Mindlin)


def beam_law(tensile=STRONG, shear=STRONG):
    return gr.BeamBond(youngs_modulus=E_BOND, poisson_ratio=NU_BOND, tensile_strength=tensile,
                       shear_strength=shear)


def parallel_law(tensile=STRONG, shear=STRONG):
    """The parallel bond with the beam's equivalent stiffness per area k̄_n = E/L, k̄_s = G/L
    (L = the centre spacing): then K_n = E A/L, K_b = E I/L and K_t = G J/L equal the beam's,
    and K_s = k̄_s A = G A/L is a pure-shear spring (no bending part, shear coefficient 1)."""
    return gr.ParallelBond(normal_stiffness=E_BOND / SPACING, shear_stiffness=G_BOND / SPACING,
                           tensile_strength=tensile, shear_strength=shear)


def closed_form(kind: str) -> dict:
    """The four stiffnesses (K_n, K_s N/m; K_t, K_b N m/rad) written out from the papers'
    formulas, independently of the laws' own ``stiffnesses``."""
    if kind == "beam":  # Timoshenko beam of length L = SPACING (docs/bonds.md)
        phi = 12.0 * E_BOND * INERTIA / (KAPPA * G_BOND * AREA * SPACING**2)
        return {"axial": E_BOND * AREA / SPACING,
                "shear": 12.0 * E_BOND * INERTIA / (SPACING**3 * (1.0 + phi)),
                "twist": G_BOND * POLAR / SPACING, "bend": E_BOND * INERTIA / SPACING}
    kn, ks = E_BOND / SPACING, G_BOND / SPACING  # Potyondy & Cundall (2004) Eq. 12
    return {"axial": kn * AREA, "shear": ks * AREA, "twist": ks * POLAR, "bend": kn * INERTIA}


LAWS = {"beam": beam_law, "parallel": parallel_law}


def chain(count: int, law, fixed=1, threads=1) -> tuple[gr.Simulation, np.ndarray]:
    """``count`` spheres along +x, SPACING apart, bonded in a row by ``law``; the first
    ``fixed`` of them held (fix_particles)."""
    length = SPACING * count
    sim = gr.Simulation(domain=gr.Box((-0.02, -0.05, -0.05), (length + 0.02, 0.05, 0.05)),
                        gravity=(0.0, 0.0, 0.0), threads=threads)
    sim.add_material(CONTACT)
    ids = sim.add_particles([[SPACING * k, 0.0, 0.0] for k in range(count)], R, "grain")
    sim.add_bonds(law, pairs=[[ids[k], ids[k + 1]] for k in range(count - 1)])
    if fixed:
        sim.fix_particles(ids[:fixed])
    sim.prepare()
    return sim, ids


def load_on(sim, particle_id, force=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0)) -> None:
    """An external force and torque on one particle, none on the others."""
    s = sim.particles
    f, t = np.zeros((len(s), 3)), np.zeros((len(s), 3))
    i = s.index_of(particle_id)
    f[i], t[i] = force, torque
    sim.set_external_load(force=f, torque=t)


def two_sphere_frequencies(k: dict) -> np.ndarray:
    """Angular frequencies of the free sphere B bonded to a fixed A: axial √(K_n/m), twist
    √(K_t/I), and the two coupled shear–bending modes of (w, θ) with the stiffness matrix
    [[K_s, K_s l], [K_s l, K_b + K_s l²]] (the shear spring acts at the bond centre, a lever
    l from B's centre)."""
    mass = DENSITY * 4.0 / 3.0 * math.pi * R**3
    inertia = 0.4 * mass * R**2
    ks, l = k["shear"], LEVER
    stiffness = np.array([[ks, ks * l], [ks * l, k["bend"] + ks * l * l]])
    scale = np.diag([1.0 / math.sqrt(mass), 1.0 / math.sqrt(inertia)])
    coupled = np.sqrt(np.linalg.eigvalsh(scale @ stiffness @ scale))
    return np.concatenate([[math.sqrt(k["axial"] / mass), math.sqrt(k["twist"] / inertia)],
                           coupled])


def settle(sim, particle_id, steps: int) -> np.ndarray:
    """Run ``steps`` single steps and return the rotation of the particle, ∫ ω dt (trapezoid
    over each step: what the bond pass accumulates, to O(dt Δω) = 0 between rest states)."""
    angle = np.zeros(3)
    dt = sim.dt
    before = sim.particles.angular_velocity[sim.particles.index_of(particle_id)].copy()
    for _ in range(steps):
        sim.run(steps=1)
        now = sim.particles.angular_velocity[sim.particles.index_of(particle_id)].copy()
        angle += 0.5 * dt * (before + now)
        before = now
    return angle


# -- 1. two bonded spheres: the four stiffnesses through the engine ----------------------------
# (force on B, torque on B): axial pull, guided shear (the torque l P cancels the moment of the
# shear force, so B does not rotate), pure twist, pure bending (no force)
P, T = 1e-2, 1e-6  # N, N m: strains ~1e-5 (axial 6e-5 of L, twist 3e-5 rad, bending 3e-5 rad)
CASES = {"axial": ((P, 0, 0), (0, 0, 0)), "shear": ((0, 0, P), (0, LEVER * P, 0)),
         "twist": ((0, 0, 0), (T, 0, 0)), "bend": ((0, 0, 0), (0, T, 0))}


@pytest.mark.parametrize("kind", ["beam", "parallel"])
def test_two_sphere_stiffness(kind):
    """B's settled displacement and rotation under each load equal the closed form: axial
    u = P/K_n; guided shear w = P/K_s with no rotation; twist θ_x = T/K_t; pure bending
    θ_y = T/K_b with the bond centre at rest (w = -l θ_y). Tolerance 1e-6 relative: the
    settling leaves < 1e-9 (25/ω_min of simulated time with γ = 2 ω_min), the geometric
    non-linearity is of order the strain² (< 1e-8), the rotation's trapezoid sum matches the
    bond's own to O(dt Δω) with Δω = 0 between the two rest states."""
    k = closed_form(kind)
    omega = two_sphere_frequencies(k)
    for mode, (force, torque) in CASES.items():
        sim, ids = chain(2, LAWS[kind]())
        lowest = omega.min() if mode in ("shear", "bend") else omega[0 if mode == "axial" else 1]
        sim.bonds.mass_damping = 2.0 * lowest
        steps = int(25.0 / (lowest * sim.dt)) + 1
        start = sim.particles.position[sim.particles.index_of(ids[1])].copy()
        load_on(sim, ids[1], force, torque)
        angle = settle(sim, ids[1], steps)
        moved = sim.particles.position[sim.particles.index_of(ids[1])] - start
        scale = max(P / k["shear"], LEVER * T / k["bend"])  # the largest displacement here
        if mode == "axial":
            assert moved[0] == pytest.approx(P / k["axial"], rel=1e-6)
            assert np.abs(moved[1:]).max() < 1e-6 * scale and np.abs(angle).max() < 1e-12
        elif mode == "shear":
            assert moved[2] == pytest.approx(P / k["shear"], rel=1e-6)
            assert abs(angle[1]) < 1e-6 * LEVER * P / k["bend"]  # not rotated
        elif mode == "twist":
            assert angle[0] == pytest.approx(T / k["twist"], rel=1e-6)
            assert np.abs(moved).max() < 1e-6 * scale
        else:
            assert angle[1] == pytest.approx(T / k["bend"], rel=1e-6)
            assert moved[2] == pytest.approx(-LEVER * angle[1], rel=1e-6)
        assert sim.bonds.intact.all()


# -- 1b. breakage under slowly ramped loads, then the contact law alone ------------------------
SIGMA_C = 1e5  # Pa: breaks at a strain of 1e-3 (tension) or a rotation of 2e-3 rad (bending)
RAMP = 1e-6  # the load's increase per step, as a fraction of the break load


def ramp_to_break(sim, particle_id, direction, torque: bool, target: float,
                  omega_lowest: float) -> tuple[float, int]:
    """Settle at 0.999 × ``target`` (force or torque along ``direction``), then raise the load by
    RAMP × target every step until the bond breaks; returns the load of the step it broke in and
    that step's index (counted from the start of the ramp). γ = 2 ω_lowest: critically damped,
    so the response lags a ramp without overshoot."""
    sim.bonds.mass_damping = 2.0 * omega_lowest
    direction = np.asarray(direction, dtype=float)

    def apply(value):
        if torque:
            load_on(sim, particle_id, torque=value * direction)
        else:
            load_on(sim, particle_id, force=value * direction)

    value = 0.999 * target
    apply(value)
    sim.run(steps=int(25.0 / (omega_lowest * sim.dt)) + 1)
    assert sim.bonds.intact.all()
    for step in range(3000):  # 0.999 → 1.002 of the break load
        value += RAMP * target
        apply(value)
        sim.run(steps=1)
        if not sim.bonds.intact.all():
            return value, step
    raise AssertionError("the bond did not break")


def hertz_overlap(force: float) -> float:
    """Static Hertz overlap of two equal CONTACT spheres under ``force``: F = 4/3 E* √(R*) δ^1.5,
    E* = E/(2 (1 - ν²)), R* = R/2."""
    youngs_eff = CONTACT.youngs_modulus / (2.0 * (1.0 - CONTACT.poisson_ratio**2))
    return (3.0 * force / (4.0 * youngs_eff * math.sqrt(0.5 * R))) ** (2.0 / 3.0)


@pytest.mark.parametrize("kind", ["beam", "parallel"])
def test_tension_breaks_at_strength_then_contact_acts(kind):
    """A pure tension ramp breaks the bond at F = σ_c A; the record says tensile (mode 1), with
    the time of the step it broke in and the bond centre (midway: equal spheres); afterwards B,
    pushed back onto A, rests on the Hertz overlap of the contact law alone.

    Tolerance of the break load: it is crossed within the step's increment RAMP F_b, plus one
    for the bond pass testing the stress before the step's motion, plus the quasi-static lag
    of a critically damped response to a ramp, 2 Ḟ/ω = 2 RAMP F_b/(ω dt) (7.8 increments
    here): (2 + 2/(ω dt)) RAMP F_b, 1e-5 F_b (measured: 8 increments, 8e-6 F_b, both laws).
    The load cannot break the bond before its stored force reaches σ_c A, which lags the
    applied one, so the applied load at the break is never below it."""
    law = LAWS[kind](tensile=SIGMA_C, shear=1e3 * SIGMA_C)
    k = closed_form(kind)
    sim, ids = chain(2, law)
    omega = two_sphere_frequencies(k)[0]  # the axial mode
    target = SIGMA_C * AREA
    dt = sim.dt  # the step in use; after the break sim.dt reports another (test_dt_after_break)
    applied, _ = ramp_to_break(sim, ids[1], (1.0, 0.0, 0.0), False, target, omega)
    allowance = RAMP * target * (2.0 + 2.0 / (omega * dt))
    assert target <= applied <= target + allowance
    records = sim.bonds.records
    assert records["mode"].tolist() == [1]  # tensile
    assert sim.bonds.broken.tolist() == [1]
    assert records["ids"].tolist() == [[int(ids[0]), int(ids[1])]]
    assert records["time"][0] == pytest.approx(sim.time, rel=1e-12)  # the step just run
    a = sim.particles.position[sim.particles.index_of(ids[0])]
    b = sim.particles.position[sim.particles.index_of(ids[1])]
    # the bond centre, to within B's motion over the step (~1e-12 m)
    np.testing.assert_allclose(records["point"][0], 0.5 * (a + b), atol=1e-10)
    assert (b - a)[0] > SPACING  # stretched when it broke
    # after the break: push B back; the bond carries nothing, the contact law holds B off A
    push = 1e-2  # N: a Hertz overlap of ~1.5 % of R
    youngs_eff = CONTACT.youngs_modulus / (2.0 * (1.0 - CONTACT.poisson_ratio**2))
    overlap = hertz_overlap(push)
    contact_k = 2.0 * youngs_eff * math.sqrt(0.5 * R * overlap)  # tangent stiffness dF/dδ
    omega_contact = math.sqrt(contact_k / sim.particles.mass[0])
    sim.bonds.mass_damping = 2.0 * omega_contact  # broken bonds' spheres are still damped
    load_on(sim, ids[1], force=(-push, 0.0, 0.0))
    sim.run(steps=int(40.0 / (omega_contact * dt)))
    a = sim.particles.position[sim.particles.index_of(ids[0])]
    b = sim.particles.position[sim.particles.index_of(ids[1])]
    # settled (40/ω: < 1e-8 left) on the static Hertz overlap; 1e-5 relative covers the
    # settling and round-off of a 15 µm overlap
    assert 2.0 * R - np.linalg.norm(b - a) == pytest.approx(overlap, rel=1e-5)
    assert np.all(sim.bonds.load == 0.0) and sim.bonds.broken.tolist() == [1]
    assert len(records["mode"]) == 1  # recorded once


def test_bending_breaks_at_strength():
    """A pure bending ramp (a torque on B about y, no force) breaks the beam bond at
    M = σ_c I/R̄, tensile (mode 1: the rim stress |M| R̄/I is a tensile stress). Tolerance as
    the tension ramp's: two increments plus the critically damped lag 2 Ṁ/(ω_min dt) of the
    slower coupled shear–bending mode, 24.6 increments in all (measured: 15, 1.5e-5 M_b)."""
    law = beam_law(tensile=SIGMA_C, shear=1e3 * SIGMA_C)
    sim, ids = chain(2, law)
    omega = two_sphere_frequencies(closed_form("beam"))[2:].min()
    target = SIGMA_C * INERTIA / R
    dt = sim.dt
    applied, _ = ramp_to_break(sim, ids[1], (0.0, 1.0, 0.0), True, target, omega)
    allowance = RAMP * target * (2.0 + 2.0 / (omega * dt))
    assert target <= applied <= target + allowance
    assert sim.bonds.records["mode"].tolist() == [1]
    assert sim.bonds.records["time"][0] == pytest.approx(sim.time, rel=1e-12)


def test_dt_after_break_is_the_step_in_use():
    """``sim.dt`` ("the time step in use") after every bond broke: the run keeps the step it
    was prepared with (sim.time advances by it), and the property says so, without raising
    (the bonds' limit counts broken bonds: it once recomputed it from the intact ones)."""
    sim, ids = chain(2, beam_law(tensile=SIGMA_C, shear=1e3 * SIGMA_C))
    used = sim.dt
    sim.bonds.mass_damping = 1.5 / used  # γ dt = 1.5 < 2: allowed for the step in use
    load_on(sim, ids[1], force=(2.0 * SIGMA_C * AREA, 0.0, 0.0))  # twice the break load
    sim.run(steps=200)
    assert sim.bonds.broken.tolist() == [1]
    before = sim.time
    sim.run(steps=1)
    assert sim.time - before == pytest.approx(used, rel=1e-12)  # the step in use is unchanged
    assert sim.dt == pytest.approx(used, rel=1e-12)  # the limit counts the broken bonds too


def test_spinning_pair_keeps_its_length():
    """A free bonded pair spun rigidly about z (normal to the bond: v = ω × x, both spheres
    spinning at ω), ω = 1170 rad/s, ~1.5 turns (6000 steps, ω dt = 1.6e-3). Its length should
    stay the centripetally stretched one, K_n (d - L) = m ω² d/2 (strain 1.84e-5, the pair
    oscillating about it from its unstretched start): the mean over the last 1000 steps (~40
    axial periods) within 2e-6 of it (the averaged oscillation and the O(dt²) error of a
    consistent scheme, ~ω³ dt² t ~ 2e-5 of the stretch, leave less). Before the normal force
    was taken from the length (granum/kernels/bonds.py), summed increments along the
    end-of-step normal shrank it: -6.7e-3 after 6000 steps; -7.24e-3, -3.63e-3, -1.80e-3 at
    the end of 0.0079 s with dt, dt/2, dt/4 against the predicted -ω² dt t/2 = -7.21e-3,
    -3.63e-3, -1.83e-3."""
    omega = np.array([0.0, 0.0, 1170.0])
    position = np.array([[-LEVER, 0.0, 0.0], [LEVER, 0.0, 0.0]])
    sim = gr.Simulation(domain=gr.Box((-0.01,) * 3, (0.01,) * 3), gravity=(0.0, 0.0, 0.0),
                        threads=1)
    sim.add_material(CONTACT)
    ids = sim.add_particles(position, R, "grain", velocity=np.cross(omega, position),
                            angular_velocity=np.array([omega, omega]))
    sim.add_bonds(beam_law(), pairs=[[ids[0], ids[1]]])
    sim.prepare()
    sim.run(steps=5000)
    lengths = []
    for _ in range(100):
        sim.run(steps=10)
        x = sim.particles.position
        lengths.append(np.linalg.norm(x[1] - x[0]))
    assert sim.contact_count == 0
    mass = sim.particles.mass[0]
    stretched = SPACING * (1.0 + mass * omega[2] ** 2 / (2.0 * closed_form("beam")["axial"]))
    assert np.mean(lengths) == pytest.approx(stretched, rel=2e-6)


# -- 2. cantilever chains: Timoshenko's tip deflection --------------------------------------------
def cantilever(count: int, kind: str, strain=1e-4) -> tuple[float, float, float]:
    """A chain of ``count`` spheres clamped at the first (fix_particles), an end load -P z on the
    last; returns (tip deflection, Timoshenko's P L³/(3EI) + P L/(κ G A), the exact value of
    the discrete chain) with L = (count - 1) × SPACING. P makes the tip deflection ``strain`` × L.

    The chain is exact for an end load: the moment at each bond centre is P (L - x_c), the
    rotation jumps by M s/(E I) across each bond (K_b = E I/s, the midpoint rule, exact for a
    linear M), and the deflection adds the rotations' trapezoid sum (short of the integral by
    (N - 1) P s³/(12 E I) for the quadratic θ(x)) and the shear springs' (N - 1) P/K_s. The beam
    bond's K_s = 12 E I/(s³ (1 + Φ)) gives back exactly (N - 1) P s³/(12 E I) + P L/(κ G A): the
    discrete chain is Timoshenko's beam. The parallel bond's K_s = k̄_s A = G A/s (with the
    equivalent E = k̄_n s, G = k̄_s s, which make K_n, K_b, K_t the beam's) has no bending part,
    so its chain is the trapezoid sum plus P L/(G A): Timoshenko with κ = 1, less
    (N - 1) P s³/(12 E I), a share 1/(4 (N - 1)²) of the bending deflection."""
    law = LAWS[kind]()
    sim, ids = chain(count, law)
    length = (count - 1) * SPACING
    ei, ga = E_BOND * INERTIA, G_BOND * AREA
    if kind == "beam":
        compliance = length**3 / (3.0 * ei) + length / (KAPPA * ga)
        discrete = compliance
    else:
        compliance = length**3 / (3.0 * ei) + length / ga
        discrete = compliance - (count - 1) * SPACING**3 / (12.0 * ei)
    load = strain * length / compliance
    mass = DENSITY * 4.0 / 3.0 * math.pi * R**3
    # the first mode's ω from the tip stiffness and Rayleigh's effective mass 33/140 μ L
    # (within 2 % of Euler–Bernoulli's 1.875² √(EI/(μ L⁴)), and it sees the shear compliance
    # of short chains); γ = 2 ω critically damps it
    omega = math.sqrt(1.0 / (discrete * 33.0 / 140.0 * mass / SPACING * length))
    sim.bonds.mass_damping = 2.0 * omega
    f = np.zeros((count, 3))
    f[sim.particles.index_of(ids[-1]), 2] = -load
    sim.set_external_load(force=f)
    sim.run(steps=int(80.0 / (omega * sim.dt)) + 1)
    tip = -sim.particles.position[sim.particles.index_of(ids[-1]), 2]
    return tip, load * compliance, load * discrete


@pytest.mark.parametrize("count", [5, 10, 20])
def test_cantilever_beam_bond_chain(count):
    """Tip deflection of a beam-bond chain = Timoshenko (bending + shear) to 1e-7: the chain is
    exact (cantilever's docstring); what is left is the settling (80/ω₁ with γ = 2 ω₁: < 1e-9;
    40/ω₁ left 5e-7 at N = 5) and the geometric non-linearity, of order (tip/L)² = 1e-8:
    measured -1.0e-8 at every N (and -1e-10 with the load ten times smaller, so it is the
    non-linearity)."""
    tip, theory, _ = cantilever(count, "beam")
    assert tip == pytest.approx(theory, rel=1e-7)


@pytest.mark.slow
def test_cantilever_beam_bond_chain_50():
    tip, theory, _ = cantilever(50, "beam")
    assert tip == pytest.approx(theory, rel=1e-7)


@pytest.mark.parametrize("count", [5, 20])
def test_cantilever_parallel_bond_chain(count):
    """The parallel-bond chain against its exact discrete value (Timoshenko with κ = 1 less the
    trapezoid term, cantilever's docstring) to 1e-7, as the beam's; and against the continuum
    formula with κ = 1 only to that term's size, 1/(4 (N - 1)²) of the bending part (measured
    -1.5 % at N = 5, -6.9e-4 at N = 20; against the discrete value -1.0e-8)."""
    tip, continuum, discrete = cantilever(count, "parallel")
    assert tip == pytest.approx(discrete, rel=1e-7)
    assert abs(tip / continuum - 1.0) < 1.0 / (4.0 * (count - 1) ** 2)
