"""Rolling resistance in the engine: a sphere on a rigid plane (Ai, Chen, Rotter & Ooi 2011,
Powder Technol. 206:269, whose single-sphere tests these follow).

Rigid-body mechanics of a sphere rolling without slip under a resisting torque M_r = μ_r r m g
(friction F at the contact, m a = -F, I α = F r - M_r, a = α r, I = 2/5 m r²):

    a = -(5/7) μ_r g,   stopping distance v₀² / (2|a|) = 7 v₀² / (10 μ_r g)

and, with M_r = 0, a sphere launched sliding without spin slides until v = ω r, at
v = (5/7) v₀ (any rigid-body mechanics text: angular momentum about the contact
point is conserved). On a slope of angle α a sphere at rest stays there if tan α ≤ μ_r (EPSD holds
it with its spring), and otherwise rolls down at a = (5/7) g (sin α - μ_r cos α).
"""

import math

import numpy as np
import pytest

import granum as gr

from .laws_kernel import FLOOR, simulation

G = 9.81
RADIUS = 5e-3
DENSITY = 2500.0
YOUNGS, POISSON = 1e7, 0.3
MASS = DENSITY * 4.0 / 3.0 * math.pi * RADIUS ** 3


def resting_height():
    # static Hertz overlap under the weight, so the sphere starts without bouncing
    e_eff = YOUNGS / (1.0 - POISSON ** 2)
    overlap = (MASS * G / (4.0 / 3.0 * e_eff * math.sqrt(RADIUS))) ** (2.0 / 3.0)
    return RADIUS - overlap


def plane_simulation(gravity=(0.0, 0.0, -G), **slots):
    # long enough in x for the sphere without rolling resistance, which rolls on at ~0.7 m/s
    # for the whole run (it left a 0.5 m box unnoticed before escapes were counted)
    sim, materials = simulation(gr.Box((-0.1, -0.1, -0.05), (1.0, 0.1, 0.05)), gravity=gravity,
                                materials={slot: gr.Material(slot, DENSITY, YOUNGS, POISSON)
                                           for slot in ("type_a", "epsd")}, **slots)
    sim.add_wall(gr.PlaneWall((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), FLOOR))
    return sim, materials


MU_R = 0.1
V0 = 0.5


@pytest.fixture(scope="module")
def rolling_run():
    """One run, two spheres: one rolling with μ_r = 0.1 (type A), one sliding without spin with
    μ_r = 0 (the EPSD slot, which then exerts no torque)."""
    sim, materials = plane_simulation(interactions={
        "type_a": dict(restitution=0.5, friction=0.5, rolling_friction=MU_R),
        "epsd": dict(restitution=0.5, friction=0.3, rolling_friction=0.0)})
    rolling, sliding = materials["type_a"], materials["epsd"]
    z = resting_height()
    a = sim.add_particles([[0.0, 0.0, z]], RADIUS, rolling, velocity=[[V0, 0.0, 0.0]],
                          angular_velocity=[[0.0, V0 / RADIUS, 0.0]])[0]
    b = sim.add_particles([[0.0, 0.05, z]], RADIUS, sliding, velocity=[[1.0, 0.0, 0.0]])[0]
    samples = []

    def sample(s):
        p = s.particles
        i, j = p.index_of(a), p.index_of(b)
        samples.append((s.time, p.position[i, 0], p.velocity[i, 0], p.angular_velocity[i, 1],
                        p.velocity[j, 0], p.angular_velocity[j, 1]))

    sim.add_callback(sample, every=10)
    sample(sim)
    stop_time = V0 / (5.0 / 7.0 * MU_R * G)
    sim.run(until=stop_time + 0.3)
    return np.array(samples)


def test_rolling_sphere_decelerates_at_five_sevenths_mu_r_g(rolling_run):
    t, v = rolling_run[:, 0], rolling_run[:, 2]
    stop_time = V0 / (5.0 / 7.0 * MU_R * G)
    window = (t > 0.1 * stop_time) & (t < 0.9 * stop_time)
    deceleration = -np.polyfit(t[window], v[window], 1)[0]
    assert deceleration == pytest.approx(5.0 / 7.0 * MU_R * G, rel=0.01)


def test_rolling_sphere_stops_after_seven_v0_squared_over_ten_mu_r_g(rolling_run):
    x, v = rolling_run[:, 1], rolling_run[:, 2]
    stopped = np.flatnonzero(np.abs(v) < 1e-4 * V0)
    assert stopped.size
    distance = x[stopped[0]] - x[0]
    assert distance == pytest.approx(7.0 * V0 ** 2 / (10.0 * MU_R * G), rel=0.01)


def test_stopped_sphere_stays_at_rest_without_chatter(rolling_run):
    # an uncapped type A torque would rock the sphere by μ_r r m g Δt / I ≈ 0.04 rad/s
    # (ω r ≈ 2e-4 m/s) every step; the cap leaves it at rest
    t, x, v, w = rolling_run[:, 0], rolling_run[:, 1], rolling_run[:, 2], rolling_run[:, 3]
    stop_time = V0 / (5.0 / 7.0 * MU_R * G)
    after = t > stop_time + 0.05
    assert after.sum() > 100
    assert np.abs(v[after]).max() < 1e-9
    assert np.abs(w[after] * RADIUS).max() < 1e-9
    assert np.ptp(x[after]) < 1e-9 * RADIUS


def epsd_after_stop(rolling):
    """A sphere rolling at V0 on the plane with EPSD (μ_r = 0.1) and the given rolling law:
    (t - stop time, v, ω r) every 10 steps, up to 0.4 s after the rigid-body stop time."""
    sim, materials = plane_simulation(
        models={"epsd": gr.ContactModel(normal="hertz", tangential="mindlin", rolling=rolling)},
        interactions={"epsd": dict(restitution=0.5, friction=0.5, rolling_friction=MU_R)})
    a = sim.add_particles([[0.0, 0.0, resting_height()]], RADIUS, materials["epsd"],
                          velocity=[[V0, 0.0, 0.0]], angular_velocity=[[0.0, V0 / RADIUS, 0.0]])[0]
    stop_time = V0 / (5.0 / 7.0 * MU_R * G)
    samples = []

    def sample(s):
        i = s.particles.index_of(a)
        samples.append((s.time - stop_time, s.particles.velocity[i, 0],
                        s.particles.angular_velocity[i, 1] * RADIUS))

    sim.add_callback(sample, every=10)
    sim.run(until=stop_time + 0.4)
    return np.array(samples)


def undamped_rocking_speed():
    """Speed amplitude of the undamped EPSD rocking once the sphere has stopped: the spring is
    at its cap M_m = μ_r r m g when the sphere stops and then oscillates freely (k_r, I_r of
    rolling_epsd) with ω amplitude M_m / √(k_r I_r), i.e. a speed r M_m / √(k_r I_r) =
    g √(m / (2.25 × 1.4 k_n)), k_n = 2 E* √(r δ) at the resting overlap."""
    overlap = RADIUS - resting_height()
    normal_stiffness = 2.0 * YOUNGS / (1.0 - POISSON ** 2) * math.sqrt(RADIUS * overlap)
    return G * math.sqrt(MASS / (2.25 * 1.4 * normal_stiffness))


def test_epsd_with_damping_brings_a_stopped_sphere_to_rest():
    """η_r = 0.3 (Ai et al. 2011): the rocking (period 2π √(I_r/k_r) ≈ 30 ms) decays
    like exp(-η_r ω_r t), e^-19 over the 0.3 s (ten periods) allowed here; 1e-6 m/s is 3e-4 of the
    undamped amplitude (3.3 mm/s), a margin for the slower start of the decay while the spring
    leaves its cap (measured: ~1e-10 m/s)."""
    t, v, spin = epsd_after_stop(gr.EPSDRolling(damping_ratio=0.3)).T
    rest = (t > 0.3) & (t <= 0.4)
    assert rest.sum() > 100
    assert np.abs(v[rest]).max() < 1e-6
    assert np.abs(spin[rest]).max() < 1e-6


def test_undamped_epsd_keeps_rocking_at_the_spring_amplitude():
    """η_r = 0, the default (rolling_epsd's docstring says why): the known undamped behaviour,
    rocking at g √(m / (3.15 k_n)) (3.3 mm/s here).
    3 %: samples every 10 steps (35 per period) see the peak within 0.4 %, and the tangential
    and normal dashpots drain ~1 % per 0.1 s (measured)."""
    assert gr.EPSDRolling().damping_ratio == 0.0
    t, v, spin = epsd_after_stop(gr.EPSDRolling()).T
    rocking = (t > 0.1) & (t <= 0.3)
    assert np.abs(v[rocking]).max() == pytest.approx(undamped_rocking_speed(), rel=0.03)
    assert np.abs(spin[rocking]).max() == pytest.approx(undamped_rocking_speed(), rel=0.03)


def test_sliding_sphere_starts_rolling_at_five_sevenths_of_its_speed(rolling_run):
    v, w = rolling_run[:, 4], rolling_run[:, 5]
    # the rolling speed is reached after 2 v0 / (7 μ g) ≈ 0.1 s, the run lasts ~1 s
    assert v[-1] == pytest.approx(5.0 / 7.0, rel=0.005)
    assert w[-1] * RADIUS == pytest.approx(v[-1], rel=0.005)


ALPHA = math.atan(0.1)


def test_epsd_holds_a_sphere_on_a_slope_below_mu_r_and_lets_it_roll_above():
    # gravity tilted by α instead of the plane; EPSD with rolling damping 0.3 settles the
    # rolling spring. μ_r = 0.2 > tan α holds; μ_r = 0.05 < tan α rolls (the type A slot: once
    # rolling, both laws resist with μ_r r F_n)
    gravity = (G * math.sin(ALPHA), 0.0, -G * math.cos(ALPHA))
    sim, materials = plane_simulation(
        gravity=gravity,
        models={"epsd": gr.ContactModel(normal="hertz", tangential="mindlin",
                                        rolling=gr.EPSDRolling(damping_ratio=0.3))},
        interactions={"epsd": dict(restitution=0.5, friction=0.5, rolling_friction=0.2),
                      "type_a": dict(restitution=0.5, friction=0.5, rolling_friction=0.05)})
    held, rolls = materials["epsd"], materials["type_a"]
    z = resting_height()
    a = sim.add_particles([[0.0, 0.0, z]], RADIUS, held)[0]
    b = sim.add_particles([[0.0, 0.05, z]], RADIUS, rolls)[0]
    sim.run(until=0.1)
    p = sim.particles
    x_held, x_rolls, v_rolls = (p.position[p.index_of(a), 0], p.position[p.index_of(b), 0],
                                p.velocity[p.index_of(b), 0])
    sim.run(until=0.4)
    i, j = p.index_of(a), p.index_of(b)
    # held: the elastic rolling displacement is micrometres, then it stays
    assert abs(p.position[i, 0]) < 1e-3 * RADIUS
    assert abs(p.position[i, 0] - x_held) < 1e-5 * RADIUS
    assert abs(p.velocity[i, 0]) < 1e-6
    # rolls: a = 5/7 g (sin α - μ_r cos α); 1 % covers the start-up transient
    expected = 5.0 / 7.0 * G * (math.sin(ALPHA) - 0.05 * math.cos(ALPHA))
    assert (p.velocity[j, 0] - v_rolls) / 0.3 == pytest.approx(expected, rel=0.01)
    assert p.position[j, 0] > x_rolls
