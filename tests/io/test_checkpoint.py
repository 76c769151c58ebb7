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
from tests.mesh_kernel import needs_mesh_kernel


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
    assert granum("run", case, "--out", out, "--overwrite").returncode == 0
    other = write_case(tmp_path / "other.yaml", small_case(run={"steps": 10}, seed=99))
    refused = granum("run", other, "--out", out, "--resume")
    assert refused.returncode == 1 and "belongs to another case" in refused.stderr


# -- machines: every wall kind, motion, factory and outlet resumes to the last bit ---------------
PLATE = {"type": "plate", "origin": [-0.02, -0.02, 0.01], "u": [0.04, 0, 0], "v": [0, 0.04, 0],
         "divisions": [4, 4]}


def _bed(walls, half_width=0.01, bottom=0.0098, velocity=(0.0, 0.0, -2.0)) -> dict:
    """Some fifty glass beads thrown down (2 m/s) onto ``walls``: they touch them within a
    few dozen steps, so the walls' poses and velocities enter the forces."""
    case = {
        "domain": {"lower": [-0.03, -0.03, 0.0], "upper": [0.03, 0.03, 0.06]},
        "seed": 3, "threads": 1, "dt": 1e-5, "sort_every": 2,
        # the jittered lattice presses a few beads up to 5 % of a radius into the side walls at
        # start: contacts from the first step are what this restart test wants to carry over
        "overlap_tolerance": 0.05,
        "materials": [
            {"name": "glass", "density": 2500, "youngs_modulus": 1e7, "poisson_ratio": 0.3},
            {"name": "steel", "density": 7850, "youngs_modulus": 2e11, "poisson_ratio": 0.3}],
        "walls": walls,
        "particles": [{"type": "lattice", "lower": [-0.01, -half_width, bottom],
                       "upper": [0.01, half_width, 0.03], "spacing": 0.0045, "jitter": 0.2,
                       "radius": 2e-3, "material": "glass", "velocity": list(velocity)}],
    }
    return case


def _machine(walls):
    """The hopper case of tests/test_case_machines.py with other walls: a factory feeds it,
    an outlet below the orifice deletes the beads that fall through."""
    from tests.test_case_machines import machine_case

    case = machine_case()
    case["walls"] = walls
    # and four beads resting on the hopper's floor, which drags them round
    case["particles"].append({"type": "explicit", "material": "glass", "radius": 1.5e-3,
                              "position": [[0.012, 0, 0.0214995], [-0.012, 0, 0.0214995],
                                           [0, 0.012, 0.0214995], [0, -0.012, 0.0214995]]})
    return case


HOPPER = {"type": "flat_bottom_hopper", "diameter": 0.04, "height": 0.05,
          "orifice_diameter": 0.016, "center": [0, 0, 0.02], "segments": 24}
MACHINES = {
    "plane-translation+cylinder-rotation": _bed([
        {"type": "plane", "point": [0, 0, 0.01], "normal": [0, 0, 1], "material": "steel",
         "motion": {"type": "translation", "velocity": [0.01, 0.0, 0.002]}},
        {"type": "cylinder", "base": [0, 0, 0], "axis": [0, 0, 1], "radius": 0.0129,
         "length": 0.06, "material": "steel",
         "motion": {"type": "rotation", "axis": [0, 0, 1], "rpm": 60,
                    "point": [0.0005, 0, 0]}}], velocity=(0.6, 0.6, -2.0)),
    "static-mesh+plane-vibration": _bed([
        {"type": "mesh", "mesh": PLATE, "material": "steel"},
        {"type": "plane", "point": [0, 0.0077, 0], "normal": [0, -1, 0], "material": "steel",
         "motion": {"type": "vibration", "direction": [0, 1, 0], "amplitude": 1e-4,
                    "frequency": 40}}], velocity=(0.6, 0.6, -2.0)),
    "mesh-vibration": _bed([{"type": "mesh", "mesh": PLATE, "material": "steel",
                             "motion": {"type": "vibration", "direction": [0, 0.3, 1],
                                        "amplitude": 1e-4, "frequency": 50, "phase": 0.3}}]),
    "mesh-rotation (drum)": _bed([{"type": "mesh", "material": "steel", "mesh": {
        "type": "drum", "center": [0, 0, 0.0345], "axis": [1, 0, 0], "radius": 0.0245,
        "length": 0.04, "segments": 32, "divisions": 3},
        "motion": {"type": "rotation", "axis": [1, 0, 0], "rpm": 40,
                   "point": [0, 0, 0.0345]}}], half_width=0.005, bottom=0.0115),
    "mesh-vibration, 2 threads": {**_bed([
        {"type": "mesh", "mesh": PLATE, "material": "steel",
         "motion": {"type": "vibration", "direction": [0, 0, 1], "amplitude": 1e-4,
                    "frequency": 50}}]), "threads": 2},  # per-thread buffers and chunks
    "mesh-table": _bed([{"type": "mesh", "mesh": PLATE, "material": "steel", "motion": {
        "type": "table", "times": [0, 0.002, 0.005],
        "positions": [[0, 0, 0], [0, 0, 4e-5], [4e-5, 0, 0]],
        "rotations": [[0, 0, 0], [0, 0.004, 0], [0.004, 0.004, 0]], "point": [0, 0, 0.01]}}]),
    "factory+outlet+rotating-hopper": _machine([
        {"type": "mesh", "mesh": HOPPER, "material": "steel",
         "motion": {"type": "rotation", "axis": [0, 0, 1], "rpm": 30}},
        {"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "steel"}]),
}


def _pieces(seed, total):
    """Irregular run lengths summing to ``total`` (seeded): a resumed run is cut into other
    chunks than an uninterrupted one (the runner's chunk follows the particle count)."""
    rng = np.random.default_rng(seed)
    out = []
    while sum(out) < total:
        out.append(min(int(rng.integers(1, 45)), total - sum(out)))
    return out


def _assert_same_machines(a, b):
    assert np.array_equal(a.particles.ids, b.particles.ids)
    for name, values in a.particles.arrays().items():
        assert np.array_equal(values, b.particles.arrays()[name]), name
    assert (a.step, a.time) == (b.step, b.time)  # time too: to the last bit
    for x, y in zip(a._nlist, b._nlist, strict=True):
        assert np.array_equal(x, y)
    for fa, fb in zip(a._factories, b._factories, strict=True):
        assert (fa.inserted, fa.inserted_mass) == (fb.inserted, fb.inserted_mass)
    for oa, ob in zip(a._outlets, b._outlets, strict=True):
        assert (oa.mass, oa.count) == (ob.mass, ob.count)
        for key in ("time", "mass", "count"):
            assert np.array_equal(oa.history[key], ob.history[key]), key
    for wa, wb in zip(a.walls, b.walls, strict=True):
        assert np.array_equal(wa.force, wb.force) and np.array_equal(wa.torque, wb.torque)
        for key, values in wa.history.to_dict().items():
            assert np.array_equal(values, wb.history.to_dict()[key]), key


@needs_mesh_kernel
@pytest.mark.parametrize("name", [
    # two threads on the shared 2-core machine: 51 s (barriers), so not in the default run
    pytest.param(name, marks=pytest.mark.slow) if "threads" in name else name
    for name in MACHINES])
def test_resumed_machine_repeats_the_uninterrupted_run_to_the_last_bit(tmp_path, name):
    """N steps at once vs N1 steps, checkpoint, restore into a fresh Simulation and N - N1
    more in irregular pieces: the same particles, times, wall loads, outlet and factory
    counts, bit for bit (same thread count)."""
    case, total, first = MACHINES[name], 420, 157
    whole = gr.Simulation.from_case(case)
    whole.run(steps=total)
    part = gr.Simulation.from_case(case)
    for steps in _pieces(1, first):
        part.run(steps=steps)
    path = checkpoint.save(part, tmp_path / "checkpoint.h5", "hash")
    resumed = gr.Simulation.from_case(case)
    checkpoint.restore(resumed, path, "hash")
    loaded = set()  # the comparison means something only if moving walls carry load
    resumed.add_callback(lambda s: loaded.update(
        i for i, w in enumerate(s.walls) if w.motion is not None and np.any(w.force != 0)), 5)
    for steps in _pieces(2, total - first):
        resumed.run(steps=steps)
    assert loaded == {i for i, w in enumerate(resumed.walls) if w.motion is not None}
    _assert_same_machines(whole, resumed)
    if resumed._outlets:
        assert resumed._outlets[0].count > 0 and resumed._factories[0].inserted > 0


# -- integrity: checksums, non-finite state, format 2 ------------------------------------------
def _copy(written, tmp_path, name="checkpoint.h5"):
    path = tmp_path / name
    path.write_bytes(written[0].read_bytes())
    return path


def test_a_flipped_bit_in_a_dataset_is_refused_naming_it(tmp_path, written):
    path = _copy(written, tmp_path)
    with h5py.File(path, "r") as handle:
        offset = handle["particles/position"].id.get_offset()  # contiguous: raw bytes there
    data = bytearray(path.read_bytes())
    data[offset + 8 * 7 + 3] ^= 0x10  # one bit of one coordinate: still a finite number
    path.write_bytes(bytes(data))
    with pytest.raises(CheckpointError, match=r"corrupt.*dataset /particles/position does "
                                              r"not match its checksum"):
        checkpoint.load(path)
    case = write_case(tmp_path / "case.yaml", small_case(run={"steps": 40}))
    resumed = granum("run", case, "--out", tmp_path, "--resume")
    assert resumed.returncode == 1 and "/particles/position" in resumed.stderr


def test_a_changed_attribute_is_refused(tmp_path, written):
    path = _copy(written, tmp_path)
    with h5py.File(path, "r+") as handle:
        handle.attrs["step"] = 21
    with pytest.raises(CheckpointError, match="attributes .* do not match their checksum"):
        checkpoint.load(path)


def test_a_non_finite_state_is_neither_written_nor_resumed(tmp_path, written):
    sim = gr.Simulation.from_case(small_case())
    sim.run(steps=20)
    path = checkpoint.save(sim, tmp_path / "checkpoint.h5", "hash")
    kept = path.read_bytes()
    sim.walls[1].history.append(sim.time, [np.nan, 0, 0], [0, 0, 0], 0.0, [0, 0, 0])
    with pytest.raises(CheckpointError, match=r"machines/walls/history/1/force holds "
                                              r"nan at index \[0, 0\]"):
        checkpoint.save(sim, path, "hash")
    assert path.read_bytes() == kept  # the previous checkpoint is intact
    # a NaN that got in with a valid checksum (written by hand) is refused when resuming
    with h5py.File(path, "r+") as handle:
        velocity = handle["particles/velocity"][()]
        velocity[5, 1] = np.inf
        handle["particles/velocity"][...] = velocity
        handle["particles/velocity"].attrs["sha256"] = checkpoint.digest(velocity)
    with pytest.raises(CheckpointError, match=r"non-finite state: dataset "
                                              r"/particles/velocity is .*inf.* at index \[5, 1\]"):
        checkpoint.load(path)


def test_a_format_2_checkpoint_is_read_with_a_warning(tmp_path, written):
    path = _copy(written, tmp_path)
    with h5py.File(path, "r+") as handle:
        handle.attrs["format_version"] = 2
        del handle.attrs["attributes_sha256"]
        handle.visititems(lambda name, item: item.attrs.__delitem__("sha256")
                          if isinstance(item, h5py.Dataset) else None)
    with pytest.warns(checkpoint.CheckpointWarning, match="without checksums"):
        snapshot = checkpoint.load(path, written[1])
    assert snapshot["step"] == 20
