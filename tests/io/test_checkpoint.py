"""Checkpoints: a resumed run repeats an uninterrupted one bit for bit; bad checkpoints are
refused with a plain message."""

import h5py
import meshio
import numpy as np
import pytest

import granum as gr
from granum.io import checkpoint
from granum.io.checkpoint import CheckpointError
from tests.case_helpers import granum, small_case, write_case


def _datasets(path):
    out = {}
    with h5py.File(path, "r") as handle:
        handle.visititems(lambda name, item: out.__setitem__(name, item[()])
                          if isinstance(item, h5py.Dataset) else None)
        attrs = {k: handle.attrs[k] for k in ("time", "step", "fills", "next_id", "dt",
                                              "leapfrog_started", "threads")}
    return out, attrs


def _assert_same_checkpoint(a, b):
    data_a, attrs_a = _datasets(a)
    data_b, attrs_b = _datasets(b)
    assert attrs_a == attrs_b
    assert data_a.keys() == data_b.keys()
    for name in data_a:
        assert data_a[name].dtype == data_b[name].dtype, name
        assert np.array_equal(data_a[name], data_b[name]), name  # exact, to the last bit


def test_resumed_run_in_a_new_process_repeats_the_uninterrupted_run(tmp_path):
    outputs = [{"type": "particles_vtk", "every_steps": 100},
               {"type": "walls_vtk", "every_steps": 300},
               {"type": "series_csv", "every_steps": 50},
               {"type": "checkpoint", "every_steps": 150}]
    full = write_case(tmp_path / "full.yaml", small_case(run={"steps": 600}, threads=2,
                                                         outputs=outputs))
    half = write_case(tmp_path / "half.yaml", small_case(run={"steps": 300}, threads=2,
                                                         outputs=outputs))
    whole, split = tmp_path / "whole", tmp_path / "split"
    assert granum("run", full, "--out", whole, "--progress", "none").returncode == 0
    first = granum("run", half, "--out", split, "--progress", "none")
    assert first.returncode == 0, first.stderr
    with h5py.File(split / "checkpoint.h5", "r") as handle:
        assert handle.attrs["step"] == 300 and handle.attrs["threads"] == 2
    second = granum("run", full, "--out", split, "--resume", "--progress", "none")
    assert second.returncode == 0, second.stderr
    _assert_same_checkpoint(whole / "checkpoint.h5", split / "checkpoint.h5")
    assert (whole / "series.csv").read_bytes() == (split / "series.csv").read_bytes()
    for name in ("particles.pvd", "walls.pvd"):
        assert (whole / name).read_bytes() == (split / name).read_bytes()
    last = sorted((whole / "particles").glob("*.vtu"))[-1]
    a, b = meshio.read(last), meshio.read(split / "particles" / last.name)
    assert np.array_equal(a.points, b.points)
    for name in a.point_data:
        assert np.array_equal(a.point_data[name], b.point_data[name]), name


def test_resumed_simulation_object_matches_and_restores_engine_state(tmp_path):
    case = small_case(run={"steps": 900})
    a = gr.Simulation.from_case(case)
    gr.Runner(a, tmp_path / "a", progress=None).run()
    b = gr.Simulation.from_case(case)
    gr.Runner(b, tmp_path / "b", steps=450, progress=None).run()
    c = gr.Simulation.from_case(case)
    gr.Runner(c, tmp_path / "b", progress=None).run(resume=True)
    assert (c.step, c.time) == (a.step, a.time)
    for name, values in a.particles.arrays().items():
        assert np.array_equal(values, c.particles.arrays()[name]), name
    for x, y in zip(a._nlist, c._nlist, strict=True):
        assert np.array_equal(x, y)
    assert a.statistics["rebuilds"] == c.statistics["rebuilds"]
    assert a._fills == c._fills and a._leapfrog_started == c._leapfrog_started
    for wa, wc in zip(a.walls, c.walls, strict=True):
        assert np.array_equal(wa.force, wc.force)


@pytest.mark.parametrize("threads", [1, 2])
def test_restore_does_not_resort_or_rebuild(tmp_path, threads):
    sim = gr.Simulation.from_case(small_case(threads=threads))
    sim.run(steps=300)
    path = checkpoint.save(sim, tmp_path / "c.h5", "hash")
    again = gr.Simulation.from_case(small_case(threads=threads))
    checkpoint.restore(again, path, "hash")
    # the particles the pair loop must not finish early belong to the restored list and chunks
    for x, y in zip(again._late, sim._late, strict=True):
        assert np.array_equal(x, y)
    assert np.array_equal(again.particles.ids, sim.particles.ids)  # the sorted slot order
    assert np.array_equal(again._position_at_build, sim._position_at_build)
    assert np.array_equal(again._nlist[2], sim._nlist[2])  # contact history
    assert again.contact_count == sim.contact_count


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    folder = tmp_path_factory.mktemp("checkpoint")
    sim = gr.Simulation.from_case(small_case())
    sim.run(steps=20)
    from granum.case import case_hash

    digest = case_hash(small_case())
    return checkpoint.save(sim, folder / "checkpoint.h5", digest, "case"), digest


def test_corrupt_checkpoint_is_refused_plainly(tmp_path, written):
    path = tmp_path / "checkpoint.h5"
    path.write_bytes(b"this is not an HDF5 file\x00" * 40)
    with pytest.raises(CheckpointError, match="corrupt or truncated"):
        checkpoint.load(path)
    truncated = tmp_path / "truncated.h5"
    truncated.write_bytes(written[0].read_bytes()[: written[0].stat().st_size // 2])
    with pytest.raises(CheckpointError, match="corrupt or truncated|incomplete or damaged"):
        checkpoint.load(truncated)


def test_checkpoint_from_another_version_is_refused(tmp_path, written):
    path = tmp_path / "old.h5"
    path.write_bytes(written[0].read_bytes())
    with h5py.File(path, "a") as handle:
        handle.attrs["granum_version"] = "0.0.1"
    with pytest.raises(CheckpointError, match=r"written by granum 0\.0\.1.*this is granum"):
        checkpoint.load(path)


def test_checkpoint_from_another_case_is_refused(written):
    from granum.case import case_hash

    other = case_hash(small_case(seed=12))
    with pytest.raises(CheckpointError, match="belongs to another case"):
        checkpoint.load(written[0], other)
    assert checkpoint.load(written[0], written[1])["step"] == 20


def test_not_a_granum_checkpoint_and_missing_one(tmp_path):
    path = tmp_path / "other.h5"
    with h5py.File(path, "w") as handle:
        handle["x"] = np.zeros(3)
    with pytest.raises(CheckpointError, match="not a granum checkpoint"):
        checkpoint.load(path)
    with pytest.raises(CheckpointError, match="run without --resume"):
        checkpoint.load(tmp_path / "none.h5")


def test_cli_resume_errors_are_plain(tmp_path):
    case = write_case(tmp_path / "case.yaml", small_case(run={"steps": 10}))
    out = tmp_path / "out"
    missing = granum("run", case, "--out", out, "--resume")
    assert missing.returncode == 1 and "no checkpoint" in missing.stderr
    out.mkdir(exist_ok=True)
    (out / "checkpoint.h5").write_bytes(b"garbage" * 100)
    corrupt = granum("run", case, "--out", out, "--resume")
    assert corrupt.returncode == 1 and "corrupt or truncated" in corrupt.stderr
    assert granum("run", case, "--out", out).returncode == 0
    other = write_case(tmp_path / "other.yaml", small_case(run={"steps": 10}, seed=99))
    refused = granum("run", other, "--out", out, "--resume")
    assert refused.returncode == 1 and "belongs to another case" in refused.stderr
