"""walls.pvd draws every wall kind at its current pose: moving meshes (a turning drum, a
sliding gate), cylinders and clipped planes, named as in series.csv; the run's file list names
only files that exist."""

import meshio
import numpy as np
import pytest

import granum as gr
from granum.io.pvd import TimeSeries
from granum.walls import parts

STEEL = gr.Material("steel", 7850, 2e11, 0.3)
BEAN = gr.Material("soybean", 1200, 2.6e7, 0.25)


def moving_mesh_simulation():
    """A drum (mesh cylinder) turning about its own axis, a gate sliding along x, a fixed
    plane floor and a fixed cylinder, with a few beads inside the drum."""
    sim = gr.Simulation(domain=gr.Box((-0.06, -0.06, -0.06), (0.06, 0.06, 0.06)), threads=1)
    drum_mesh = parts.drum(center=(0.0, 0.0, 0.0), axis=(0.0, 1.0, 0.0), radius=0.04,
                           length=0.06, segments=24)
    # a rotation about an axis through a point off the origin: R and o both matter
    drum = gr.MeshWall(drum_mesh, STEEL, label="drum",
                       motion=gr.Rotation(axis=(0, 1, 0), rpm=300.0, point=(0.0, 0.0, 0.001)))
    gate = gr.MeshWall(parts.rectangle(center=(0.0, 0.0, -0.045), normal=(0, 0, 1),
                                       size=(0.02, 0.02)), STEEL, label="gate",
                       motion=gr.Translation(velocity=(2.0, 0.0, 0.0)))
    sim.add_walls([drum, gate, gr.PlaneWall((0, 0, -0.05), (0, 0, 1), STEEL),
                   gr.CylinderWall((0, 0, -0.05), (0, 0, 1), 0.055, 0.1, STEEL)])
    sim.add_particles([[0.0, 0.0, -0.02], [0.01, 0.0, -0.025], [-0.01, 0.0, -0.03]], 0.004, BEAN)
    sim.add_output(gr.io.WallVTK(every_steps=40))
    sim.add_output(gr.io.SeriesCSV(every_steps=40))
    return sim


@pytest.fixture(scope="module")
def moving_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("walls")
    sim = moving_mesh_simulation()
    summary = gr.Runner(sim, out, steps=120, progress=None).run()
    return sim, out, summary


def frames(out):
    series = TimeSeries(out / "walls.pvd")
    series.load(keep_until_step=10**12)
    return series.frames


def test_moving_meshes_are_written_at_the_pose_of_each_step(moving_run):
    """Fails on the engine before this change: mesh walls were never drawn (no walls.pvd for a
    case of meshes, and here only the plane and cylinder). Each frame's triangles of a moving
    mesh are its reference vertices under the motion's own pose at the frame's time (R, o from
    Motion.state, independent of the writer and of the stepper's pose tables)."""
    sim, out, _ = moving_run
    listed = frames(out)
    assert [step for _, step, _ in listed] == [0, 40, 80, 120]
    for time, step, name in listed:
        mesh = meshio.read(out / name)
        triangles = mesh.cells_dict["triangle"]
        owner = mesh.cell_data["wall"][0]
        assert set(owner.tolist()) == {0, 1, 2, 3}  # both meshes, the plane, the cylinder
        for index in (0, 1):
            wall = sim.walls[index]
            rotation, offset, _, _ = wall.motion.state(np.array([time]))
            expected = wall.mesh.vertices @ rotation[0].T + offset[0]
            drawn = mesh.points[triangles[owner == index]]
            assert drawn.shape == (len(wall.mesh), 3, 3)
            # the same product in another order: equal to rounding (1e-12 of the 0.06 m size)
            assert np.allclose(drawn, expected[wall.mesh.faces], rtol=0, atol=1e-12 * 0.06)
        if step > 0:  # they did move: the gate by 2 m/s × t, the drum by 300 rpm × t
            gate = mesh.points[triangles[owner == 1]].reshape(-1, 3)
            assert np.isclose(gate[:, 0].mean(), 2.0 * time, rtol=1e-9)


def test_wall_frames_name_the_walls_and_carry_their_loads(moving_run):
    sim, out, _ = moving_run
    mesh = meshio.read(out / frames(out)[-1][2])
    names = {name: int(value[0]) for name, value in mesh.field_data.items()}
    assert names == {"wall:drum": 0, "wall:gate": 1, "wall:wall2_plane": 2,
                     "wall:wall3_cylinder": 3}
    owner = mesh.cell_data["wall"][0]
    for index, wall in enumerate(sim.walls):
        assert np.array_equal(mesh.cell_data["force"][0][owner == index][0], wall.force)
        assert np.array_equal(mesh.cell_data["torque"][0][owner == index][0], wall.torque)


def test_the_file_list_names_only_files_that_exist(moving_run, tmp_path):
    _, out, summary = moving_run
    assert "walls.pvd" in summary["files"]
    for name in summary["files"]:
        assert (out / name).is_file(), name
    # a case without walls writes no walls.pvd, and the list does not name one
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.05, 0.05, 0.05)), threads=1)
    sim.add_particles([[0.02, 0.02, 0.02]], 0.004, BEAN)
    sim.add_output(gr.io.WallVTK(every_steps=5))
    summary = gr.Runner(sim, tmp_path, steps=5, progress=None).run()
    assert not (tmp_path / "walls.pvd").exists()
    assert "walls.pvd" not in summary["files"]
    for name in summary["files"]:
        assert (tmp_path / name).is_file(), name


def test_a_moving_plane_is_clipped_at_its_current_pose(tmp_path):
    """A plane lifted along its normal is drawn where it is, not where it started."""
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.05, 0.05, 0.05)), threads=1)
    floor = gr.PlaneWall((0, 0, 0.01), (0, 0, 1), STEEL, label="piston")
    floor.motion = gr.Translation(velocity=(0.0, 0.0, 0.5))
    sim.add_wall(floor)
    sim.add_particles([[0.025, 0.025, 0.03]], 0.004, BEAN)
    writer = gr.io.WallVTK(every_steps=1)
    writer.start(sim, tmp_path)
    sim.run(steps=50)
    writer.write(sim)
    mesh = meshio.read(tmp_path / "walls" / "walls_0000000050.vtu")
    # plane_polygon rounds its vertices to 1e-12 of the domain's 0.05 m to merge duplicates
    assert np.allclose(mesh.points[:, 2], 0.01 + 0.5 * sim.time, rtol=0, atol=1e-12 * 0.05)
    assert len(mesh.points) == 4  # the square cut of the domain


def test_the_hopper_case_draws_its_labelled_meshes(tmp_path):
    """examples/hopper_discharge.yaml (its walls: a mesh hopper and a mesh gate labelled
    ``hopper`` and ``gate``), shortened to a few beads and steps: before this change its walls
    folder stayed empty and series.csv said wall0_mesh, wall1_mesh."""
    import csv

    import yaml

    from tests.case_helpers import ROOT

    case = yaml.safe_load((ROOT / "examples" / "hopper_discharge.yaml").read_text())
    case["contact"] = {"normal": "hertz", "tangential": "mindlin"}  # a kernel the suite has
    for interaction in case["interactions"]:
        interaction.pop("rolling_friction", None)
    case.pop("factories")
    case.pop("outlets")
    case["threads"] = 1
    case["particles"] = [{"type": "random", "lower": [-0.02, -0.02, 0.05],
                          "upper": [0.02, 0.02, 0.08], "count": 10, "radius": 2e-3,
                          "material": "glass"}]
    case["run"] = {"steps": 20}
    case["outputs"] = [{"type": "walls_vtk", "every_steps": 10},
                       {"type": "series_csv", "every_steps": 10}]
    sim = gr.Simulation.from_case(case)
    summary = gr.Runner(sim, tmp_path, progress=None).run()
    assert "walls.pvd" in summary["files"]
    listed = frames(tmp_path)
    assert [step for _, step, _ in listed] == [0, 10, 20]
    mesh = meshio.read(tmp_path / listed[-1][2])
    owner = mesh.cell_data["wall"][0]
    assert np.count_nonzero(owner == 0) == len(sim.walls[0].mesh)
    assert np.count_nonzero(owner == 1) == len(sim.walls[1].mesh)
    assert set(mesh.field_data) == {"wall:hopper", "wall:gate"}
    with open(tmp_path / "series.csv", newline="") as file:
        header = next(csv.reader(file))
    assert "hopper_force_z" in header and "gate_torque_x" in header
    assert not [column for column in header if column.startswith("wall")]
