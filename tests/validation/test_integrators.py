"""Order of accuracy of the three integrators.

The test problem has an exact solution: a sphere squeezed between two parallel rigid planes by
linear springs (granum.Linear with a given stiffness k, e = 1 so no dashpot), both contacts
pre-compressed by p. For a displacement |z| < p both stay closed and the net force is
-2 k z, so z(t) = A cos ω t with ω = √(2k/m) (Hairer, Lubich & Wanner 2006, *Geometric
Numerical Integration*, §I.1: the harmonic oscillator as the model problem for these methods).

After a fixed time T (about 1.3 periods) the error of the state, √(Δz² + (Δv/ω)²), at dt, dt/2,
dt/4 (ω dt = 0.1, 0.05, 0.025) gives the observed order log₂(err(dt)/err(dt/2)). Forward Euler is
first order, velocity Verlet and leapfrog second order; the issue's tolerance on the observed
order is ±0.3. Measured: Euler 1.16 and 1.07 (its amplitude growth, (1 + ω² dt²)^{n/2}, adds a
second-order part that fades as dt falls), velocity Verlet 2.02 and 1.99, leapfrog 2.00 and
1.99. Leapfrog stores the half-step velocity v(t - dt/2), which is what its velocity is compared
with.
"""

from __future__ import annotations

import math

import pytest

import granum as gr

from .impact import RIGID, to_engine

RADIUS = 0.01
MATERIAL = gr.Material("steel", density=7800.0, youngs_modulus=2.0e11, poisson_ratio=0.3)
MASS = 7800.0 * 4.0 / 3.0 * math.pi * RADIUS ** 3
STIFFNESS = 1.0e5  # N/m per contact
OMEGA = math.sqrt(2.0 * STIFFNESS / MASS)
PRELOAD = 1.0e-4  # m, the overlap of each contact at z = 0
AMPLITUDE = 0.5e-4  # m, < PRELOAD: both contacts stay closed
DURATION = 1.3 * 2.0 * math.pi / OMEGA
EXPECTED_ORDER = {"forward_euler": 1.0, "velocity_verlet": 2.0, "leapfrog": 2.0}


def oscillate(integrator, omega_dt):
    """Final (time, z, v_z) after DURATION with dt = omega_dt / ω."""
    dt = omega_dt / OMEGA
    steps = int(round(DURATION / dt))
    model = gr.ContactModel(normal=gr.Linear(stiffness=STIFFNESS),
                            tangential=gr.LinearTangential())
    sim = gr.Simulation(domain=gr.Box((-0.05, -0.05, -0.05), (0.05, 0.05, 0.05)),
                        gravity=(0.0, 0.0, 0.0), dt=dt, integrator=integrator, contact=model,
                        threads=1, allow_large_time_step=True,
                        # both contacts start pre-compressed, one by (PRELOAD + AMPLITUDE) / R
                        # = 1.5 % of the radius: allowed on purpose
                        overlap_tolerance=2.0 * (PRELOAD + AMPLITUDE) / RADIUS)
    sim.set_interaction(MATERIAL, RIGID, restitution=1.0, friction=0.0)
    gap = RADIUS - PRELOAD
    axis = to_engine([0.0, 0.0, 1.0])  # the oscillation axis, turned off the coordinate axes
    sim.add_wall(gr.PlaneWall(-gap * axis, axis, RIGID))
    sim.add_wall(gr.PlaneWall(gap * axis, -axis, RIGID))
    ids = sim.add_particles([AMPLITUDE * axis], RADIUS, MATERIAL)
    sim.run(steps=steps)
    i = sim.particles.index_of(ids[0])
    return (steps * dt, float(sim.particles.position[i] @ axis),
            float(sim.particles.velocity[i] @ axis), dt)


def state_error(integrator, omega_dt):
    """√(Δz² + (Δv/ω)²) against the exact solution at the end of the run."""
    t, z, v, dt = oscillate(integrator, omega_dt)
    # leapfrog's stored velocity belongs to the half step before t
    t_v = t - 0.5 * dt if integrator == "leapfrog" else t
    return math.hypot(z - AMPLITUDE * math.cos(OMEGA * t),
                      (v + AMPLITUDE * OMEGA * math.sin(OMEGA * t_v)) / OMEGA)


@pytest.mark.parametrize("integrator", sorted(EXPECTED_ORDER))
def test_observed_order_of_accuracy(integrator):
    """Observed order within ±0.3 of 1 (forward Euler) or 2 (velocity Verlet, leapfrog), for
    both halvings of dt."""
    values = [state_error(integrator, h) for h in (0.1, 0.05, 0.025)]
    for coarse, fine in zip(values[:-1], values[1:], strict=True):
        order = math.log2(coarse / fine)
        assert abs(order - EXPECTED_ORDER[integrator]) <= 0.3, values
    # the error is resolvable: well above round-off, below a fifth of the amplitude
    assert 1e-9 * AMPLITUDE < values[-1] < 0.2 * AMPLITUDE


def test_leapfrog_and_velocity_verlet_give_the_same_trajectory():
    """Leapfrog started with a half kick is algebraically velocity Verlet (both are the
    Störmer–Verlet method, Hairer et al. 2003, Acta Numerica 12:399): same positions to
    round-off."""
    _, z_verlet, _, _ = oscillate("velocity_verlet", 0.05)
    _, z_leapfrog, _, _ = oscillate("leapfrog", 0.05)
    assert abs(z_verlet - z_leapfrog) <= 1e-9 * AMPLITUDE


def test_forward_euler_gains_energy_and_verlet_does_not():
    """Forward Euler multiplies the oscillator's energy by (1 + ω² dt²) each step (Hairer et al.
    2006, §I.1.2) — exactly, for x' = x + v dt, v' = v - ω² x dt; velocity Verlet keeps it
    within O((ω dt)²) without drift. Checked after DURATION at ω dt = 0.05: Euler's energy
    ratio equals (1 + ω² dt²)^n to 1e-9 (round-off over ~330 steps), Verlet's stays within
    (ω dt)² of 1."""
    omega_dt = 0.05
    for integrator in ("forward_euler", "velocity_verlet"):
        t, z, v, dt = oscillate(integrator, omega_dt)
        steps = int(round(t / dt))
        ratio = (z ** 2 + (v / OMEGA) ** 2) / AMPLITUDE ** 2
        if integrator == "forward_euler":
            assert ratio > 1.5
            assert abs(ratio / (1.0 + omega_dt ** 2) ** steps - 1.0) <= 1e-9
        else:
            assert abs(ratio - 1.0) <= omega_dt ** 2
