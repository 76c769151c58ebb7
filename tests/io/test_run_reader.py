"""granum.open_run: a run folder read back equals the simulation's own arrays; a run in
progress can be followed; a folder that is no run is named as such."""

import json
import math

import numpy as np
import pytest

import granum as gr
from granum.case import case_hash
from granum.io.frame_reader import RunReadError
from granum.io.vtk_contacts import contact_pairs
from tests.analysis.synthetic import FrameWriter
from tests.case_helpers import finished_small_run, small_case


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    return finished_small_run(tmp_path_factory.mktemp("run"))


def test_particle_frames_are_the_simulation_arrays(finished):
    sim, out, _ = finished
    run = gr.open_run(out)
    frames = run.frames
    assert len(frames) == 4 and frames.steps.tolist() == [0, 200, 400, 600]
    assert frames.times[-1] == sim.time
    last = frames[-1]
    s = sim.particles
    assert last.step == 600 and last is frames.at(sim.time) and frames[3] is last
    assert np.array_equal(last.position, s.position)
    assert np.array_equal(last.velocity, s.velocity)
    assert np.array_equal(last.radius, s.radius)
    assert np.array_equal(last.ids, s.ids)
    assert np.array_equal(last["angular_velocity"], s.angular_velocity)
    assert np.array_equal(last.force, s.force)
    # mass from the case's densities × sphere volume: float rounding only
    assert np.allclose(last.mass, s.mass, rtol=1e-13, atol=0)
    assert {"id", "radius", "velocity", "material"} <= set(last.fields)
    assert frames.at(0.6 * sim.time).step == 400  # nearest frame by time
    assert [f.step for f in frames] == [0, 200, 400, 600]
    with pytest.raises(IndexError, match="lists 4 frames"):
        frames[4]
    with pytest.raises(KeyError, match="no field 'pressure'"):
        last["pressure"]


def test_series_units_wall_loads_case_and_summary(finished):
    sim, out, summary = finished
    run = gr.open_run(out)
    series = run.series
    assert series["step"].tolist() == list(range(0, 601, 50))
    final = series.iloc[-1]
    assert final["time"] == sim.time and final["kinetic_energy"] == sim.kinetic_energy
    assert run.units["kinetic_energy"] == "J" and run.units["time"] == "s"
    assert series.attrs["units"]["mass_in_domain"] == "kg"
    labels = [w["label"] for w in summary["final"]["walls"]]
    assert run.wall_labels == labels
    loads = run.wall_loads
    for label, wall in zip(labels, sim.walls, strict=True):
        table = loads[label]
        assert list(table.columns) == ["time", "step", "force_x", "force_y", "force_z",
                                       "torque_x", "torque_y", "torque_z"]
        assert np.array_equal(table.iloc[-1][["force_x", "force_y", "force_z"]].to_numpy(),
                              np.asarray(wall.force))
        assert table.attrs["units"]["torque_z"] == "N·m"
    walls = run.wall_frames[-1]
    for index, wall in enumerate(sim.walls):
        assert np.array_equal(walls.force[walls.wall == index][0], wall.force)
    floor = next(i for i, w in enumerate(sim.walls) if getattr(w, "normal", [0, 0, 0])[2] == 1)
    points, triangles = walls.surface(floor)
    assert np.allclose(points[:, 2], 0.0) and triangles.max() < len(points)
    # the case: the copy the run wrote is the case it ran (same physics hash as the summary)
    assert case_hash(run.case) == summary["case_hash"]
    assert run.materials == ["soybean", "steel"]
    assert run.summary == json.loads((out / "summary.json").read_text())


def test_contact_frames_are_the_simulation_contacts(finished):
    sim, out, _ = finished
    contacts = gr.open_run(out).contacts
    assert contacts.steps.tolist() == [0, 300, 600]
    last = contacts[-1]
    first, second, overlap, _ = contact_pairs(sim)
    ids = sim.particles.ids
    pair = ~last.on_wall  # particle pairs; particle-wall contacts where the writer adds them
    assert pair.sum() == len(first) > 0
    assert {tuple(p) for p in last.pairs[pair]} == set(zip(ids[first], ids[second],
                                                          strict=True))
    assert np.allclose(np.sort(last["overlap"][pair]), np.sort(overlap), rtol=1e-12, atol=0)
    assert last.normal_force.shape == (last.count,)


def test_the_case_comes_from_the_checkpoint_without_the_copy(finished, tmp_path):
    _, out, summary = finished
    import shutil

    folder = tmp_path / "old"
    shutil.copytree(out, folder)
    (folder / "case.yaml").unlink()
    run = gr.open_run(folder)
    assert case_hash(run.case) == summary["case_hash"]
    (folder / "checkpoint.h5").unlink()
    with pytest.raises(RunReadError, match="no case.yaml"):
        _ = run.case


def test_a_run_in_progress_is_followed(tmp_path):
    """Frames and the series are read again when their files change; the units come from
    series.meta.json when the run wrote one, else granum's own column units."""
    writer = FrameWriter(tmp_path)
    run = gr.open_run(tmp_path)
    # a factory-fed run's first frame holds no particle (meshio cannot read such a file)
    writer.write(0, 0.0, np.zeros(0, dtype=np.int64), np.zeros((0, 3)), np.zeros((0, 3)))
    writer.write(1, 0.1, [1, 2], np.full((2, 3), 0.1), np.zeros((2, 3)))
    frames = run.frames
    assert len(frames) == 2
    empty = frames[0]
    assert len(empty) == 0 and empty.position.shape == (0, 3)
    assert empty.velocity.shape == (0, 3) and empty.ids.dtype == np.int64
    seen = [f.step for f in frames]
    writer.write(2, 0.2, [1, 2, 3], np.ones((3, 3)), np.zeros((3, 3)))
    assert seen == [0, 1] and len(frames) == 3 and len(frames[-1].ids) == 3
    assert [f.step for f in frames[::2]] == [0, 2] and frames[-2].step == 1
    assert math.isclose(frames.at(0.19).time, 0.2)
    with pytest.raises(RunReadError, match="no series.csv.*series_csv"):
        _ = run.series
    (tmp_path / "series.csv").write_text("time,step,hopper_force_z\n0.0,0,1.5\n")
    assert run.units == {"time": "s", "step": "", "hopper_force_z": "N"}
    # the fallback is the writers' own table (granum.io.units), so factory and outlet totals
    # of a run without series.meta.json keep their units too
    (tmp_path / "series.csv").write_text("time,step,hopper_force_z,outlet0_mass_flow,"
                                         "factory0_inserted_mass,mystery\n0.0,0,1.5,0,0,1\n")
    assert run.units == {"time": "s", "step": "", "hopper_force_z": "N",
                         "outlet0_mass_flow": "kg/s", "factory0_inserted_mass": "kg"}
    (tmp_path / "series.csv").write_text("time,step,hopper_force_z\n0.0,0,1.5\n")
    assert run.wall_loads["hopper"]["force_z"].tolist() == [1.5]
    (tmp_path / "series.csv").write_text("time,step,hopper_force_z,outlet_rate\n"
                                         "0.0,0,1.5,0\n0.1,1,2.5,0.25\n")
    (tmp_path / "series.meta.json").write_text(json.dumps({"columns": {
        "outlet_rate": {"unit": "kg/s", "description": "mass leaving the outlet per second"},
        "hopper_force_z": {"unit": "N", "description": "z force on the hopper"}}}))
    assert run.series["hopper_force_z"].tolist() == [1.5, 2.5]
    assert run.units["outlet_rate"] == "kg/s" and run.units["time"] == "s"
    assert run.descriptions["outlet_rate"].startswith("mass leaving")
    with pytest.raises(RunReadError, match="summary.json.*when the run ends"):
        _ = run.summary
    with pytest.raises(RunReadError, match="no walls.pvd"):
        len(run.wall_frames)


def test_a_folder_that_is_no_run_is_refused(tmp_path):
    with pytest.raises(RunReadError, match="does not exist"):
        gr.open_run(tmp_path / "nowhere")
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(RunReadError, match="not a granum run folder.*summary.json.*series.csv"):
        gr.open_run(tmp_path)
    with pytest.raises(RunReadError, match="is a file"):
        gr.open_run(tmp_path / "notes.txt")


def test_beads_falling_freely_cross_a_plane_when_galileo_says(tmp_path):
    """Five beads, 1 cm apart sideways (no contact), dropped from rest at z₀ = 0.10 … 0.14 m
    fall through the plane z = 0.05 m at t = √(2 (z₀ - 0.05) / g) and into an outlet below
    z = 0.03 m, which deletes them. Read back from the frames: every bead crosses once,
    downwards, when free fall says, and the outlet deleted what crossed.

    Tolerance: crossing times are interpolated linearly between frames Δ = 5 ms apart; under
    constant acceleration the interpolated position is off by at most g Δ²/8 = 31 µm, i.e.
    31 µs at the ≥ 1 m/s of the crossing, plus up to one time step (≈ 10 µs) of the
    integrator's start: 1e-4 s."""
    g = 9.81
    z0 = np.array([0.10, 0.11, 0.12, 0.13, 0.14])
    case = small_case(
        domain={"lower": [0, 0, -0.05], "upper": [0.06, 0.02, 0.2]}, walls=[],
        gravity=[0, 0, -g],
        particles=[{"type": "explicit", "radius": 2e-3, "material": "soybean",
                    "position": [[0.01 * (i + 1), 0.01, z] for i, z in enumerate(z0)]}],
        outlets=[{"region": {"region": "box", "lower": [0, 0, -0.05],
                             "upper": [0.06, 0.02, 0.03]}, "interval": 0.001}],
        run={"until": 0.2}, outputs=[{"type": "particles_vtk", "every": 0.005}])
    sim = gr.Simulation.from_case(case)
    gr.Runner(sim, tmp_path, progress=None).run()
    run = gr.open_run(tmp_path)
    crossings = gr.analysis.plane_crossings(run, (0, 0, 0.05), (0, 0, -1))
    assert np.all(crossings.direction == 1) and sorted(crossings.ids) == [0, 1, 2, 3, 4]
    order = np.argsort(crossings.ids)
    expected = np.sqrt(2 * (z0 - 0.05) / g)
    error = np.abs(crossings.time[order] - expected)
    assert np.all(error < 1e-4)
    outlet = sim._outlets[0]
    assert outlet.count == 5 and len(run.frames[-1]) == 0
    # masses from the case's density × sphere volume equal the engine's (rounding only)
    assert math.isclose(crossings.mass.sum(), outlet.mass, rel_tol=1e-12)


def test_the_reading_example_runs_on_a_run_and_explains_a_folder_that_is_none(finished, capsys,
                                                                               tmp_path):
    import sys

    from tests.case_helpers import ROOT

    sys.path.insert(0, str(ROOT / "examples"))
    try:
        import read_run
    finally:
        sys.path.remove(str(ROOT / "examples"))
    _, out, _ = finished
    assert read_run.main([str(out)]) == 0
    printed = capsys.readouterr().out
    assert "4 particle frames" in printed and "kinetic_energy   [J]" in printed
    assert read_run.main([str(tmp_path)]) == 1
    assert "not a granum run folder" in capsys.readouterr().err


def test_the_reading_page_names_only_what_exists():
    """docs/examples/reading_a_run.md runs on a 5-minute hopper run, too long for the suite:
    here its Python cells compile and every reader and analysis name they use exists (the
    calls themselves run in examples/read_run.py, tested above)."""
    import re

    from granum.io.frame_reader import ContactFrame, FrameSeries, ParticleFrame, WallFrame
    from granum.io.run_reader import Run
    from tests.case_helpers import ROOT

    page = (ROOT / "docs" / "examples" / "reading_a_run.md").read_text()
    cells = re.findall(r"```python\n(.*?)```", page, flags=re.S)
    assert len(cells) >= 8
    for cell in cells:
        compile(cell, "reading_a_run.md", "exec")
    owners = {"run": [Run], "frame": [ParticleFrame, WallFrame], "frames": [FrameSeries],
              "contacts": [ContactFrame], "analysis": [gr.analysis], "gr": [gr],
              "visits": [gr.analysis.ResidenceResult], "track": [gr.analysis.Tracks],
              "flow": [gr.analysis.PlaneFlow], "result": [gr.analysis.SpacingResult]}
    code = [re.sub(r"#.*", "", cell) for cell in cells]  # comments name files (contacts.pvd)
    spans = [span for span in re.findall(r"`([^`\n]+)`", page)
             if not re.search(r"\.(pvd|json|yaml|csv|h5|py|md)\b", span)]
    for owner, name in re.findall(r"\b(\w+)\.(\w+)", "\n".join(code + spans)):
        if owner in owners:
            assert any(hasattr(o, name) or name in getattr(o, "__dataclass_fields__", {})
                       for o in owners[owner]), f"{owner}.{name}"


def test_a_resume_with_another_case_keeps_the_runs_case_copy(tmp_path):
    """The copy of the case is written once the checkpoint is known to be this case's: a
    refused resume leaves the earlier run's case.yaml as it was."""
    from granum.io.checkpoint import CheckpointError

    case = small_case(run={"steps": 20}, outputs=[{"type": "checkpoint", "every_steps": 10}])
    gr.Runner(gr.Simulation.from_case(case), tmp_path, progress=None).run()
    before = (tmp_path / "case.yaml").read_bytes()
    other = gr.Simulation.from_case(small_case(run={"steps": 40}, seed=12,
                                               outputs=case["outputs"]))
    with pytest.raises(CheckpointError, match="another case"):
        gr.Runner(other, tmp_path, progress=None).run(resume=True)
    assert (tmp_path / "case.yaml").read_bytes() == before
    assert case_hash(gr.open_run(tmp_path).case) == case_hash(case)


def test_a_contact_frame_without_contacts_has_none(tmp_path):
    """The contact writer marks a moment without contacts with one vertex cell (meshio cannot
    read a grid without cells): the reader counts no contact."""
    case = small_case(walls=[], run={"steps": 1},
                      particles=[{"type": "explicit", "radius": 2e-3, "material": "soybean",
                                  "position": [[0.01, 0.01, 0.03], [0.03, 0.03, 0.03]]}],
                      outputs=[{"type": "contacts_vtk", "every_steps": 1}])
    gr.Runner(gr.Simulation.from_case(case), tmp_path, progress=None).run()
    frame = gr.open_run(tmp_path).contacts[0]
    assert frame.count == 0 and frame.pairs.shape == (0, 2)
    assert frame["normal_force"].shape == (0,)


def test_names_walls_and_wall_contacts_from_the_frames_field_data(tmp_path):
    """Writers name walls and materials as field data ``wall:<label>`` / ``material:<name>``
    holding the index (meshio writes no strings); wall contacts have ``second`` = -1. Frames
    written so (with meshio, as the writers do) read back by label."""
    import meshio

    from granum.io.pvd import TimeSeries, frame_name, write_mesh

    (tmp_path / "walls").mkdir()
    (tmp_path / "contacts").mkdir()
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1.0]])
    walls = meshio.Mesh(square, [("triangle", np.array([[0, 1, 2], [0, 2, 3], [0, 1, 5]]))],
                        cell_data={"wall": [np.array([0, 0, 1])],
                                   "force": [np.array([[0, 0, -1.0]] * 2 + [[0, 2.0, 0]])]},
                        field_data={"wall:floor": np.array([0]), "wall:gate": np.array([1])})
    contacts = meshio.Mesh(np.zeros((3, 3)), [("line", np.array([[0, 1], [0, 2]]))],
                           cell_data={"first": [np.array([7, 7])], "second": [np.array([8, -1])],
                                      "wall": [np.array([-1, 1])],
                                      "normal_force": [np.array([0.5, 2.0])]},
                           field_data={"material:soybean": np.array([0]),
                                       "material:steel": np.array([1])})
    for prefix, mesh in (("walls", walls), ("contacts", contacts)):
        path = tmp_path / frame_name(prefix, 0)
        write_mesh(path, mesh)
        # meshio 5.3 writes no <FieldData> (it reads one): add it as the writers do
        arrays = "".join(f'<DataArray type="Int64" Name="{name}" NumberOfTuples="1" '
                         f'format="ascii">{int(value[0])}</DataArray>\n'
                         for name, value in mesh.field_data.items())
        text = path.read_text()
        if "<FieldData>" not in text:
            path.write_text(text.replace("<UnstructuredGrid>",
                                         f"<UnstructuredGrid>\n<FieldData>\n{arrays}"
                                         "</FieldData>", 1))
        series = TimeSeries(tmp_path / f"{prefix}.pvd")
        series.add(0.0, 0, frame_name(prefix, 0))
    run = gr.open_run(tmp_path)
    frame = run.wall_frames[0]
    assert frame.labels == {0: "floor", 1: "gate"}
    points, triangles = frame.surface("gate")
    assert len(points) == 3 and triangles.tolist() == [[0, 1, 2]]
    assert np.allclose(points, square[[0, 1, 5]])
    with pytest.raises(KeyError, match="no wall labelled 'hopper'.*floor"):
        frame.surface("hopper")
    contact = run.contacts[0]
    assert contact.on_wall.tolist() == [False, True]
    assert contact["wall"][contact.on_wall].tolist() == [1]
    assert contact.names("material") == {0: "soybean", 1: "steel"}
