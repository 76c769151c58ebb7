"""Clumps in the engine: placement of members, lists, reindexing, deletion, energy, restart."""

import numpy as np
import pytest

import granum as gr
from granum.bodies import orientation
from granum.bodies.template import ClumpTemplate
from granum.errors import ConfigurationError
from granum.io import checkpoint

ROD = ClumpTemplate([[-0.004, 0.0, 0.0], [0.0, 0.0, 0.0], [0.004, 0.0, 0.0]],
                    [0.003, 0.0035, 0.003], name="rod")


def _simulation(gravity=(0.0, 0.0, -9.81), threads=1, size=0.1):
    sim = gr.Simulation(gr.Box([0, 0, 0], [size, size, size]), gravity=gravity, threads=threads,
                        dt=2e-6)
    sim.add_material(gr.Material("grain", density=1200.0, youngs_modulus=5e6,
                                 poisson_ratio=0.3))
    return sim


def _pairs(sim):
    row_start, neighbors = sim._nlist[:2]
    rows = np.repeat(np.arange(len(row_start) - 1), np.diff(row_start))
    return rows, neighbors.astype(np.int64)


def test_members_sit_where_the_body_puts_them():
    sim = _simulation()
    turn = np.array([np.cos(0.4), 0.0, np.sin(0.4), 0.0])  # 0.8 rad about y
    ids = sim.add_clumps(ROD, [[0.05, 0.05, 0.05]], "grain", orientation=[turn],
                         velocity=[0.1, 0.0, 0.0], angular_velocity=[0.0, 0.0, 3.0])
    assert ids.tolist() == [0] and len(sim.bodies) == 1 and len(sim.particles) == 3
    frame = ROD.principal_frame()
    # template point c maps to X + R_turn (c - centre): the orientation turns the template frame
    expected = 0.05 + (orientation.matrix(turn) @ (ROD.centres - frame.centre).T).T
    assert np.allclose(sim.particles.position, expected, rtol=0, atol=1e-15)
    mass = 1200.0 * ROD.mass_properties().volume
    assert np.allclose(sim.particles.mass, mass) and np.isclose(sim.bodies.mass[0], mass)
    arm = sim.particles.position - sim.bodies.position[0]
    assert np.allclose(sim.particles.velocity, [0.1, 0, 0] + np.cross([0, 0, 3.0], arm))
    assert np.array_equal(sim.particles.body, [0, 0, 0])


def test_spheres_of_one_clump_never_pair_but_touch_other_bodies():
    sim = _simulation()
    sim.add_clumps(ROD, [[0.05, 0.05, 0.05], [0.05, 0.05, 0.0575]], "grain")
    sim.add_particles([0.05, 0.0565, 0.05], 0.003, "grain")
    sim.prepare()
    i, j = _pairs(sim)
    body = sim.particles.body
    assert np.all((body[i] < 0) | (body[i] != body[j]))
    assert i.size > 0  # the two rods are neighbours, and the lone sphere touches one


def test_sorting_and_deleting_keep_members_with_their_clump():
    sim = _simulation()
    rng = np.random.default_rng(4)
    centres = np.column_stack([rng.uniform(0.02, 0.08, 12), rng.uniform(0.02, 0.08, 12),
                               np.linspace(0.01, 0.09, 12)])
    sim.add_particles(centres[:4] + [0, 0, 0.0], 0.002, "grain")
    sim.add_clumps(ROD, centres[4:] + [0.0, 0.0, 0.0], "grain",
                   orientation=orientation.normalised(rng.normal(size=(8, 4))))
    member_ids = sim.particles.ids[sim.bodies.members].copy()
    sim.prepare()  # sorts the particles by cell
    sim._rebuild(sort=True)
    assert np.array_equal(sim.particles.ids[sim.bodies.members], member_ids)
    assert np.all(sim.particles.body[sim.bodies.members] ==
                  np.repeat(np.arange(8), 3))
    # delete one member of the third clump: the whole clump goes, the others keep theirs
    doomed = sim.bodies.ids[2]
    one = np.zeros(len(sim.particles), dtype=bool)
    one[sim.bodies.members[sim.bodies.member_start[2]]] = True
    removed = sim.remove_particles(one)
    assert removed.size == 3 and len(sim.bodies) == 7 and doomed not in sim.bodies.ids
    keep = np.delete(member_ids.reshape(8, 3), 2, axis=0).reshape(-1)
    assert np.array_equal(sim.particles.ids[sim.bodies.members], keep)
    assert np.array_equal(sim.particles.body[sim.bodies.members], np.repeat(np.arange(7), 3))
    assert np.count_nonzero(sim.particles.body < 0) == 4
    removed = sim.remove_bodies(sim.bodies.ids == sim.bodies.ids[0])
    assert len(sim.bodies) == 6 and len(sim.particles) == 4 + 18


def test_a_free_clump_flies_as_one_rigid_body():
    """Free flight under gravity, spinning about a tilted axis: the centre of mass follows the
    parabola (velocity Verlet is exact for constant acceleration, to round-off), angular
    momentum is conserved (no torque), and the members keep their distances (rigid)."""
    sim = _simulation()
    turn = orientation.normalised([[0.9, 0.2, -0.3, 0.1]])
    sim.add_clumps(ROD, [[0.05, 0.05, 0.08]], "grain", orientation=turn,
                   velocity=[0.2, -0.1, 0.3], angular_velocity=[5.0, 20.0, -8.0])
    start = sim.bodies.position[0].copy()
    momentum = sim.bodies.angular_momentum[0].copy()
    energy = sim.rotational_energy
    gaps = np.linalg.norm(sim.particles.position[:, None] - sim.particles.position[None], axis=2)
    steps = 5000
    sim.run(steps=steps)
    t = steps * sim.dt
    g = np.array([0.0, 0.0, -9.81])
    expected = start + np.array([0.2, -0.1, 0.3]) * t + 0.5 * g * t * t
    assert np.allclose(sim.bodies.position[0], expected, rtol=0, atol=1e-12)
    assert np.allclose(sim.bodies.angular_momentum[0], momentum, rtol=1e-12, atol=0)
    # the rotational energy of a free body is conserved; the splitting keeps it to O(dt²)
    # without drift: ω dt ≈ 5e-5 here, so 1e-8 relative is generous
    assert abs(sim.rotational_energy - energy) < 1e-8 * energy
    now = np.linalg.norm(sim.particles.position[:, None] - sim.particles.position[None], axis=2)
    assert np.allclose(now, gaps, rtol=0, atol=1e-14)
    assert np.allclose(np.linalg.norm(sim.bodies.quaternion, axis=1), 1.0, atol=1e-14)


def _pile(threads=1):
    sim = _simulation(threads=threads, size=0.04)
    sim.add_walls(gr.box_walls(sim.domain.lower, sim.domain.upper, sim.materials[0]))
    rng = np.random.default_rng(7)
    # rods 14 mm long along x, 7 mm thick: 18 mm apart in x, 12 mm in y, two layers
    grid = np.stack(np.meshgrid([0.011, 0.029], [0.008, 0.02, 0.032], indexing="ij"),
                    -1).reshape(-1, 2)
    centres = np.column_stack([grid, np.full(len(grid), 0.0045)])
    centres = np.concatenate([centres, centres + [0.0, 0.0, 0.0095]])
    sim.add_clumps(ROD, centres + rng.uniform(-5e-4, 5e-4, centres.shape), "grain",
                   orientation=orientation.normalised(
                       np.column_stack([np.ones(len(centres)), 0.05 * rng.normal(size=(
                           len(centres), 3))])))
    return sim


@pytest.mark.parametrize("threads", [1, 2])
def test_a_resumed_clump_run_repeats_the_uninterrupted_one(tmp_path, threads):
    whole = _pile(threads)
    whole.run(steps=600)
    first = _pile(threads)
    first.run(steps=250)
    path = checkpoint.save(first, tmp_path / "c.h5", "hash")
    resumed = _pile(threads)
    checkpoint.restore(resumed, path, "hash")
    resumed.run(steps=350)
    for name, values in whole.particles.arrays().items():
        assert np.array_equal(values, resumed.particles.arrays()[name]), name
    for name in ("position", "quaternion", "angular_momentum", "velocity", "force"):
        assert np.array_equal(getattr(whole.bodies, name), getattr(resumed.bodies, name)), name


def test_bad_clumps_are_refused_naming_the_argument():
    sim = _simulation(size=0.01)
    with pytest.raises(ConfigurationError, match="add_clumps.template"):
        sim.add_clumps(ROD, [[0.005, 0.005, 0.005]], "grain")  # 17 mm long in a 10 mm box
    sim = _simulation()
    with pytest.raises(ConfigurationError, match=r"add_clumps.orientation\[0\]"):
        sim.add_clumps(ROD, [[0.05, 0.05, 0.05]], "grain", orientation=[[0, 0, 0, 0]])
    with pytest.raises(ConfigurationError, match="add_clumps.position"):
        sim.add_clumps(ROD, [[0.05, np.nan, 0.05]], "grain")
    with pytest.raises(ConfigurationError, match="add_clumps.template"):
        sim.add_clumps("rod", [[0.05, 0.05, 0.05]], "grain")


def test_a_clump_counts_once_in_mass_momentum_and_energy():
    sim = _simulation()
    sim.add_clumps(ROD, [[0.05, 0.05, 0.05], [0.03, 0.05, 0.05]], "grain",
                   velocity=[[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]])
    sim.add_particles([0.08, 0.05, 0.05], 0.002, "grain", velocity=[0.0, 0.0, 3.0])
    clump = 1200.0 * ROD.mass_properties().volume
    sphere = 1200.0 * 4 / 3 * np.pi * 0.002 ** 3
    assert np.isclose(sim.total_mass, 2 * clump + sphere, rtol=1e-12)
    assert np.allclose(sim.momentum, [clump, 2 * clump, 3 * sphere], rtol=1e-12)
    assert np.isclose(sim.kinetic_energy, 0.5 * clump * 5 + 0.5 * sphere * 9, rtol=1e-12)


def test_clumps_added_from_arrays_are_written_back_as_explicit_clumps():
    sim = _simulation()
    turn = [np.cos(0.25), 0.0, np.sin(0.25), 0.0]  # half-angle 0.25 rad about y
    sim.add_clumps(ROD, [[0.05, 0.05, 0.05], [0.03, 0.05, 0.05]], "grain",
                   orientation=[turn, [1.0, 0.0, 0.0, 0.0]], velocity=[0.0, 0.0, -1.0])
    case = sim.to_case()
    entry = case["particles"][0]
    assert entry["type"] == "explicit_clumps" and len(entry["position"]) == 2
    assert entry["shape"] == case["shapes"][0]["name"]
    rebuilt = gr.Simulation.from_case(case)
    # the same clumps: centres, orientations, members and masses to round-off
    np.testing.assert_allclose(rebuilt.bodies.position, sim.bodies.position, rtol=1e-12)
    np.testing.assert_allclose(rebuilt.bodies.quaternion, sim.bodies.quaternion, rtol=1e-12)
    np.testing.assert_allclose(rebuilt.particles.position, sim.particles.position, rtol=1e-12)
    np.testing.assert_allclose(rebuilt.bodies.mass, sim.bodies.mass, rtol=1e-12)
    np.testing.assert_allclose(rebuilt.bodies.velocity, sim.bodies.velocity, rtol=1e-12)
