"""Wall labels name the walls in series.csv, summary.json and the VTK frames; a box's planes
are <label>_<face>; labels that clash or are not identifier-like are refused."""

import csv
import json

import pytest

import granum as gr
from granum.case import CaseError
from tests.case_helpers import small_case

STEEL = gr.Material("steel", 7850, 2e11, 0.3)


def labelled_case(**changes):
    case = small_case(**changes)
    case["walls"][0]["label"] = "bin"
    case["walls"][1]["label"] = "liner"
    case["run"] = {"steps": 100}
    case["outputs"] = [{"type": "series_csv", "every_steps": 50}]
    return case


def test_series_and_summary_use_the_labels(tmp_path):
    """Fails on the engine before this change: the columns were wall0_plane ... wall5_cylinder
    whatever the case called the walls."""
    sim = gr.Simulation.from_case(labelled_case())
    summary = gr.Runner(sim, tmp_path, progress=None).run()
    faces = ["bin_xmin", "bin_xmax", "bin_ymin", "bin_ymax", "bin_floor"]  # open top
    with open(tmp_path / "series.csv", newline="") as file:
        header = next(csv.reader(file))
    for name in [*faces, "liner"]:
        for axis in "xyz":
            assert f"{name}_force_{axis}" in header
            assert f"{name}_torque_{axis}" in header
    assert not [column for column in header if column.startswith("wall")]
    assert [w["label"] for w in summary["final"]["walls"]] == [*faces, "liner"]
    assert json.loads((tmp_path / "summary.json").read_text())["final"]["walls"][4][
        "label"] == "bin_floor"


def test_unlabelled_walls_keep_their_index_names():
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (1, 1, 1)))
    walls = sim.add_walls([gr.PlaneWall((0, 0, 0), (0, 0, 1), STEEL),
                           gr.PlaneWall((0, 0, 1), (0, 0, -1), STEEL, label="lid")])
    assert [w.output_name(i) for i, w in enumerate(walls)] == ["wall0_plane", "lid"]


def test_a_label_clash_names_the_entry():
    case = labelled_case()
    case["walls"][1]["label"] = "bin_floor"  # the box's floor is already bin_floor
    with pytest.raises(CaseError, match=r"walls\[1\]\.label"):
        gr.Simulation.from_case(case)
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (1, 1, 1)))
    sim.add_wall(gr.PlaneWall((0, 0, 0), (0, 0, 1), STEEL, label="floor"))
    with pytest.raises(gr.ConfigurationError, match=r"walls\[1\]\.label.*walls\[0\]"):
        sim.add_wall(gr.CylinderWall((0, 0, 0), (0, 0, 1), 0.5, 1.0, STEEL, label="floor"))


@pytest.mark.parametrize("label", ["2nd_wall", "hopper gate", "gate-1", ""])
def test_a_label_that_cannot_name_a_column_is_refused(label):
    with pytest.raises(gr.ConfigurationError, match="plane.label.*letters, digits"):
        gr.PlaneWall((0, 0, 0), (0, 0, 1), STEEL, label=label)
    with pytest.raises(gr.ConfigurationError, match="box.label"):
        gr.box_walls((0, 0, 0), (1, 1, 1), STEEL, label=label)


def test_labels_survive_the_case_round_trip():
    sim = gr.Simulation.from_case(labelled_case())
    again = gr.Simulation.from_case(sim.to_case())
    assert [w.label for w in again.walls] == [w.label for w in sim.walls]
    assert again.to_case()["walls"][0]["label"] == "bin"
