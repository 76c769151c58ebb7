"""Simulation orchestration: bad input, reproducibility, hooks, measurements."""

import numpy as np
import pytest

import granum as gr


def make(glass, **kwargs):
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.02, 0.02, 0.02)), **kwargs)
    sim.add_material(glass)
    return sim


def test_negative_radius_names_the_index(glass):
    sim = make(glass)
    with pytest.raises(gr.ConfigurationError) as error:
        sim.add_particles([[0.01, 0.01, 0.01], [0.005, 0.005, 0.005]], [1e-3, -1e-3], glass)
    assert error.value.key == "radius[1]"
    assert "> 0" in str(error.value)


def test_zero_radius_refused(glass):
    with pytest.raises(gr.ConfigurationError, match=r"radius\[0\]"):
        make(glass).add_particles([[0.01, 0.01, 0.01]], 0.0, glass)


def test_particle_outside_domain_is_refused_with_its_id(glass):
    sim = make(glass, dt=1e-6)
    sim.add_particles([[0.01, 0.01, 0.01], [0.05, 0.01, 0.01]], 1e-3, glass)
    with pytest.raises(gr.GeometryError, match="particle id 1 .* outside the domain"):
        sim.run(steps=1)


def test_overlap_at_start_beyond_tolerance_is_refused(glass):
    sim = make(glass, dt=1e-6)
    sim.add_particles([[0.010, 0.01, 0.01], [0.0119, 0.01, 0.01]], 1e-3, glass)
    with pytest.raises(gr.GeometryError, match="overlap at start"):
        sim.run(steps=1)


def test_small_overlap_within_tolerance_is_accepted(glass):
    sim = make(glass, dt=1e-6, gravity=(0, 0, 0))
    # overlap 0.5 % of the radius, tolerance 1 %
    sim.add_particles([[0.010, 0.01, 0.01], [0.011995, 0.01, 0.01]], 1e-3, glass)
    sim.run(steps=1)
    assert sim.contact_count == 1


def test_unknown_law_lists_the_known_ones():
    with pytest.raises(gr.UnknownNameError) as error:
        gr.ContactModel(normal="hertzz")
    assert "hertz" in str(error.value) and "linear" in str(error.value)


def test_unknown_integrator_lists_the_known_ones(glass):
    with pytest.raises(gr.UnknownNameError, match="velocity_verlet"):
        make(glass, integrator="rk4")


def test_run_needs_exactly_one_length(glass):
    sim = make(glass, dt=1e-6)
    sim.add_particles([[0.01, 0.01, 0.01]], 1e-3, glass)
    with pytest.raises(gr.ConfigurationError, match="exactly one"):
        sim.run()
    with pytest.raises(gr.ConfigurationError, match="exactly one"):
        sim.run(steps=1, until=1.0)


def test_nan_stops_the_run_with_step_and_particle(glass):
    sim = make(glass, dt=1e-6, gravity=(0, 0, 0))
    sim.add_particles([[0.005, 0.01, 0.01], [0.015, 0.01, 0.01]], 1e-3, glass,
                      velocity=[[1.0, 0, 0], [0, 0, 0]])
    sim.run(steps=1)
    sim.particles.velocity[1, 0] = np.nan  # as a diverging law would leave it
    with pytest.raises(gr.SimulationError, match=r"step \d+ .*particle id 1"):
        sim.run(steps=5)


def test_pairs_not_set_use_the_default_interaction(glass, steel):
    sim = make(glass)
    sim.set_default_interaction(restitution=0.7, friction=0.3)
    sim.set_interaction(glass, steel, friction=0.2)
    assert sim.interaction(glass, glass).friction == 0.3
    assert sim.interaction(steel, glass).friction == 0.2
    assert sim.interaction(steel, glass).restitution == 0.7


def test_same_case_seed_and_threads_give_identical_numbers(bed_factory):
    runs = []
    for _ in range(2):
        sim = bed_factory(threads=1)
        sim.run(steps=400)
        order = np.argsort(sim.particles.ids)
        runs.append((sim.particles.position[order].copy(), sim.particles.velocity[order].copy()))
    assert np.array_equal(runs[0][0], runs[1][0])
    assert np.array_equal(runs[0][1], runs[1][1])



@pytest.mark.parametrize("threads", [1, 2])
def test_a_run_split_into_pieces_gives_the_same_numbers(bed_factory, threads):
    # The stepper finishes most particles inside the pair loop and the rest (and every
    # particle at a chunk boundary) in a separate pass; both must round alike, or callbacks,
    # outputs and restarts would change the trajectory.
    whole, pieces = (bed_factory(threads=threads, count=200) for _ in range(2))
    whole.run(steps=5000)
    while pieces.step < 5000:
        pieces.run(steps=min(37, 5000 - pieces.step))
    assert whole.contact_count > 150  # landed: pair and wall contacts with history
    for name in ("position", "velocity", "angular_velocity", "force"):
        a, b = (getattr(s.particles, name)[np.argsort(s.particles.ids)] for s in (whole, pieces))
        assert np.array_equal(a, b), name

def test_different_seed_gives_a_different_fill(bed_factory):
    a = bed_factory(seed=1).particles.position
    b = bed_factory(seed=2).particles.position
    assert not np.allclose(a, b)


def test_callbacks_run_between_steps(bed_factory):
    sim = bed_factory()
    seen = []
    sim.add_callback(lambda s: seen.append(s.step), every=25)
    sim.run(steps=100)
    assert seen == [25, 50, 75, 100]


def test_run_until_reaches_the_time(bed_factory):
    sim = bed_factory()
    sim.run(until=40 * sim.dt)
    assert sim.step == 40
    assert sim.time == pytest.approx(40 * sim.dt)


def test_settled_particles_carry_their_weight_on_the_floor(bed_factory):
    """Statics: once the bed rests, the walls hold its weight (Σ wall force_z = Σ m g)."""
    sim = bed_factory(count=30)
    sim.run(until=0.5)
    weight = sim.particles.mass.sum() * 9.81
    vertical = sum(w.force[2] for w in sim.walls)
    # measured: the imbalance falls below 0.1 % by 0.4 s at e = 0.5; 2 % leaves room for the
    # residual rocking of a 30-sphere heap
    assert vertical == pytest.approx(-weight, rel=0.02)
    assert sim.kinetic_energy < 1e-3 * weight * 0.02


def test_energies_and_momentum_of_free_flight(glass):
    sim = make(glass, dt=1e-6, gravity=(0, 0, -9.81))
    sim.add_particles([[0.01, 0.01, 0.01]], 1e-3, glass, velocity=[[0.1, 0, 0]],
                      angular_velocity=[[0, 0, 5.0]])
    sim.run(steps=1)
    m = sim.particles.mass[0]
    inertia = sim.particles.inertia[0]
    assert inertia == pytest.approx(0.4 * m * 1e-3 ** 2)
    assert sim.rotational_energy == pytest.approx(0.5 * inertia * 25.0)
    assert sim.momentum[0] == pytest.approx(m * 0.1)
    total = sim.kinetic_energy + sim.potential_energy
    sim.run(steps=1000)
    # free flight under gravity: Verlet conserves kinetic + potential energy exactly up to
    # round-off for a constant force
    assert sim.kinetic_energy + sim.potential_energy == pytest.approx(total, rel=1e-10)


def test_preparing_again_mid_run_does_not_advance_contact_springs(glass, steel):
    """Adding a wall between runs re-prepares the simulation; the force evaluation that does
    must not add a second v_t Δt to the tangential springs (it would show as a different path
    of a sphere pushed sideways while sticking to the floor)."""
    def build(with_far_wall):
        sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.02, 0.02, 0.02)),
                            gravity=(0.3, 0, -9.81), dt=1e-6, threads=1)
        sim.set_default_interaction(restitution=0.5, friction=0.5)
        sim.add_wall(gr.PlaneWall((0, 0, 0), (0, 0, 1), steel))
        if with_far_wall:
            sim.add_wall(gr.PlaneWall((0, 0, 0.02), (0, 0, -1), steel))
        sim.add_particles([[0.01, 0.01, 0.000999]], 1e-3, glass)
        return sim

    reference = build(True)
    reference.run(steps=400)
    staged = build(False)
    staged.run(steps=200)
    staged.add_wall(gr.PlaneWall((0, 0, 0.02), (0, 0, -1), steel))
    staged.run(steps=200)
    # one sphere, so no reordering: the two paths agree to round-off
    assert staged.particles.position[0] == pytest.approx(reference.particles.position[0],
                                                         rel=1e-12, abs=1e-15)
    assert staged.particles.velocity[0] == pytest.approx(reference.particles.velocity[0],
                                                         rel=1e-9, abs=1e-12)


def test_simulated_time_is_counted_in_whole_steps(glass):
    """Time is origin + steps × dt, not a sum of chunk lengths: however the steps are cut into
    runs, the same step has the same time to the last bit (resumed runs rely on it); a time set
    by hand becomes the new origin, and a new dt counts from where it takes over."""
    def build():
        sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.02, 0.02, 0.02)), dt=1.1e-6, threads=1)
        sim.add_particles([[0.01, 0.01, 0.01]], 1e-3, glass)
        return sim

    whole, pieces = build(), build()
    whole.run(steps=1000)
    rng = np.random.default_rng(0)
    while pieces.step < 1000:  # irregular pieces (a running sum of them drifts by 2e-19 s)
        pieces.run(steps=min(int(rng.integers(1, 60)), 1000 - pieces.step))
    assert pieces.time == whole.time == 1000 * 1.1e-6  # exactly: the same expression
    pieces.time = 5.0
    pieces.run(steps=3)
    assert pieces.time == 5.0 + 3 * 1.1e-6
    rayleigh = gr.Simulation(domain=gr.Box((0, 0, 0), (0.02, 0.02, 0.02)), threads=1)
    rayleigh.add_particles([[0.01, 0.01, 0.01]], 1e-3, glass)  # dt: a fraction of Rayleigh's
    rayleigh.run(steps=5)
    first = rayleigh.dt
    rayleigh.add_particles([[0.003, 0.003, 0.003]], 0.5e-3, glass)  # smaller: a smaller dt
    rayleigh.run(steps=4)
    assert rayleigh.dt < first and rayleigh.time == 5 * first + 4 * rayleigh.dt
