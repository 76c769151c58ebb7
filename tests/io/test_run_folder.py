"""What counts as a run's own files in its output folder: the copy of the case the Runner
writes (case.yaml) is one of them, the user's own case file never is."""

import pytest

import granum as gr
from granum.io.run_folder import OccupiedFolderError, earlier_run_files
from tests.case_helpers import small_case, write_case

# a few steps, a checkpoint only: the run's files are checkpoint.h5, summary.json, case.yaml
CASE = small_case(run={"steps": 20}, outputs=[{"type": "checkpoint", "every_steps": 10}])


def test_the_case_copy_is_counted_refused_and_overwritten(tmp_path):
    gr.Runner(gr.Simulation.from_case(CASE), tmp_path, progress=None).run()
    assert (tmp_path / "case.yaml").is_file()
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(OccupiedFolderError, match=r"case\.yaml") as caught:
        gr.Runner(gr.Simulation.from_case(CASE), tmp_path, progress=None).run()
    assert sorted(p.name for p in caught.value.files) == ["case.yaml", "checkpoint.h5",
                                                          "summary.json"]
    # --overwrite deletes the copy with the rest (the new run writes its own), nothing else
    (tmp_path / "case.yaml").write_text("stale: an earlier run's case\n")
    gr.Runner(gr.Simulation.from_case(small_case(run={"steps": 10})), tmp_path,
              progress=None, overwrite=True).run()
    assert "stale" not in (tmp_path / "case.yaml").read_text()
    assert (tmp_path / "notes.txt").read_text() == "mine"
    assert gr.open_run(tmp_path).case["run"]["steps"] == 10  # the new run's own copy
    # a folder holding only a copy of a case: a run that stopped before its first output
    stopped = tmp_path / "stopped"
    stopped.mkdir()
    (stopped / "case.yaml").write_text((tmp_path / "case.yaml").read_text())
    assert [p.name for p in earlier_run_files(stopped)] == ["case.yaml"]


def test_the_users_own_case_file_in_the_folder_is_never_counted_nor_removed(tmp_path):
    own = write_case(tmp_path / "case.yaml", CASE)
    text = own.read_text()
    assert earlier_run_files(tmp_path, case=own) == []
    gr.Runner(gr.Simulation.from_case(CASE), tmp_path, progress=None, case_path=str(own)).run()
    with pytest.raises(OccupiedFolderError) as caught:
        gr.Runner(gr.Simulation.from_case(CASE), tmp_path, progress=None,
                  case_path=str(own)).run()
    assert "case.yaml" not in [p.name for p in caught.value.files]
    gr.Runner(gr.Simulation.from_case(CASE), tmp_path, progress=None, case_path=str(own),
              overwrite=True).run()
    assert own.read_text() == text
