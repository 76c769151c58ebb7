"""Frame-series measurements on clumps: the bodies series (bodies.pvd) read back as frames, so
that plane crossings and mass flow count clumps, not their member spheres."""

import numpy as np
import pytest

import granum as gr
from granum.analysis import plane_crossings
from granum.bodies import ClumpTemplate
from granum.io import BodyVTK, ParticleVTK

ROD = ClumpTemplate([[-1e-3, 0, 0], [0, 0, 0], [1e-3, 0, 0]], [1e-3] * 3)


def test_three_falling_rods_cross_a_plane_three_times_with_their_masses(tmp_path):
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.03, 0.03, 0.06)), gravity=(0, 0, -9.81),
                        dt=1e-5)
    bead = sim.add_material(gr.Material("bead", 1200.0, 1e7, 0.3))
    sim.set_default_interaction(restitution=0.5, friction=0.5)
    # three rods side by side, far apart (no contacts), dropped from rest at z = 50 mm
    centres = [[0.008, 0.015, 0.05], [0.015, 0.015, 0.05], [0.022, 0.015, 0.05]]
    sim.add_clumps(ROD, centres, bead)
    sim.add_output(BodyVTK(every_steps=200))
    sim.add_output(ParticleVTK(every_steps=200))
    # free fall from rest: z = 50 mm - g t²/2 reaches the plane z = 40 mm at t = 45.2 ms
    sim.run(until=0.06, out=tmp_path / "run")
    run = gr.open_run(tmp_path / "run")
    bodies = plane_crossings(run.body_frames, point=(0, 0, 0.04), normal=(0, 0, 1))
    spheres = plane_crossings(run.frames, point=(0, 0, 0.04), normal=(0, 0, 1))
    assert len(bodies.ids) == 3 and len(spheres.ids) == 9  # clumps once, members thrice
    assert np.all(bodies.direction == -1)
    np.testing.assert_allclose(bodies.mass, sim.bodies.mass[:3], rtol=1e-12)
    # crossing times interpolated linearly between frames 2 ms apart: the error of a chord of
    # the parabola is at most g (Δt)²/8 / v = 9.81 × 4e-6 / 8 / 0.44 ≈ 1.1e-5 s in time
    assert bodies.time == pytest.approx(np.full(3, np.sqrt(2 * 0.01 / 9.81)), abs=2e-5)
    frame = run.body_frames[-1]
    assert len(frame) == 3 and frame.quaternion.shape == (3, 4)
    np.testing.assert_allclose(np.linalg.norm(frame.quaternion, axis=1), 1.0, rtol=1e-12)
