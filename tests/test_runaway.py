"""Nothing lost, nothing silently wrong (issue #17): runaway particles stop the run, escaped
particles are counted, particles started inside walls are refused, a full mesh contact list
stops the run (granum.guards)."""

import numpy as np
import pytest

import granum as gr
from granum.errors import GeometryError, SimulationError
from granum.guards import EscapeWarning
from tests.mesh_kernel import needs_mesh_kernel

R = 1e-3


def _sim(dt=None, **kwargs):
    sim = gr.Simulation(domain=gr.Box((-0.02, -0.02, -0.01), (0.02, 0.02, 0.05)), dt=dt,
                        threads=1, expected_impact_speed=1.0, **kwargs)
    glass = sim.add_material(gr.Material("glass", 2500.0, 1e7, 0.3))
    return sim, glass


def test_particle_at_300_m_per_s_stops_the_run_naming_dt():
    sim, glass = _sim()
    sim.add_wall(gr.PlaneWall((0, 0, 0), (0, 0, 1), glass))
    ids = sim.add_particles([[0, 0, 0.02], [0.01, 0.01, 0.02]], R, glass,
                            velocity=[[0, 0, -300.0], [0, 0, 0]])
    sim.prepare()
    # default dt = 0.2 × Rayleigh ≈ 17 µs: 300 m/s drifts ~5 mm = 5 radii per step
    assert 300.0 * sim.dt > 0.5 * R
    with pytest.raises(SimulationError) as error:
        sim.run(steps=10)
    message = str(error.value)
    assert f"ids {int(ids[0])}" in message and "too large for this speed" in message
    assert "1 particle(s)" in message  # the particle at rest is not blamed
    assert sim.step == 0  # caught in the very first drift, before it reached the floor


def test_dt_five_times_rayleigh_stops_instead_of_losing_particles():
    """With allow_large_time_step at 5 × the Rayleigh step, a bed settling on a floor explodes:
    it used to pass through the floor and leave the domain at km/s with exit code 0."""
    sim, glass = _sim()
    sim.add_wall(gr.PlaneWall((0, 0, 0), (0, 0, 1), glass))
    sim.fill_lattice((-0.008, -0.008, R), (0.008, 0.008, 0.01), 2.02 * R, R, glass)
    rayleigh = sim.rayleigh_time_step()
    sim.dt_requested = 5 * rayleigh
    sim.allow_large_time_step = True
    with pytest.raises(SimulationError, match="too large for this speed|non-finite"):
        sim.run(steps=20000)
    assert np.all(sim.domain.contains(sim.particles.position))  # stopped before any left
    assert sim.statistics["escaped"] == 0


def test_escaped_particle_is_removed_counted_and_named():
    sim, glass = _sim(gravity=(0, 0, 0))
    # a plane the particle is behind: it drifts out through the bottom of the domain, and
    # the warning names the plane it is behind
    sim.add_wall(gr.PlaneWall((0, 0, 0.04), (0, 0, 1), glass))
    ids = sim.add_particles([[0, 0, 0.0], [0.01, 0, 0.02]], R, glass,
                            velocity=[[0, 0, -1.0], [0, 0, 0]])
    with pytest.warns(EscapeWarning, match=rf"ids {int(ids[0])} through walls\[0\] \(plane\)"):
        sim.run(steps=2000)  # 10 mm down at 1 m/s takes ~600 steps
    assert sim.statistics["escaped"] == 1
    assert sim.statistics["escaped_ids"] == [int(ids[0])]
    assert sim.particles.ids.tolist() == [int(ids[1])]


def test_escape_stop_raises_and_open_side_is_named():
    sim, glass = _sim(gravity=(0, 0, 0), escape="stop")
    sim.add_particles([[0.0195, 0, 0.02]], R, glass, velocity=[[1.0, 0, 0]])
    with pytest.raises(SimulationError, match="side of the domain no wall closes"):
        sim.run(steps=2000)


def test_outlet_outside_the_domain_takes_particles_before_they_count_as_escaped():
    sim, glass = _sim(gravity=(0, 0, 0))
    sim.add_outlet(gr.Outlet(gr.BoxRegion((0.02, -0.02, -0.01), (0.05, 0.02, 0.05)),
                             interval=1e-4))
    sim.add_particles([[0.0195, 0, 0.02]], R, glass, velocity=[[1.0, 0, 0]])
    sim.run(steps=2000)
    assert len(sim.particles) == 0
    assert sim.statistics["escaped"] == 0


def test_bad_escape_policy_names_the_argument():
    with pytest.raises(gr.ConfigurationError, match="escape"):
        _sim(escape="ignore")


@pytest.mark.parametrize("kind", ["plane", "cylinder",
                                  pytest.param("mesh", marks=needs_mesh_kernel)])
def test_sphere_started_inside_a_wall_is_refused(kind):
    """A sphere placed 2.3 mm into the floor was thrown out at 37 m/s; now the start is
    refused like overlapping pairs are, naming particle, wall and overlap."""
    sim, glass = _sim()
    if kind == "plane":
        sim.add_wall(gr.PlaneWall((0, 0, 0), (0, 0, 1), glass))
        position = [0.001, 0.002, R - 2.3e-4]
    elif kind == "cylinder":
        sim.add_wall(gr.CylinderWall((0, 0, 0), (0, 0, 1), 0.015, 0.05, glass))
        position = [0.015 - R + 2.3e-4, 0, 0.02]
    else:
        sim.add_wall(gr.MeshWall(gr.parts.plate((-0.02, -0.02, 0), (0.04, 0, 0), (0, 0.04, 0),
                                                (4, 4)), glass, label="floor"))
        position = [0.001, 0.002, R - 2.3e-4]
    ids = sim.add_particles([position, [0.005, 0.005, 0.01]], R, glass)
    with pytest.raises(GeometryError) as error:
        sim.prepare()
    message = str(error.value)
    assert f"particle id {int(ids[0])}" in message
    assert f"walls[0] ({kind}" in message
    assert "0.00023 m" in message and "overlap_tolerance = 0.01" in message


def test_wall_overlap_within_tolerance_is_accepted():
    sim, glass = _sim()
    sim.add_wall(gr.PlaneWall((0, 0, 0), (0, 0, 1), glass))
    sim.add_particles([[0, 0, R - 0.005 * R]], R, glass)  # 0.5 % of r, tolerance 1 %
    sim.prepare()
    sim.overlap_tolerance = 0.001
    with pytest.raises(GeometryError, match="overlap_tolerance = 0.001"):
        sim._check_start_wall_overlaps()


@needs_mesh_kernel
def test_full_mesh_contact_list_stops_the_run(monkeypatch):
    """A sphere in the corner of a box touches the floor and a side: two contacts. With room
    for one, the second's history would be lost: the run stops, naming the count and the
    capacity, during the run (the next test: at start)."""
    from granum.walls import tables

    monkeypatch.setattr(tables, "MESH_CONTACT_CAPACITY", 1)
    sim, glass = _sim(dt=1e-6)
    sim.add_wall(gr.MeshWall(gr.parts.box((-0.01, -0.01, 0), (0.01, 0.01, 0.02),
                                          open_top=True), glass))
    # touching the side (one contact), falling 0.2 mm onto the floor: the second contact
    # comes during the run (~400 steps)
    sim.add_particles([[-0.01 + 0.999 * R, 0.0, 1.2 * R]], R, glass, velocity=[[0, 0, -0.5]])
    with pytest.raises(SimulationError, match=r"touches 2 mesh features, and its contact "
                                              r"list holds 1 .*MESH_CONTACT_CAPACITY = 1"):
        sim.run(steps=2000)
    assert 300 < sim.step < 500


def test_run_goes_on_after_its_last_particle_escaped():
    sim, glass = _sim(gravity=(0, 0, 0))
    sim.add_particles([[0.0195, 0, 0.02]], R, glass, velocity=[[1.0, 0, 0]])
    with pytest.warns(EscapeWarning, match="side of the domain no wall closes"):
        sim.run(steps=2000)  # out after ~500 steps (0.5 mm at 1 m/s, dt ≈ 17 µs: ~30 steps)
    assert sim.step == 2000 and len(sim.particles) == 0
    assert sim.statistics["escaped"] == 1


@needs_mesh_kernel
def test_full_mesh_contact_list_at_start_stops_before_the_first_step(monkeypatch):
    from granum.walls import tables

    monkeypatch.setattr(tables, "MESH_CONTACT_CAPACITY", 1)
    sim, glass = _sim(dt=1e-6)
    sim.add_wall(gr.MeshWall(gr.parts.box((-0.01, -0.01, 0), (0.01, 0.01, 0.02),
                                          open_top=True), glass))
    sim.add_particles([[-0.01 + 0.999 * R, 0.0, 0.999 * R]], R, glass)
    with pytest.raises(SimulationError, match="touches 2 mesh features"):
        sim.prepare()
