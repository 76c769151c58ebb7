"""contacts.pvd holds the tangential and total force of every contact, particle–wall contacts
(planes, cylinders, meshes) and the material and wall names, checked against values computed
independently of the writer: Mindlin's spring on a known displacement, the Coulomb cap, m g of
a bead resting on a wall, and the forces the kernel applied."""

import math

import meshio
import numpy as np
import pytest

import granum as gr
from granum.io import ContactVTK
from granum.walls import parts

BEAN = gr.Material("soybean", 1200, 1.0e7, 0.25)
STEEL = gr.Material("steel", 7850, 2e11, 0.3)
FRICTION = 0.3


def effective(first, second):
    """E* and G* of a pair (Hertz: 1/E* = Σ (1-ν²)/E; Mindlin: 1/G* = Σ (2-ν)/G)."""
    def shear(m):
        return m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio))

    youngs = 1.0 / sum((1.0 - m.poisson_ratio ** 2) / m.youngs_modulus for m in (first, second))
    shear_eff = 1.0 / sum((2.0 - m.poisson_ratio) / shear(m) for m in (first, second))
    return youngs, shear_eff


def frame(sim, folder):
    """The contact frame the writer writes now, read back with meshio."""
    writer = ContactVTK(every_steps=1)
    writer.start(sim, folder)
    writer.write(sim)
    return meshio.read(folder / "contacts" / f"contacts_{sim.step:010d}.vtu")


def pressed_pair(restitution=0.5, gravity=(0.0, 0.0, 0.0)):
    radius, overlap = 0.005, 2e-5
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.05, 0.05, 0.05)), gravity=gravity,
                        threads=1)
    sim.set_interaction(BEAN, BEAN, restitution=restitution, friction=FRICTION)
    sim.add_particles([[0.02, 0.025, 0.025], [0.02 + 2 * radius - overlap, 0.025, 0.025]],
                      radius, BEAN)
    sim.prepare()
    return sim, radius, overlap


@pytest.mark.parametrize("spring", [1e-7, 1e-4])
def test_tangential_force_is_mindlin_on_the_stored_displacement(tmp_path, spring):
    """Two beads pressed together at rest with a tangential displacement ξ (along z) in their
    spring: F_t = -8 G* √(R* δ) ξ while that is below μ F_n (ξ = 0.1 µm), μ F_n against ξ
    when it is not (ξ = 0.1 mm: the contact slides), F_n = 4/3 E* √R* δ^3/2 (Hertz)."""
    sim, radius, overlap = pressed_pair()
    tangential_slots = slice(len(sim.contact.normal.history),
                             len(sim.contact.normal.history) + 3)
    history = sim._nlist[2]
    touching = np.flatnonzero(sim._nlist[3])
    assert len(touching) == 1
    history[touching[0], tangential_slots] = (0.0, 0.0, spring)
    mesh = frame(sim, tmp_path)
    youngs, shear = effective(BEAN, BEAN)
    r_eff = radius / 2
    normal = 4.0 / 3.0 * youngs * math.sqrt(r_eff) * overlap ** 1.5
    elastic = 8.0 * shear * math.sqrt(r_eff * overlap) * spring
    expected = -min(elastic, FRICTION * normal)
    assert (elastic < FRICTION * normal) == (spring < 1e-5)  # one sticks, one slides
    cells = mesh.cell_data
    assert mesh.cells_dict["line"].shape == (1, 2)
    # rounding only: the same formulas evaluated in another order (1e-12)
    assert cells["normal_force"][0][0] == pytest.approx(normal, rel=1e-12)
    assert np.allclose(cells["tangential_force"][0][0], [0, 0, expected], rtol=1e-12, atol=0)
    total = cells["force"][0][0]
    n = cells["normal"][0][0]
    assert np.allclose(total, [0, 0, expected] - normal * n, rtol=1e-12, atol=0)
    assert abs(n[0]) == 1.0  # the line between the two centres, along x


@pytest.mark.parametrize("slide_speed, slides", [(0.02, False), (0.1, True)])
def test_contact_forces_are_those_the_kernel_applied(tmp_path, slide_speed, slides):
    """A bead driven obliquely into another, without gravity or damping (restitution 1): after
    each step the kernel's force on each bead is the force of their one contact, evaluated at
    the current positions with the spring the step left (velocity Verlet), which the writer
    re-evaluates the same way (measured: equal to 2e-16); 1e-12 of the force allows for
    rounding. At 0.02 m/s along z the contact sticks, at 0.1 m/s it reaches the Coulomb cap."""
    sim, radius, overlap = pressed_pair(restitution=1.0)
    s = sim.particles
    s.velocity[:] = [[0.0, 0.0, 0.0], [-0.1, 0.0, slide_speed]]  # pressing in and sliding
    ratios = []
    for _ in range(5):
        sim.run(steps=1)
        mesh = frame(sim, tmp_path)
        force = mesh.cell_data["force"][0]
        assert force.shape == (1, 3)
        first = int(np.flatnonzero(s.ids == mesh.cell_data["first"][0][0])[0])
        second = 1 - first
        scale = np.linalg.norm(s.force[first])
        assert np.allclose(force[0], s.force[first], rtol=0, atol=1e-12 * scale)
        assert np.allclose(-force[0], s.force[second], rtol=0, atol=1e-12 * scale)
        tangential = np.linalg.norm(mesh.cell_data["tangential_force"][0][0])
        ratios.append(tangential / (FRICTION * mesh.cell_data["normal_force"][0][0]))
    assert min(ratios) > 0.1  # a real tangential force
    assert (max(ratios) > 1 - 1e-9) == slides and max(ratios) < 1 + 1e-9


def resting_bead(kind):
    """A bead at rest on a floor (plane, mesh rectangle or the bottom of a horizontal inner
    cylinder) at Hertz's equilibrium overlap under its weight."""
    radius, g = 0.004, 9.81
    mass = BEAN.density * 4.0 / 3.0 * math.pi * radius ** 3
    youngs, _ = effective(BEAN, STEEL)
    # m g = 4/3 E* √R δ^3/2 with R* = r on a wall (infinite radius and mass)
    overlap = (3.0 * mass * g / (4.0 * youngs * math.sqrt(radius))) ** (2.0 / 3.0)
    sim = gr.Simulation(domain=gr.Box((-0.03, -0.03, -0.03), (0.03, 0.03, 0.03)), threads=1)
    sim.set_interaction(BEAN, STEEL, restitution=0.5, friction=FRICTION)
    floor = -0.02
    if kind == "plane":
        sim.add_wall(gr.PlaneWall((0, 0, floor), (0, 0, 1), STEEL, label="floor"))
    elif kind == "mesh":
        sim.add_wall(gr.MeshWall(parts.rectangle(center=(0.0, 0.0, floor), normal=(0, 0, 1),
                                                 size=(0.03, 0.03), divisions=(3, 3)), STEEL,
                                 label="floor"))
    else:  # an inner cylinder of radius 0.02 along x: its bottom line is at z = -0.02
        sim.add_wall(gr.CylinderWall((-0.025, 0, 0), (1, 0, 0), -floor, 0.05, STEEL,
                                     label="floor"))
    sim.add_particles([[0.001, 0.0, floor + radius - overlap]], radius, BEAN)
    return sim, mass * g, radius, overlap


@pytest.mark.parametrize("kind", ["plane", "mesh", "cylinder"])
def test_a_bead_resting_on_a_wall_feels_its_weight(tmp_path, kind):
    """Wall contacts are written as a line from the bead's centre to the contact point with
    normal force m g: the bead starts at rest at the equilibrium overlap, so it stays there up
    to rounding; 1e-6 of m g leaves room for the tiny oscillation that rounding of the start
    overlap excites and is far below any error of the law's inputs (R* = r/2 instead of r
    would give 2^(1/2) - 1 = 41 %)."""
    sim, weight, radius, overlap = resting_bead(kind)
    sim.run(steps=200)
    mesh = frame(sim, tmp_path)
    cells = mesh.cell_data
    assert mesh.cells_dict["line"].shape == (1, 2)
    assert cells["normal_force"][0][0] == pytest.approx(weight, rel=1e-6)
    assert np.allclose(cells["force"][0][0], [0, 0, weight], rtol=1e-6, atol=1e-9 * weight)
    assert np.linalg.norm(cells["tangential_force"][0][0]) < 1e-6 * weight
    assert np.allclose(cells["normal"][0][0], [0, 0, -1], atol=1e-9)
    assert cells["wall"][0][0] == 0 and cells["second"][0][0] == -1
    centre, point = mesh.points[mesh.cells_dict["line"][0]]
    assert np.allclose(centre, sim.particles.position[0], rtol=0, atol=0)
    assert point[2] == pytest.approx(-0.02, abs=1e-12)  # on the floor, under the centre
    assert np.allclose(point[:2], centre[:2], rtol=0, atol=1e-12)
    # names ParaView (and meshio) read back: materials and walls by index
    names = {k: int(v[0]) for k, v in mesh.field_data.items()}
    assert names == {"material:soybean": 0, "material:steel": 1, "wall:floor": 0}
    assert cells["material_first"][0][0] == 0 and cells["material_second"][0][0] == 1
