"""Validation of the bonded particle model through the engine (issue #11, "Checks"): a free bonded
beam's first natural frequency against Euler–Bernoulli, conservation of energy, momentum and
angular momentum by an undamped bonded structure, and (slow) the bending stiffness of a 3-D
bonded rod against resolution (benchmarks/bond_rod_stiffness.py).

Spheres of radius R = 1 mm, centres 2.02 R apart (a 0.02 R gap: the contact law never acts beside
an intact bond, and the motions here stay far below the gap), Timoshenko beam bonds of
E = 1e8 Pa, ν = 0.3, R̄ = R; zero gravity; nothing held.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import granum as gr

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import bond_rod_stiffness as rod  # noqa: E402

R = 1e-3
SPACING = 2.02 * R
DENSITY = 1000.0
E_BOND, NU_BOND = 1e8, 0.3
EI = E_BOND * math.pi * R**4 / 4.0
MASS = DENSITY * 4.0 / 3.0 * math.pi * R**3
BETA_L = 4.730040744862704  # first free–free root of cos βL cosh βL = 1
SIGMA = (math.cosh(BETA_L) - math.cos(BETA_L)) / (math.sinh(BETA_L) - math.sin(BETA_L))


def law():
    return gr.BeamBond(youngs_modulus=E_BOND, poisson_ratio=NU_BOND, tensile_strength=1e12,
                       shear_strength=1e12)


def free_beam(count: int, amplitude: float = 1e-4):
    """A free chain of ``count`` bonded spheres along x, started in the velocity field of the
    first free–free Euler–Bernoulli bending mode (in z): sphere i, the lumped mass of the
    segment [i s, (i + 1) s] of a beam of length L = count × s, gets v_z = ε φ(x_i) and
    ω_y = -ε φ'(x_i) at its centre x_i = (i + ½) s (θ_y = -w' for a section turning with the
    beam), φ = cosh βx + cos βx - σ (sinh βx + sin βx). ε makes the tip's displacement amplitude
    ``amplitude`` × L. Returns the simulation, the ids and the Euler–Bernoulli ω₁."""
    length = count * SPACING
    beta = BETA_L / length
    x = (np.arange(count) + 0.5) * SPACING
    shape = np.cosh(beta * x) + np.cos(beta * x) - SIGMA * (np.sinh(beta * x) + np.sin(beta * x))
    slope = beta * (np.sinh(beta * x) - np.sin(beta * x)
                    - SIGMA * (np.cosh(beta * x) + np.cos(beta * x)))
    omega = BETA_L**2 * math.sqrt(EI / (MASS / SPACING * length**4))
    scale = amplitude * length * omega / 2.0  # |φ(0)| = |φ(L)| = 2
    velocity = np.zeros((count, 3))
    spin = np.zeros((count, 3))
    velocity[:, 2] = scale * shape
    spin[:, 1] = -scale * slope
    sim = gr.Simulation(domain=gr.Box((-0.02, -0.02, -0.02), (length + 0.02, 0.02, 0.02)),
                        gravity=(0.0, 0.0, 0.0), threads=1)
    sim.add_material(gr.Material("grain", DENSITY, 1e7, 0.3))
    ids = sim.add_particles(np.stack([x - 0.5 * SPACING, 0 * x, 0 * x], axis=1), R, "grain",
                            velocity=velocity, angular_velocity=spin)
    sim.add_bonds(law(), pairs=[[ids[k], ids[k + 1]] for k in range(count - 1)])
    sim.prepare()
    return sim, ids, omega


def end_signal(sim, ids) -> float:
    """The ends' mean z less the centre of mass's z: the first free–free mode without the rigid
    translation and (by symmetry) the rigid rotation."""
    z = sim.particles.position[:, 2]
    first, last = sim.particles.index_of(ids[0]), sim.particles.index_of(ids[-1])
    return 0.5 * (z[first] + z[last]) - z.mean()


def crossing_period(times: np.ndarray, signal: np.ndarray) -> float:
    """Mean period from the upward and downward zero crossings (linear interpolation)."""
    sign = np.signbit(signal)
    k = np.flatnonzero(sign[1:] != sign[:-1])
    t0 = times[k] - signal[k] * (times[k + 1] - times[k]) / (signal[k + 1] - signal[k])
    return 2.0 * (t0[-1] - t0[0]) / (len(t0) - 1)


def energy(sim) -> float:
    return sim.kinetic_energy + sim.rotational_energy + sim.bond_energy


def angular_momentum(sim) -> np.ndarray:
    """Σ m (x - x_c) × v + I ω about the centre of mass x_c (equal spheres, none held)."""
    s = sim.particles
    centre = np.average(s.position, axis=0, weights=s.mass)
    return (np.cross(s.position - centre, s.mass[:, None] * s.velocity).sum(axis=0)
            + (s.inertia[:, None] * s.angular_velocity).sum(axis=0))


def block(n: int = 3, speed: float = 1e-3, seed: int = 7, upper=(0.02, 0.02, 0.02),
          threads: int = 1):
    """A free n × n × n simple cubic block of bonded spheres (bonds to the six nearest
    neighbours) with random velocities (normal, std ``speed``, less their mean: zero net
    momentum) and spins (std speed/R); displacements stay ~1e-8 m, far inside the 20 µm gaps."""
    grid = np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    rng = np.random.default_rng(seed)
    velocity = rng.normal(0.0, speed, (len(grid), 3))
    velocity -= velocity.mean(axis=0)
    spin = rng.normal(0.0, speed / R, (len(grid), 3))
    sim = gr.Simulation(domain=gr.Box((-0.01,) * 3, upper), gravity=(0.0, 0.0, 0.0),
                        threads=threads)
    sim.add_material(gr.Material("grain", DENSITY, 1e7, 0.3))
    ids = sim.add_particles(grid * SPACING, R, "grain", velocity=velocity, angular_velocity=spin)
    index = {tuple(g): k for k, g in enumerate(grid.tolist())}
    pairs = [[ids[k], ids[index[(a + dx, b + dy, c + dz)]]]
             for k, (a, b, c) in enumerate(grid.tolist())
             for dx, dy, dz in ((1, 0, 0), (0, 1, 0), (0, 0, 1))
             if (a + dx, b + dy, c + dz) in index]
    sim.add_bonds(law(), pairs=pairs)
    sim.prepare()
    return sim


# -- 5. energy, momentum and angular momentum of undamped bonded structures ------------------
def test_block_conserves_energy_and_momenta():
    """A 3 × 3 × 3 bonded block (27 spheres, 54 bonds), all its modes excited at random, run
    undamped for 20 000 steps: ~127 periods of its slowest mode (~157 steps, from the spectrum
    of the velocities), ~850 of its fastest (~23 steps). Kinetic + rotational + bond energy:
    velocity Verlet keeps it to a bounded O((ω dt)²) oscillation (measured: 4e-4 rms, 1.9e-3 at
    most, for ω_max dt ≈ 0.27) with no drift; the means over the first and the last tenth
    agree to 8e-6, asserted to 1e-4 (a drift of even 1e-6 per period of the slowest mode would
    exceed it). The bonds' loads on A and B are equal and opposite and their moments balance
    about any point (lever arms l_A + l_B = the centre distance), so the linear momentum and the
    angular momentum about the centre of mass stay at their start to round-off: asserted to
    1e-12 of Σ m |v| (and its lever-arm analogue), measured ~1e-15."""
    sim = block()
    s = sim.particles
    momentum_scale = float((s.mass * np.linalg.norm(s.velocity, axis=1)).sum())
    centre = np.average(s.position, axis=0, weights=s.mass)
    spin_scale = float((s.mass * np.linalg.norm(s.position - centre, axis=1)
                        * np.linalg.norm(s.velocity, axis=1)).sum()
                       + (s.inertia * np.linalg.norm(s.angular_velocity, axis=1)).sum())
    p0, l0 = sim.momentum.copy(), angular_momentum(sim)
    assert np.abs(p0).max() < 1e-15 * momentum_scale  # zero net momentum to start
    samples = 400
    energies = np.zeros(samples)
    for k in range(samples):
        sim.run(steps=50)
        energies[k] = energy(sim)
        assert np.abs(sim.momentum - p0).max() < 1e-12 * momentum_scale
        assert np.abs(angular_momentum(sim) - l0).max() < 1e-12 * spin_scale
    tenth = samples // 10
    assert energies[-tenth:].mean() == pytest.approx(energies[:tenth].mean(), rel=1e-4)
    assert np.abs(energies / energies.mean() - 1.0).max() < 1e-2  # bounded oscillation
    assert sim.contact_count == 0 and sim.bonds.intact.all()


# -- 4. free–free bending vibration ----------------------------------------------------------
def vibrate(count: int, periods: float = 4.25, samples_per_period: int = 50):
    """Run the free beam over ``periods`` Euler–Bernoulli periods; returns (measured ω₁ / ω₁,
    the total energies and the linear and angular momenta sampled, the scales of the last
    two: Σ m |v| and Σ m |x - x_c| |v| + I |ω| at the start)."""
    sim, ids, omega = free_beam(count)
    s = sim.particles
    centre = np.average(s.position, axis=0, weights=s.mass)
    scales = (float((s.mass * np.linalg.norm(s.velocity, axis=1)).sum()),
              float((s.mass * np.linalg.norm(s.position - centre, axis=1)
                     * np.linalg.norm(s.velocity, axis=1)).sum()
                    + (s.inertia * np.linalg.norm(s.angular_velocity, axis=1)).sum()))
    period = 2.0 * math.pi / omega
    every = max(1, int(period / sim.dt / samples_per_period))
    samples = int(periods * period / (every * sim.dt))
    times, signal, energies = np.zeros(samples), np.zeros(samples), np.zeros(samples)
    momenta, spins = np.zeros((samples + 1, 3)), np.zeros((samples + 1, 3))
    momenta[0], spins[0] = sim.momentum, angular_momentum(sim)
    for k in range(samples):
        sim.run(steps=every)
        times[k], signal[k], energies[k] = sim.time, end_signal(sim, ids), energy(sim)
        momenta[k + 1], spins[k + 1] = sim.momentum, angular_momentum(sim)
    measured = 2.0 * math.pi / crossing_period(times, signal)
    return measured / omega, energies, momenta, spins, scales


def test_free_beam_first_frequency():
    """A free chain of 20 bonded spheres (L/R̄ = 40), started in its first free–free bending
    mode, vibrates at Euler–Bernoulli's ω₁ = 4.730² √(EI/(μ L⁴)), μ = m/s, L = N s, measured
    from the zero crossings of the ends' deflection over 4 periods (50 samples each, linear
    interpolation: the period to ~1e-5). Tolerance 1 %: what separates the chain from
    Euler–Bernoulli is the lumping of the mass into N spheres and Timoshenko's shear and
    rotary inertia, both of order (R/L)² ~ (1/N)²: measured -0.49 % at N = 20, -0.12 % at 40,
    -0.031 % at 80 (the slow test asserts that 1/N² convergence).

    The same run, undamped, checks conservation: the energy (kinetic + rotational + bond) of
    the first and last tenth agree to 1e-5 (measured 3e-7: the bending mode has
    ω dt ~ 2.5e-3, so velocity Verlet's O((ω dt)²) error is tiny), and the linear and angular
    momenta (about the centre of mass) stay at their start to 1e-12 of their scale (round-off;
    the discrete mode carries a small net momentum in z, which must not change)."""
    ratio, energies, momenta, spins, (p_scale, l_scale) = vibrate(20)
    assert ratio == pytest.approx(1.0, abs=1e-2)
    tenth = len(energies) // 10
    assert energies[-tenth:].mean() == pytest.approx(energies[:tenth].mean(), rel=1e-5)
    assert np.abs(momenta - momenta[0]).max() < 1e-12 * p_scale
    assert np.abs(spins - spins[0]).max() < 1e-12 * l_scale


@pytest.mark.slow
def test_free_beam_frequency_converges():
    """ω₁/ω₁(Euler–Bernoulli) - 1 at N = 20, 40, 80 (L/R̄ = 40 ... 160) falls as 1/N²: each
    doubling of N divides it by 4 (asserted: by more than 3.5; measured 3.98, 3.97), and at N = 80
    the chain is within 1e-3 of Euler–Bernoulli (measured -3.1e-4)."""
    errors = [abs(vibrate(count)[0] - 1.0) for count in (20, 40, 80)]
    assert errors[0] / errors[1] > 3.5 and errors[1] / errors[2] > 3.5
    assert errors[2] < 1e-3


# -- 3. the 3-D bonded rod's bending stiffness against resolution (slow) ----------------------
@pytest.mark.slow
def test_rod_bending_stiffness_converges():
    """benchmarks/bond_rod_stiffness.py at n = 1 ... 5 (5 to 525 spheres, aspect L/a = 4):
    E_macro/E_bond = EI/(E_bond a⁴/12) converges, the successive differences shrinking (as 1/n²
    in the lattice value: 0.153, 0.028, 0.0099, 0.0046), towards the bonds' area fraction
    π R²/s² = 0.770. Each resolution is within 0.5 % of the lattice value
    E_bond (A_b Σ z² + n² I_b) (measured +0.36 % at n = 2 down to +0.005 % at 5: the end layers
    where the moment enters as forces only, which the fit over the middle half of a rod only
    4 sides long does not fully exclude; 6e-5 at n = 2 with L/a = 8)."""
    rows = [rod.rod_bending(n) for n in (1, 2, 3, 4, 5)]
    ratios = np.array([row["ratio"] for row in rows])
    steps = np.abs(np.diff(ratios))
    assert np.all(steps[1:] < steps[:-1])
    for row in rows:
        assert row["ratio"] == pytest.approx(row["lattice"], rel=5e-3)
    limit = math.pi * R**2 / SPACING**2
    assert np.all(np.diff(ratios) > 0) and ratios[-1] < limit
    assert limit - ratios[-1] < 0.02 * limit  # n = 5: 1.1 % short of the limit (lattice 1.1 %)


def test_unequal_spheres_conserve_momenta():
    """Bonds between unequal spheres put the bond centre off the midpoint (lever arms
    l_A = R_A + g/2, l_B = R_B + g/2): a bent, branched cluster of five spheres of radii 0.6 to
    1.2 mm (four bonds, gaps 0.02 mm, not in a line), random velocities and spins, undamped,
    5000 steps. The linear momentum and the angular momentum about the centre of mass stay at
    their start to round-off (1e-12 of their scales, as the block's), the energy without drift
    (first and last tenth to 1e-4, as the block's)."""
    radii = np.array([1.0, 0.6, 0.8, 1.2, 0.7]) * R
    gap = 0.02 * R
    sim = gr.Simulation(domain=gr.Box((-0.01,) * 3, (0.01,) * 3), gravity=(0.0, 0.0, 0.0),
                        threads=1)
    sim.add_material(gr.Material("grain", DENSITY, 1e7, 0.3))
    # each sphere placed at R_a + R_b + gap from its parent, in a fixed direction: 0 - 1 - 2
    # in a bent row, 3 off 1, 4 off 0
    directions = {1: (0, np.array([1.0, 0.0, 0.0])), 2: (1, np.array([0.6, 0.8, 0.0])),
                  3: (1, np.array([0.0, 0.0, 1.0])), 4: (0, np.array([0.0, -0.6, 0.8]))}
    position = np.zeros((5, 3))
    for child, (parent, direction) in directions.items():
        position[child] = position[parent] + (radii[parent] + radii[child] + gap) * direction
    rng = np.random.default_rng(11)
    velocity = rng.normal(0.0, 1e-3, (5, 3))
    spin = rng.normal(0.0, 1.0, (5, 3))
    ids = sim.add_particles(position, radii, "grain", velocity=velocity, angular_velocity=spin)
    pairs = [[ids[parent], ids[child]] for child, (parent, _) in directions.items()]
    sim.add_bonds(law(), pairs=pairs)
    sim.prepare()
    s = sim.particles
    centre = np.average(s.position, axis=0, weights=s.mass)
    p_scale = float((s.mass * np.linalg.norm(s.velocity, axis=1)).sum())
    l_scale = float((s.mass * np.linalg.norm(s.position - centre, axis=1)
                     * np.linalg.norm(s.velocity, axis=1)).sum()
                    + (s.inertia * np.linalg.norm(s.angular_velocity, axis=1)).sum())
    p0, l0 = sim.momentum.copy(), angular_momentum(sim)
    energies = []
    for _ in range(100):
        sim.run(steps=50)
        energies.append(energy(sim))
        assert np.abs(sim.momentum - p0).max() < 1e-12 * p_scale
        assert np.abs(angular_momentum(sim) - l0).max() < 1e-12 * l_scale
    energies = np.array(energies)
    assert energies[-10:].mean() == pytest.approx(energies[:10].mean(), rel=1e-4)
    assert sim.contact_count == 0


def test_drifting_block_moves_as_the_block_at_rest():
    """Galilean invariance through the neighbour-list rebuilds and the spatial sort (the bonds
    follow the particles' slots, granum.bonding.bond_set.reindex): the block of the energy test
    given an extra uniform 2 m/s along z travels ~22 mm in 20 000 steps (≫ the 0.2 mm skin: the
    lists rebuild 218 times and the particles are re-sorted, the slots of the bonds' pairs
    changing), and its internal motion, positions less the drift, equals the block's at rest to
    1e-8 of the internal displacements (~3e-6 m: the block's slow rigid turn from its random
    angular momentum, and its vibration): the two runs differ by the round-off of ~2 cm
    coordinates only (~1e-18 m a step; measured 5.3e-11 of the displacements, 2e-16 m)."""
    drift = np.array([0.0, 0.0, 2.0])  # along z: the sort's slowest key (along x it kept order)
    still, moving = block(), block(upper=(0.02, 0.02, 0.05))
    moving.particles.velocity += drift
    start = still.particles.position[np.argsort(still.particles.ids)]  # by id
    orders = {tuple(moving.particles.ids)}
    still.run(steps=20000)
    for _ in range(40):
        moving.run(steps=500)
        orders.add(tuple(moving.particles.ids))
    assert len(orders) > 1  # re-sorted: the slots of the bonds' pairs changed
    assert moving.statistics["rebuilds"] > 50
    travelled = drift * moving.time
    a = still.particles.position[np.argsort(still.particles.ids)] - start
    b = moving.particles.position[np.argsort(moving.particles.ids)] - start - travelled
    assert np.abs(b - a).max() < 1e-8 * np.abs(a).max()
    assert moving.bond_energy == pytest.approx(still.bond_energy, rel=1e-8)


@pytest.mark.slow
def test_bond_pass_same_numbers_on_one_or_two_threads():
    """The bond pass's two parallel loops have no atomics and a fixed order of sums
    (granum.kernels.bonds), so a 4 × 4 × 4 block (144 bonds) run 3000 steps on one thread and on
    two ends bit for bit the same. Slow: two threads compile a kernel of their own (~25 s
    cold)."""
    ends = []
    for threads in (1, 2):
        sim = block(n=4, threads=threads)
        sim.run(steps=3000)
        order = np.argsort(sim.particles.ids)
        ends.append((sim.particles.position[order], sim.particles.angular_velocity[order],
                     sim.bond_energy))
    assert np.array_equal(ends[0][0], ends[1][0]) and np.array_equal(ends[0][1], ends[1][1])
    assert ends[0][2] == ends[1][2]
