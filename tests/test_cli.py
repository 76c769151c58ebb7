"""The granum command: check, info, run (progress, summary), Ctrl-C and resume."""

import json
import os
import select
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from tests.case_helpers import ROOT, granum, small_case, write_case


def test_check_valid_and_invalid(tmp_path):
    good = write_case(tmp_path / "good.yaml", small_case())
    result = granum("check", good)
    assert result.returncode == 0 and "valid" in result.stdout
    bad = small_case()
    bad["walls"][1]["raduis"] = bad["walls"][1].pop("radius")
    result = granum("check", write_case(tmp_path / "bad.yaml", bad))
    assert result.returncode == 2
    assert "walls[1].raduis" in result.stderr and "did you mean 'radius'" in result.stderr
    assert "walls[1].radius: required key is missing" in result.stderr


def test_info_reports_pairs_time_step_memory_and_output(tmp_path):
    result = granum("info", ROOT / "examples" / "soybean_box.yaml")
    assert result.returncode == 0, result.stderr
    text = result.stdout
    for words in ("particles: 2000", "soybean–soybean", "E* 1.387e+07 Pa", "e 0.6", "μ 0.45",
                  "Rayleigh 0.0001048 s", "dt 2.097e-05 s", "memory: about",
                  "output: about", "particles_vtk", "31 files"):
        assert words in text, words


def test_run_writes_outputs_and_summary_and_says_where(tmp_path):
    case = write_case(tmp_path / "case.yaml", small_case(run={"steps": 300}))
    out = tmp_path / "out"
    result = granum("run", case, "--out", out, "--threads", "1", "--progress", "log")
    assert result.returncode == 0, result.stderr
    assert f"{out}/particles.pvd" in result.stdout and "paraview" in result.stdout
    assert "particle-steps/s" in result.stderr  # the log line (not a terminal)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["threads"] == 1 and summary["final"]["step"] == 300
    assert summary["case"] == str(case)


def test_progress_bar_on_a_terminal(tmp_path):
    """Under a pseudo-terminal the run draws a bar with time, steps, rate and ETA."""
    import pty

    case = write_case(tmp_path / "case.yaml", small_case(run={"steps": 400}))
    leader, follower = pty.openpty()
    process = subprocess.Popen([sys.executable, "-m", "granum.cli", "run", str(case), "--out",
                                str(tmp_path / "out")], cwd=ROOT, stdin=follower,
                               stdout=follower, stderr=follower)
    os.close(follower)
    output = b""
    while True:
        ready, _, _ = select.select([leader], [], [], 120)
        if not ready:
            break
        try:
            chunk = os.read(leader, 4096)
        except OSError:
            break
        if not chunk:
            break
        output += chunk
    process.wait(timeout=60)
    os.close(leader)
    text = output.decode(errors="replace")
    assert process.returncode == 0, text
    assert "\r[" in text and "%" in text and "particle-steps/s" in text and "ETA" in text
    assert "step 400/400" in text


def _read_until(stream, marker: bytes, timeout: float) -> bytes:
    seen = b""
    deadline = time.monotonic() + timeout
    while marker not in seen and time.monotonic() < deadline:
        ready, _, _ = select.select([stream], [], [], 1.0)
        if ready:
            chunk = os.read(stream.fileno(), 4096)
            if not chunk:
                break
            seen += chunk
    return seen


@pytest.mark.parametrize(("stop", "status"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)],
                         ids=["ctrl-c", "sigterm"])
def test_ctrl_c_or_sigterm_writes_a_checkpoint_and_resume_repeats_the_uninterrupted_run(
        tmp_path, stop, status):
    """SIGTERM is how batch schedulers stop a job: it is treated as Ctrl-C is."""
    case = small_case(run={"steps": 30000},
                      outputs=[{"type": "series_csv", "every_steps": 100}])
    path = write_case(tmp_path / "case.yaml", case)
    out = tmp_path / "interrupted"
    process = subprocess.Popen([sys.executable, "-m", "granum.cli", "run", str(path), "--out",
                                str(out), "--progress", "bar"], cwd=ROOT,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        seen = _read_until(process.stderr, b"particle-steps/s", 120)
        assert b"particle-steps/s" in seen, seen
        process.send_signal(stop)
        rest, _ = process.communicate(timeout=120)[1], None
    finally:
        if process.poll() is None:
            process.kill()
    message = (seen + rest).decode()
    assert process.returncode == status, message
    assert "interrupted at step" in message and "--resume" in message
    assert ("SIGTERM" in message) == (stop == signal.SIGTERM)
    assert f"granum run {path} --out {out} --resume" in message
    with h5py.File(out / "checkpoint.h5", "r") as handle:
        stopped = int(handle.attrs["step"])
    assert 0 < stopped < 30000
    assert json.loads((out / "summary.json").read_text())["interrupted"] is True
    resumed = granum("run", path, "--out", out, "--resume", "--progress", "none")
    assert resumed.returncode == 0, resumed.stderr
    whole = tmp_path / "whole"
    assert granum("run", path, "--out", whole, "--progress", "none").returncode == 0
    with h5py.File(out / "checkpoint.h5", "r") as a, h5py.File(whole / "checkpoint.h5",
                                                                "r") as b:
        assert a.attrs["time"] == b.attrs["time"]
        for name in ("particles/position", "particles/velocity", "particles/angular_velocity",
                     "engine/_nlist/2"):
            assert np.array_equal(a[name][()], b[name][()]), name
    assert (out / "series.csv").read_bytes() == (whole / "series.csv").read_bytes()


def _run_folder(out):
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file()}


def test_an_earlier_run_is_kept_unless_resumed_or_overwritten(tmp_path):
    """A run without --resume into the folder of an earlier run would replace its checkpoint
    and leave its frames beside the new ones: it is refused (status 2), nothing is touched,
    and the message says how to resume; --overwrite deletes granum's files of the earlier run
    first, and only those."""
    outputs = [{"type": "particles_vtk", "every_steps": 100},
               {"type": "series_csv", "every_steps": 100},
               {"type": "checkpoint", "every_steps": 100}]
    long = write_case(tmp_path / "a.yaml", small_case(run={"steps": 300}, outputs=outputs))
    short = write_case(tmp_path / "b.yaml", small_case(run={"steps": 100}, outputs=outputs,
                                                       seed=4))
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    (out / "particles").mkdir()
    (out / "particles" / "my_view.pvsm").write_text("mine too")
    assert granum("run", long, "--out", out, "--progress", "none").returncode == 0
    before = _run_folder(out)
    assert "particles/particles_0000000300.vtu" in before
    refused = granum("run", short, "--out", out, "--progress", "none")
    assert refused.returncode == 2, refused.stderr
    assert f"granum run {short} --out {out} --resume" in refused.stderr
    assert "--overwrite" in refused.stderr and "checkpoint.h5" in refused.stderr
    assert _run_folder(out) == before  # not a byte changed
    both = granum("run", short, "--out", out, "--resume", "--overwrite")
    assert both.returncode == 2 and "not allowed with argument" in both.stderr
    replaced = granum("run", short, "--out", out, "--overwrite", "--progress", "none")
    assert replaced.returncode == 0, replaced.stderr
    after = _run_folder(out)
    frames = sorted(name for name in after if name.endswith(".vtu"))
    assert frames == ["particles/particles_0000000000.vtu", "particles/particles_0000000100.vtu"]
    assert after["notes.txt"] == b"mine" and after["particles/my_view.pvsm"] == b"mine too"
    assert json.loads(after["summary.json"])["case"] == str(short)
    with h5py.File(out / "checkpoint.h5", "r") as handle:
        assert int(handle.attrs["step"]) == 100
    # a folder with nothing of granum's in it is not occupied
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("mine")
    assert granum("run", short, "--out", tmp_path / "mine", "--progress", "none").returncode == 0


def test_runner_refuses_an_occupied_folder_before_running(tmp_path):
    import granum as gr
    from granum.io.run_folder import OccupiedFolderError

    case = small_case(run={"steps": 20}, outputs=[{"type": "checkpoint", "every_steps": 10}])
    gr.Runner(gr.Simulation.from_case(case), tmp_path, progress=None).run()
    sim = gr.Simulation.from_case(case)
    with pytest.raises(OccupiedFolderError, match=r"--resume[\s\S]*overwrite=True") as caught:
        gr.Runner(sim, tmp_path, progress=None).run()
    assert sorted(p.name for p in caught.value.files) == ["case.yaml", "checkpoint.h5",
                                                          "summary.json"]
    assert sim.step == 0  # refused before anything ran
    summary = gr.Runner(sim, tmp_path, progress=None, overwrite=True).run()
    assert summary["final"]["step"] == 20
    from granum.errors import ConfigurationError

    with pytest.raises(ConfigurationError, match="overwrite"):
        gr.Runner(gr.Simulation.from_case(case), tmp_path, overwrite=True).run(resume=True)


def test_a_second_signal_stops_at_once_with_its_status(tmp_path, monkeypatch, capsys):
    import io

    import granum as gr
    from granum import cli
    from granum.runner import StoppedAtOnce

    stream = io.StringIO()
    runner = gr.Runner(gr.Simulation.from_case(small_case()), tmp_path, steps=1, progress=None,
                       stream=stream)
    runner._on_signal(signal.SIGTERM, None)  # the first: finish the chunk, checkpoint, resume
    assert runner._interrupted and "SIGTERM received" in stream.getvalue()
    with pytest.raises(StoppedAtOnce) as caught:
        runner._on_signal(signal.SIGTERM, None)
    assert caught.value.signal_number == signal.SIGTERM

    def stopped(args):
        raise caught.value

    monkeypatch.setattr(cli, "cmd_run", stopped)
    assert cli.main(["run", "case.yaml"]) == 143
    assert "stopped at once" in capsys.readouterr().err
