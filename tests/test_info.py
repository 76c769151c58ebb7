"""``granum info`` on a factory-fed case (issue #16, item 4): it used to say "particles: 0",
print an empty pair table and no time step. Now it estimates from the factories."""

import math
import re

import numpy as np
import pytest

import granum as gr
from granum.cli import main
from granum.insertion import BoxRegion, Factory
from granum.run_estimate import CountEstimate, mean_particle_mass
from granum.timestep import rayleigh_time_step
from tests.case_helpers import ROOT, glass_bead_box, small_case

HOPPER = str(ROOT / "examples" / "hopper_discharge.yaml")


@pytest.fixture(scope="module")
def hopper_info():
    import contextlib
    import io

    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        assert main(["info", HOPPER]) == 0
    return buffer.getvalue()


def test_info_gives_the_rayleigh_step_of_the_smallest_bead_a_factory_makes(hopper_info):
    # the factory draws radii uniform in 1.9–2.1 mm: the smallest is 1.9 mm (the lower bound);
    # glass: density 2500, E 10 MPa, ν 0.3 -> G = E / 2(1 + ν)
    expected = rayleigh_time_step(1.9e-3, 2500.0, 1e7 / 2.6, 0.3)
    found = re.search(r"time step: Rayleigh ([0-9.e+-]+) s of the smallest radius 0\.0019 m",
                      hopper_info)
    assert found, hopper_info
    assert float(found[1]) == pytest.approx(expected, rel=1e-3)  # printed to 4 digits
    dt = float(re.search(r"dt ([0-9.e+-]+) s", hopper_info)[1])
    assert dt == pytest.approx(0.2 * expected, rel=1e-3)
    steps = int(re.search(r"run: (\d+) steps", hopper_info)[1])
    assert steps == round(1.2 / (0.2 * expected))
    assert "steps per contact" in hopper_info


def test_info_lists_the_pairs_the_factory_brings(hopper_info):
    assert re.search(r"glass–glass +E\* ", hopper_info)
    assert re.search(r"glass–steel +E\* ", hopper_info)


def test_info_counts_particles_over_time_bounded_by_the_total(hopper_info):
    rows = dict(re.findall(r"t = ([0-9.]+) +s +(\d+)", hopper_info))
    # rate 5000 /s every 5 ms from t = 0, total 2000: 1500 at 0.3 s, all 2000 from 0.4 s on
    assert rows["0"] == "0"
    assert rows["0.3"] == "1500"
    assert rows["0.4"] == "2000"  # the factory's end is one of the times shown
    assert rows["1.2"] == "2000"
    assert "particles: 0 at the start, and 1 factory" in hopper_info
    memory = re.search(r"memory: about .* for (\d+) particles", hopper_info)
    assert memory and memory[1] == "2000"
    size = re.search(r"particles_vtk +(\d+) files +([0-9.]+) (kB|MB)", hopper_info)
    # 62 frames, every 0.02 s of 1.2 s plus the first and last; most hold 2000 particles of
    # about 60 bytes each (position, velocity, spin, force: 12 doubles; id, material, radius)
    assert size and int(size[1]) == 62
    megabytes = float(size[2]) * (1e-3 if size[3] == "kB" else 1.0)
    assert 62 * 2000 * 40e-6 < megabytes < 62 * 2000 * 200e-6


def test_mean_particle_mass_of_a_uniform_size_distribution():
    # E[r³] of r uniform in [a, b] is (b⁴ − a⁴) / 4(b − a); the estimate samples 20000 radii,
    # whose mean r³ has a relative error of about 0.2 % / √2 here: 1 % is ample
    a, b = 0.8e-3, 1.0e-3
    factory = Factory(BoxRegion((0, 0, 0), (0.01, 0.01, 0.01)), "glass", gr.Uniform(a, b),
                      rate=1.0)
    exact = 2500.0 * 4.0 / 3.0 * math.pi * (b ** 4 - a ** 4) / (4.0 * (b - a))
    assert mean_particle_mass(factory, 2500.0) == pytest.approx(exact, rel=0.01)


def test_count_estimate_of_a_mass_rate_factory_matches_a_run():
    sim, glass = glass_bead_box(seed=2)
    factory = sim.add_factory(Factory(BoxRegion((0.005, 0.005, 0.04), (0.035, 0.035, 0.075)),
                                      glass, gr.Uniform(0.8e-3, 1e-3), mass_rate=0.01,
                                      interval=0.005, velocity=(0, 0, -0.5)))
    estimate = CountEstimate(sim)
    sim.run(until=0.04)
    # about 62 beads by then: the drawn masses scatter the count by about 0.19/√62 ≈ 2.5 %
    # (relative spread of r³ over the count) and each batch is short by at most one bead:
    # 10 % holds with room
    assert factory.inserted == pytest.approx(estimate.at(0.04), rel=0.10)
    assert estimate.at(0.0) == 0 and np.isclose(estimate.at(0.02) * 2, estimate.at(0.04),
                                                rtol=0.05)


def test_particle_frame_size_estimate_matches_a_frame_written_from_a_run(tmp_path):
    from granum.cli import _particle_frame_bytes

    sim = gr.Simulation.from_case(small_case(run={"steps": 50}))
    sim.run(steps=50)  # moving, spinning, loaded beans: a frame as a run writes it
    writer = gr.io.ParticleVTK(every_steps=1)
    writer.start(sim, tmp_path / "real")
    writer.write(sim)
    real = sum(p.stat().st_size for p in (tmp_path / "real").rglob("*.vtu"))
    empty, per = _particle_frame_bytes(sim, tmp_path)
    # frames are zlib-compressed; the estimate fills every field with random values, which do
    # not compress, so it is an upper bound: this bed nearly at rest packs into about 60 bytes
    # a bean against the estimate's 130, the flowing hopper of examples/hopper_discharge.yaml
    # into about 117 (12.4 MB written against 14.3 MB estimated, outlets not counted)
    estimate = empty + per * len(sim.particles)
    assert real <= estimate <= 2.5 * real
