"""Bonds in a run's outputs: the bonds_vtk frames, the series and summary figures,
bond_breaks.csv, and a bonded run resumed from a checkpoint repeating an uninterrupted one to
the last bit (bond state and breakage records included)."""

import copy

import meshio
import numpy as np
import pytest

import granum as gr
from granum.io import bond_output, checkpoint, run_folder
from granum.io.csv_series import series_figures
from granum.io.vtk_bonds import BondVTK

#: a bonded column of 4 × 4 × 6 touching spheres (r = 1 mm, simple cubic): the bottom layer
#: held, the top layer a plate driven down and sideways at 0.3 m/s, so bonds break in tension
#: and in shear within a few hundred steps (measured: the first near step 50, ~130 of the 224
#: by step 800, both modes). No gravity; mass damping so the column does not ring.
COLUMN = {
    "domain": {"lower": [0, 0, 0], "upper": [0.012, 0.012, 0.02]},
    "gravity": [0, 0, 0], "seed": 3, "threads": 1,
    "materials": [{"name": "clay", "density": 2000, "youngs_modulus": 5e7,
                   "poisson_ratio": 0.3}],
    "default_interaction": {"restitution": 0.5, "friction": 0.5},
    "particles": [{"type": "lattice", "lower": [0.002, 0.002, 0.0],
                   "upper": [0.010, 0.010, 0.0121], "spacing": 0.002, "radius": 1e-3,
                   "material": "clay"}],
    "fixed": [{"region": {"type": "box", "lower": [0, 0, 0], "upper": [0.012, 0.012, 0.0015]}},
              {"region": {"type": "box", "lower": [0, 0, 0.0105],
                          "upper": [0.012, 0.012, 0.012]}, "velocity": [0.3, 0, -0.3]}],
    "bonds": [{"law": {"type": "parallel", "normal_stiffness": 2e11, "shear_stiffness": 8e10,
                       "tensile_strength": 1e6, "shear_strength": 1e6,
                       "strength_distribution": "weibull", "strength_spread": 4.0},
               "seed": 5}],
    "bond_damping": {"mass_damping": 50.0},
    "run": {"steps": 800},
    "outputs": [{"type": "bonds_vtk", "every_steps": 100},
                {"type": "series_csv", "every_steps": 50},
                {"type": "checkpoint", "every_steps": 175}],
}


def bonded_column(**changes) -> dict:
    case = copy.deepcopy(COLUMN)
    case.update(copy.deepcopy(changes))
    return case


def _bond_fields(sim) -> dict:
    return {name: np.array(value) for name, value in sim.bonds.checkpoint_fields().items()}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The column run to step 800 at once, and to step 400 then resumed to 800 (a
    checkpoint at 400 in between, restored into a new Simulation)."""
    folder = tmp_path_factory.mktemp("bonds")
    whole = gr.Simulation.from_case(bonded_column())
    summary = gr.Runner(whole, folder / "whole", progress=None).run()
    first = gr.Simulation.from_case(bonded_column())
    gr.Runner(first, folder / "split", steps=400, progress=None).run()
    at_checkpoint = len(first.bonds.records["time"])
    resumed = gr.Simulation.from_case(bonded_column())
    gr.Runner(resumed, folder / "split", progress=None).run(resume=True)
    return {"whole": whole, "resumed": resumed, "summary": summary, "folder": folder,
            "at_checkpoint": at_checkpoint}


def test_resumed_bonded_run_repeats_the_uninterrupted_one_to_the_last_bit(runs):
    whole, resumed = runs["whole"], runs["resumed"]
    broken = len(whole.bonds.records["time"])
    # the comparison means something only if bonds broke on both sides of the checkpoint
    assert 0 < runs["at_checkpoint"] < broken
    assert set(whole.bonds.records["mode"].tolist()) == {1, 2}
    assert (whole.step, whole.time) == (resumed.step, resumed.time)
    for name, values in whole.particles.arrays().items():
        assert np.array_equal(values, resumed.particles.arrays()[name]), name
    a, b = _bond_fields(whole), _bond_fields(resumed)
    assert a.keys() == b.keys()
    for name in a:  # state, stresses, broken flags, laws, records: exact
        assert a[name].dtype == b[name].dtype and np.array_equal(a[name], b[name]), name
    for name in ("series.csv", "bond_breaks.csv", "bonds.pvd"):
        assert (runs["folder"] / "whole" / name).read_bytes() == \
            (runs["folder"] / "split" / name).read_bytes(), name
    last = sorted((runs["folder"] / "whole" / "bonds").glob("*.vtu"))[-1]
    x, y = meshio.read(last), meshio.read(runs["folder"] / "split" / "bonds" / last.name)
    for name in x.cell_data:
        assert np.array_equal(x.cell_data[name][0], y.cell_data[name][0]), name


def test_checkpoint_keeps_every_bond_field(tmp_path):
    """save → load gives back each ``bonds.*`` field with its dtype and shape (records,
    the mass damping and the empty arrays of a run before any breakage included)."""
    sim = gr.Simulation.from_case(bonded_column())
    sim.run(steps=3)
    path = checkpoint.save(sim, tmp_path / "checkpoint.h5", "hash")
    engine = checkpoint.load(path, "hash")["engine"]
    for name, value in _bond_fields(sim).items():
        assert engine[name].dtype == value.dtype and engine[name].shape == value.shape, name
        assert np.array_equal(engine[name], value), name


def test_bond_frames_hold_the_bond_set(runs):
    sim, folder = runs["whole"], runs["folder"] / "whole"
    run = gr.open_run(folder)
    frame = run.bonds[-1]
    assert frame.step == sim.step and frame.count == len(sim.bonds)
    bonds, ids = sim.bonds, sim.particles.ids
    assert np.array_equal(frame.pairs, ids[bonds.pair])
    assert np.array_equal(frame["normal_force"], bonds.state[:, 0])
    assert np.array_equal(frame["shear_force"], bonds.state[:, 1:4])
    assert np.array_equal(frame["twisting_moment"], bonds.state[:, 4])
    assert np.array_equal(frame["bending_moment"], bonds.state[:, 5:8])
    assert np.array_equal(frame["tensile_stress"], bonds.stress[:, 0])
    assert np.array_equal(frame["shear_stress"], bonds.stress[:, 1])
    assert np.array_equal(frame["mode"], bonds.broken)
    assert np.array_equal(frame.intact, bonds.broken == 0)
    assert 0 < frame.intact.sum() < frame.count
    assert np.array_equal(frame["law"], np.zeros(len(bonds)))
    assert np.array_equal(frame["radius"], bonds.radius)
    mesh = meshio.read(folder / "bonds" / f"bonds_{sim.step:010d}.vtu")
    # the lines join the two spheres' centres
    lines = mesh.cells_dict["line"]
    position = sim.particles.position
    assert np.array_equal(mesh.points[lines], position[bonds.pair])
    assert {k: int(v[0]) for k, v in mesh.field_data.items()} == {
        "mode:intact": 0, "mode:tensile": 1, "mode:shear": 2, "law:0_parallel": 0}
    assert len(run.bonds) == 9  # steps 0, 100, ..., 800


def test_a_frame_without_bonds_is_a_marker(tmp_path):
    """No bonds (none made): one vertex cell, no line; the reader counts 0 bonds."""
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (1, 1, 1)), threads=1)
    mesh = BondVTK(every_steps=1).mesh(sim)
    assert [block.type for block in mesh.cells] == ["vertex"]
    assert mesh.cell_data["first"][0].tolist() == [-1] and mesh.cell_data["intact"][0][0] == 0
    writer = BondVTK(every_steps=1)
    writer.start(sim, tmp_path)
    writer.write(sim)
    frame = gr.open_run(tmp_path).bonds[0]
    assert frame.count == 0 and frame["normal_force"].shape == (0,)


def test_series_and_summary_count_the_breakages(runs):
    sim, folder, summary = runs["whole"], runs["folder"] / "whole", runs["summary"]
    run = gr.open_run(folder)
    series = run.series
    assert run.units["broken_bonds"] == "" and run.units["bond_energy"] == "J"
    last = series.iloc[-1]
    assert last["broken_bonds"] == len(sim.bonds.records["time"])
    assert last["bond_energy"] == sim.bond_energy
    assert series["broken_bonds"].is_monotonic_increasing and series["broken_bonds"][0] == 0
    records = sim.bonds.records
    assert summary["bonds"] == {
        "total": 224, "intact": int(np.count_nonzero(sim.bonds.broken == 0)),
        "broken": {"tensile": int(np.sum(records["mode"] == 1)),
                   "shear": int(np.sum(records["mode"] == 2))}}
    assert summary["final"]["broken_bonds"] == len(records["time"])
    assert "bond_breaks.csv" in summary["files"]


def test_no_bond_columns_without_bonds():
    """A case without bonds keeps the columns it always had (no compile: figures only)."""
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (1, 1, 1)), threads=1)
    figures = series_figures(sim)
    assert "broken_bonds" not in figures and "bond_energy" not in figures
    assert bond_output.summary_entries(sim) == {}


def test_bond_breaks_file_lists_every_breakage(runs):
    sim, folder = runs["whole"], runs["folder"] / "whole"
    breaks = gr.open_run(folder).bond_breaks
    records = sim.bonds.records
    assert list(breaks.columns) == ["time", "x", "y", "z", "mode", "first", "second"]
    assert np.array_equal(breaks["time"].to_numpy(), records["time"])  # repr: to the bit
    assert np.array_equal(breaks[["x", "y", "z"]].to_numpy(), records["point"])
    assert breaks["mode"].tolist() == [{1: "tensile", 2: "shear"}[m] for m in records["mode"]]
    assert np.array_equal(breaks[["first", "second"]].to_numpy(), records["ids"])
    assert breaks["time"].is_monotonic_increasing


def test_bond_breaks_file_belongs_to_the_run_folder(tmp_path):
    """A folder holding only an earlier run's bond_breaks.csv is an earlier run's (a new run
    refuses it without --overwrite, which deletes it)."""
    (tmp_path / bond_output.FILE_NAME).write_text("time,x,y,z,mode,first,second\n")
    assert run_folder.earlier_run_files(tmp_path) == [tmp_path / bond_output.FILE_NAME]
