"""Atomic writing and the failures of an output folder: not writable, disk full."""

import contextlib
import errno
import os
import subprocess
import uuid

import pytest

import granum as gr
from granum.io import OutputError, atomic
from tests.case_helpers import granum, small_case, write_case


def test_atomic_write_replaces_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "a.txt"
    atomic.write_text(path, "one")
    atomic.write_text(path, "two")
    assert path.read_text() == "two"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]


def test_disk_full_keeps_the_previous_file_and_says_so(tmp_path, monkeypatch):
    path = tmp_path / "series.csv"
    atomic.write_text(path, "previous")

    def full(_path):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(atomic, "fsync_path", full)
    with pytest.raises(OutputError, match="disk is full.*previous version of the file is kept"):
        atomic.write_text(path, "new and longer")
    assert path.read_text() == "previous"
    assert [p.name for p in tmp_path.iterdir()] == ["series.csv"]


def test_output_folder_that_cannot_be_a_folder(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("I am a file")
    with pytest.raises(OutputError, match="not a folder|a file, not a folder"):
        atomic.prepare_folder(blocker / "out")
    sim = gr.Simulation.from_case(small_case(run={"steps": 5}))
    with pytest.raises(OutputError, match="choose another output folder"):
        gr.Runner(sim, blocker / "out", progress=None).run()


def test_output_folder_not_writable(tmp_path, monkeypatch):
    real_open = open

    def refuse(path, *args, **kwargs):
        if ".granum-probe" in str(path):
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(path))
        return real_open(path, *args, **kwargs)

    monkeypatch.setattr("builtins.open", refuse)
    with pytest.raises(OutputError, match="not writable, choose another with --out"):
        atomic.prepare_folder(tmp_path / "out")


def test_cli_output_folder_errors(tmp_path):
    case = write_case(tmp_path / "case.yaml", small_case(run={"steps": 5}))
    (tmp_path / "file").write_text("x")
    result = granum("run", case, "--out", tmp_path / "file" / "out")
    assert result.returncode == 1
    assert "granum: error:" in result.stderr and "--out" in result.stderr
    if os.geteuid() != 0:  # root ignores permission bits
        readonly = tmp_path / "readonly"
        readonly.mkdir(mode=0o500)
        result = granum("run", case, "--out", readonly)
        assert result.returncode == 1 and "not writable" in result.stderr


@contextlib.contextmanager
def small_tmpfs(folder, size="96k"):
    folder.mkdir()
    try:
        name = f"granum-{uuid.uuid4().hex[:6]}"
        done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", name, str(folder)],
                              capture_output=True, timeout=20)
    except (OSError, subprocess.TimeoutExpired):
        pytest.skip("cannot mount a tmpfs here")
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.decode().strip()}")
    try:
        yield folder
    finally:
        subprocess.run(["umount", str(folder)], capture_output=True, timeout=20)


def test_a_really_full_disk(tmp_path):
    """A 96 kB tmpfs fills up during the run: the run stops with a plain message and every
    final-named file left there is complete."""
    with small_tmpfs(tmp_path / "full") as out:
        sim = gr.Simulation.from_case(small_case(run={"steps": 1200}))
        with pytest.raises(OutputError, match="disk is full") as caught:
            gr.Runner(sim, out, progress=None).run()
        assert caught.value.errno == errno.ENOSPC
        from tests.io.test_kill import assert_final_files_readable

        assert_final_files_readable(out)
    # HDF5 is never handed the full disk (the checkpoint is built in memory), so the library
    # still works in this process: before, a later checkpoint here crashed inside libhdf5
    from granum.io import checkpoint

    checkpoint.save(sim, tmp_path / "after.h5")
    assert checkpoint.load(tmp_path / "after.h5")["step"] == sim.step
