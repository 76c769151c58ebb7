"""Mesh walls against analytic walls, and moving walls carrying particles.

- A sphere dropped on a triangulated plane rebounds exactly as on an analytic plane (same
  restitution, same peak force) whether it lands on a face, an edge or a vertex — the rule of
  one contact per touching feature (granum.kernels.mesh).
- A sphere rolling and sliding across a plane made of many triangles feels the same, smooth
  force as on the analytic plane (the tangential history is carried from triangle to triangle).
- A sphere that cannot spin, resting on the inside of a rotating drum (analytic cylinder or
  triangle mesh), is carried at the wall's surface speed ω R until gravity beats friction.
- A sphere resting on a plate vibrating below lift-off (Γ = Aω²/g = 0.5) moves with the plate.
"""

import numpy as np
import pytest

import granum as gr
from granum.errors import ConfigurationError
from tests.mesh_kernel import needs_mesh_kernel

R = 1e-3


def _sim(dt=1e-6, domain=((-0.05, -0.05, -0.01), (0.05, 0.05, 0.05)), gravity=(0, 0, -9.81)):
    sim = gr.Simulation(domain=gr.Box(*domain), dt=dt, threads=1, gravity=gravity,
                        expected_impact_speed=1.0)
    glass = sim.add_material(gr.Material("glass", 2500.0, 1e7, 0.3))
    sim.set_default_interaction(restitution=0.5, friction=0.5)
    return sim, glass


def _floor(kind, material):
    if kind == "plane":
        return gr.PlaneWall((0, 0, 0), (0, 0, 1), material)
    return gr.MeshWall(gr.parts.plate((-0.04, -0.04, 0), (0.08, 0, 0), (0, 0.08, 0), (8, 8)),
                       material)


def _drop(kind, xy):
    sim, glass = _sim(gravity=(0, 0, 0))
    sim.add_wall(_floor(kind, glass))
    sim.add_particles([[xy[0], xy[1], 1.05 * R]], R, glass, velocity=[[0, 0, -0.5]])
    peak = [0.0]
    sim.add_callback(lambda s: peak.__setitem__(0, max(peak[0], -s.walls[0].force[2])), every=1)
    sim.run(steps=600)
    return sim.particles.velocity[0, 2] / 0.5, peak[0]


@pytest.fixture(scope="module")
def plane_drop():
    return _drop("plane", (0.0, 0.0))


# mesh vertices at multiples of 10 mm; (5 mm, 0) is on an edge, (0, 0) a vertex of 6 triangles
@needs_mesh_kernel
@pytest.mark.parametrize("xy", [(1.3e-3, 2.1e-3), (5e-3, 0.0), (0.0, 0.0), (5e-3, 5e-3)],
                         ids=["face", "edge", "vertex", "diagonal-edge"])
def test_drop_on_triangles_rebounds_as_on_a_plane(plane_drop, xy):
    restitution, peak = _drop("mesh", xy)
    assert restitution == pytest.approx(plane_drop[0], rel=1e-9)
    assert peak == pytest.approx(plane_drop[1], rel=5e-3)
    assert peak == pytest.approx(plane_drop[1], rel=1e-9)



def _fast_drop(kind):
    """A 3 mm sphere at 5 m/s onto the floor (no gravity), face-centred off the mesh's vertices.
    The 100 × 100 plate has 0.8 mm squares: at the peak overlap (~0.6 mm) about 90 triangles lie
    within one radius of the centre, far more than the 32 the candidate scratch used to hold."""
    r = 3e-3
    sim, glass = _sim(dt=2e-7, gravity=(0, 0, 0))
    if kind == "plane":
        sim.add_wall(gr.PlaneWall((0, 0, 0), (0, 0, 1), glass))
    else:
        sim.add_wall(gr.MeshWall(gr.parts.plate((-0.04, -0.04, 0), (0.08, 0, 0), (0, 0.08, 0),
                                                (100, 100)), glass))
    sim.add_particles([[1.3e-4, 2.1e-4, 1.05 * r]], r, glass, velocity=[[0, 0, -5.0]])
    peak = [0.0]
    sim.add_callback(lambda s: peak.__setitem__(0, max(peak[0], -s.walls[0].force[2])), every=1)
    sim.run(steps=4000)  # contact time ~0.5 ms: 0.8 ms covers the whole rebound
    return sim, sim.particles.velocity[0].copy(), peak[0]


@needs_mesh_kernel
def test_fast_drop_on_a_finely_divided_plate_rebounds_as_on_a_plane():
    """Issue #17 item 2: with more triangles in reach than the scratch held, the first 32 by
    triangle number were kept, not the nearest: the rebound got a sideways velocity and a peak
    force 26 % too high, silently. The scratch now grows to the longest triangle list."""
    _, v_plane, peak_plane = _fast_drop("plane")
    sim, v_mesh, peak_mesh = _fast_drop("mesh")
    assert v_plane[2] > 2.0  # it rebounded (restitution 0.5 of 5 m/s)
    # a flat surface of triangles gives the analytic plane's overlap and normal at every step
    # (one contact per feature), so the same law sees the same numbers: round-off only
    assert np.abs(v_mesh[:2]).max() < 1e-12 * 5.0
    assert v_mesh[2] == pytest.approx(v_plane[2], rel=1e-9)
    assert peak_mesh == pytest.approx(peak_plane, rel=1e-9)
    assert sim._walls.cand_f.shape[1] > 32  # the case does overflow the former scratch
    # and the plane's peak is the Hertz impact's: F = 4/3 E* √R δ^1.5 at the largest overlap,
    # δ_max = (15 m v² / (16 E* √R))^0.4 for an elastic impact (Johnson 1985, §11.4); the
    # dashpot of e = 0.5 lowers and advances the peak: it lies below the elastic one, above
    # half of it
    e_star = 1e7 / (2 * (1 - 0.3 ** 2))
    m = 2500.0 * 4 / 3 * np.pi * 3e-3 ** 3
    delta = (15 * m * 25.0 / (16 * e_star * np.sqrt(3e-3))) ** 0.4
    elastic = 4 / 3 * e_star * np.sqrt(3e-3) * delta ** 1.5
    assert 0.5 * elastic < peak_plane < elastic


def _roll(kind):
    sim, glass = _sim(dt=2e-6)
    sim.add_wall(_floor(kind, glass))
    # starts sliding at 0.3 m/s, friction spins it up into rolling; crosses ~6 triangle edges
    sim.add_particles([[-0.0151, 0.0033, R - 2e-6]], R, glass, velocity=[[0.3, 0.1, 0.0]])
    forces = []
    sim.add_callback(lambda s: forces.append(s.walls[0].force.copy()), every=10)
    sim.run(steps=60000)
    return np.array(forces), sim.particles.position[0].copy()


@needs_mesh_kernel
def test_rolling_across_triangles_feels_the_plane_force():
    plane, end_plane = _roll("plane")
    mesh, end_mesh = _roll("mesh")
    assert end_mesh[0] - (-0.0151) > 0.02  # it travelled across several triangles
    assert np.allclose(end_mesh, end_plane, atol=1e-9)
    weight = plane[-1, 2]
    assert np.allclose(mesh, plane, atol=1e-9 * abs(weight) + 1e-12)


@pytest.mark.parametrize("kind", ["cylinder", pytest.param("mesh", marks=needs_mesh_kernel)])
def test_non_spinning_sphere_is_carried_at_the_drum_surface_speed(kind):
    radius, omega = 0.03, 2.0
    sim, glass = _sim(dt=2e-6, domain=((-0.04, -0.02, -0.04), (0.04, 0.02, 0.04)))
    sim.set_default_interaction(restitution=0.3, friction=0.9)
    motion = gr.Rotation((0, 1, 0), angular_velocity=omega)
    if kind == "cylinder":
        drum = gr.CylinderWall((0, -0.01, 0), (0, 1, 0), radius, 0.02, glass)
    else:
        drum = gr.MeshWall(gr.parts.cylinder((0, -0.01, 0), (0, 1, 0), radius, 0.02,
                                             segments=96), glass)
    drum.motion = motion
    sim.add_wall(drum)
    sim.add_particles([[0, 0, -(radius - R) * np.cos(np.pi / 96) + 1e-6]], R, glass)
    sim.particles.inv_inertia[:] = 0.0  # cannot spin: must be carried, not roll
    sim.run(until=0.05)
    x, _, z = sim.particles.position[0]
    v = sim.particles.velocity[0]
    rho = np.hypot(x, z)
    # a sphere that does not spin moves as its contact point: at the wall's speed ω R there
    surface = omega * radius * np.array([z, 0.0, -x]) / rho  # ω ŷ × r, at the wall
    assert np.linalg.norm(v - surface) < 0.01 * omega * radius
    angle = np.degrees(np.arctan2(-x, -z))
    assert 0.0 < angle < np.degrees(np.arctan(0.9))  # carried up, not yet sliding back


@pytest.mark.parametrize("kind", ["plane", pytest.param("mesh", marks=needs_mesh_kernel)])
def test_sphere_on_vibrating_plate_moves_with_it(kind):
    amplitude, frequency = 5e-5, 50.0  # Γ = A ω² / g ≈ 0.5: no lift-off
    sim, glass = _sim(dt=5e-6)
    plate = _floor(kind, glass)
    plate.motion = gr.Vibration((0, 0, 1), amplitude, frequency)
    sim.add_wall(plate)
    sim.add_particles([[0.0013, 0.0021, R + 2e-6]], R, glass)
    errors = []

    def check(s):
        if s.time > 0.02:
            rotation, offset = plate.motion.pose(s.time)
            errors.append(s.particles.velocity[0, 2] - plate.motion.velocity_at([[0, 0, 0]],
                                                                                s.time)[0, 2])

    sim.add_callback(check, every=20)
    sim.run(until=0.06)
    peak = amplitude * 2 * np.pi * frequency
    assert np.max(np.abs(errors)) < 0.05 * peak
    assert plate.velocity[2] == pytest.approx(plate.motion.velocity_at([[0, 0, 0]],
                                                                       sim.time)[0, 2])


def test_too_fast_motion_is_refused_with_the_limit():
    sim, glass = _sim(dt=1e-5)
    plate = gr.PlaneWall((0, 0, 0), (0, 0, 1), glass)
    plate.motion = gr.Translation((0, 0, 10.0))  # 1e-4 m per step = 0.1 radius
    sim.add_wall(plate)
    sim.add_particles([[0, 0, 0.01]], R, glass)
    with pytest.raises(ConfigurationError, match=r"walls\[0\]\.motion.*5e-05 m per step"):
        sim.run(steps=5)
