"""A run killed with SIGKILL at any moment leaves every final-named file readable, and
``--resume`` then finishes identical to the uninterrupted run (machines included)."""

import csv
import json
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ElementTree

import meshio
import numpy as np
import pytest

from granum.io import checkpoint
from granum.io.atomic import TEMPORARY_MARK
from tests.case_helpers import ROOT, granum, small_case, write_case


def assert_final_files_readable(folder):
    """Every file without the temporary mark opens and parses completely."""
    checked = 0
    for path in sorted(folder.rglob("*")):
        if not path.is_file() or TEMPORARY_MARK in path.name:
            continue
        if path.suffix == ".vtu":
            piece = next(ElementTree.parse(path).getroot().iter("Piece"))  # complete XML
            if piece.get("NumberOfCells") != "0":
                mesh = meshio.read(path)
                assert len(mesh.points) == int(piece.get("NumberOfPoints"))
            else:  # meshio cannot read a grid without cells: only a frame without particles
                assert path.parent.name == "particles" and piece.get("NumberOfPoints") == "0"
        elif path.suffix == ".pvd":
            root = ElementTree.parse(path).getroot()
            for entry in root.iter("DataSet"):
                assert (path.parent / entry.get("file")).exists(), entry.get("file")
        elif path.suffix == ".csv":
            with open(path, newline="") as handle:
                rows = list(csv.reader(handle))
            assert rows and all(len(row) == len(rows[0]) for row in rows)
            for row in rows[1:]:
                [float(v) for v in row]
        elif path.suffix == ".h5":
            checkpoint.load(path)
        elif path.suffix == ".json":
            json.loads(path.read_text())
        checked += 1
    return checked


@pytest.mark.parametrize("frames_before_kill", [3, 9])
def test_sigkill_mid_run_leaves_readable_files_and_can_resume(tmp_path, frames_before_kill):
    case = small_case(run={"steps": 40000}, outputs=[
        {"type": "particles_vtk", "every_steps": 20},
        {"type": "contacts_vtk", "every_steps": 40},
        {"type": "series_csv", "every_steps": 10},
        {"type": "checkpoint", "every_steps": 30},
    ])
    path = write_case(tmp_path / "case.yaml", case)
    out = tmp_path / "out"
    process = subprocess.Popen([sys.executable, "-m", "granum.cli", "run", str(path), "--out",
                                str(out), "--progress", "none"], cwd=ROOT,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if len(list((out / "particles").glob("*.vtu"))) >= frames_before_kill and (
                    out / "checkpoint.h5").exists():
                break
            assert process.poll() is None, "the run ended before it could be killed"
            time.sleep(0.01)
        process.send_signal(signal.SIGKILL)
        process.wait(timeout=30)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == -signal.SIGKILL
    assert assert_final_files_readable(out) >= 5
    write_case(path, {**case, "run": {"steps": checkpoint.load(out / "checkpoint.h5")["step"]
                                      + 60}})
    resumed = granum("run", path, "--out", out, "--resume", "--progress", "none")
    assert resumed.returncode == 0, resumed.stderr
    assert assert_final_files_readable(out) >= 6


def machine_fault_case(steps: int) -> dict:
    """The hopper of tests/test_case_machines.py spinning and vibrating (a composed motion),
    fed by a factory (about 430 beads by step 4000), an outlet below its orifice; every
    writer on."""
    from tests.test_case_machines import machine_case

    case = machine_case()
    case["walls"][0]["motion"] = [
        {"type": "rotation", "axis": [0, 0, 1], "rpm": 30},
        {"type": "vibration", "direction": [0, 0, 1], "amplitude": 2e-4, "frequency": 20}]
    case["factories"][0]["rate"] = 12000
    case["run"] = {"steps": steps}
    case["outputs"] = [{"type": "particles_vtk", "every_steps": 200},
                       {"type": "contacts_vtk", "every_steps": 400},
                       {"type": "walls_vtk", "every_steps": 400},
                       {"type": "series_csv", "every_steps": 100},
                       {"type": "checkpoint", "every_steps": 300}]
    return case


def _kill_at_random(path, out, rng):
    """Start ``granum run`` (resuming if ``out`` has a checkpoint) and SIGKILL it at a seeded
    random point: after a random number (1-3) of new particle frames, plus a random pause of up
    to 0.1 s (one frame takes about that long here)."""
    resume = ["--resume"] if (out / "checkpoint.h5").exists() else []
    before = len(list((out / "particles").glob("*.vtu"))) if resume else 0
    # a resumed run first deletes the frames after its checkpoint (at most two): it reaches
    # ``before + frames`` at most frames + 2 frames (200 steps each) later
    frames, pause = int(rng.integers(1, 4)), float(rng.uniform(0.0, 0.1))
    process = subprocess.Popen([sys.executable, "-m", "granum.cli", "run", str(path), "--out",
                                str(out), "--progress", "none", *resume], cwd=ROOT,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            written = len(list((out / "particles").glob("*.vtu"))) if (out / "particles"
                                                                          ).exists() else 0
            if written >= before + frames and (out / "checkpoint.h5").exists():
                break
            assert process.poll() is None, "the run ended before it could be killed"
            time.sleep(0.005)
        time.sleep(pause)
        process.send_signal(signal.SIGKILL)
        process.wait(timeout=30)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == -signal.SIGKILL, "the run ended before it could be killed"


def _same_run(whole, resumed, extra_step=None):
    """The resumed run's outputs are the uninterrupted run's, to the byte (summary.json aside:
    it holds wall-clock figures), and its checkpoint the same state to the last bit. A first
    leg that ended at ``extra_step`` wrote one more frame of each series and one more row
    there (a run writes every output when it ends): those entries are set aside."""
    from tests.io.test_checkpoint import _assert_same_checkpoint

    def files(folder):
        return {str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file()}

    extra = f"_{extra_step:010d}.vtu" if extra_step is not None else None
    added = files(resumed) - files(whole)
    assert files(whole) <= files(resumed) and all(name.endswith(extra) for name in added)

    def lines(path):
        kept = []
        for line in path.read_text().splitlines():
            if extra and (extra in line or line.split(",")[1:2] == [str(extra_step)]):
                continue  # the .pvd entry and the series.csv row of the extra step
            kept.append(line)
        return kept

    for name in sorted(files(whole) - {"summary.json", "checkpoint.h5"}):
        if name.endswith((".pvd", ".csv")):
            assert lines(whole / name) == lines(resumed / name), name
        else:
            assert (whole / name).read_bytes() == (resumed / name).read_bytes(), name
    _assert_same_checkpoint(whole / "checkpoint.h5", resumed / "checkpoint.h5")
    a = json.loads((whole / "summary.json").read_text())["final"]
    b = json.loads((resumed / "summary.json").read_text())["final"]
    assert a == b


def _kill_and_resume(tmp_path, seed, kills, steps, first_leg=None):
    """The uninterrupted run vs. (a first, shorter run of ``first_leg`` steps extended with
    --resume, then) ``kills`` SIGKILLs at seeded random points, each resumed."""
    rng = np.random.default_rng(seed)
    path = write_case(tmp_path / "machine.yaml", machine_fault_case(steps))
    whole, out = tmp_path / "whole", tmp_path / "killed"
    done = granum("run", path, "--out", whole, "--progress", "none")
    assert done.returncode == 0, done.stderr
    if first_leg:  # ends off every output's schedule: the resumed chunks start elsewhere
        short = write_case(tmp_path / "short.yaml", machine_fault_case(first_leg))
        done = granum("run", short, "--out", out, "--progress", "none")
        assert done.returncode == 0, done.stderr
    for _ in range(kills):
        _kill_at_random(path, out, rng)
        assert assert_final_files_readable(out) >= 6
        stopped = checkpoint.load(out / "checkpoint.h5")
        assert 0 < stopped["step"] < steps and stopped["machines"]["factories"]["0"]["inserted"]
    resumed = granum("run", path, "--out", out, "--resume", "--progress", "none")
    assert resumed.returncode == 0, resumed.stderr
    assert assert_final_files_readable(out) >= 10
    _same_run(whole, out, first_leg)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["final"]["step"] == steps
    machines = checkpoint.load(out / "checkpoint.h5")["machines"]
    assert machines["outlets"]["0"]["count"] > 0 and machines["factories"]["0"]["inserted"] > 300


def test_sigkill_of_a_machine_case_resumes_identical_to_the_uninterrupted_run(tmp_path):
    """A moving mesh, a factory and an outlet, run for 1001 steps, extended to 3000 and killed
    on the way at a seeded random point."""
    _kill_and_resume(tmp_path, seed=17, kills=1, steps=3000, first_leg=1001)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_sigkill_of_a_machine_case_again_and_again(tmp_path, seed):
    """Killed three times, resumed each time: still the uninterrupted run."""
    _kill_and_resume(tmp_path, seed=seed, kills=3, steps=4500, first_leg=300 * seed + 1)
