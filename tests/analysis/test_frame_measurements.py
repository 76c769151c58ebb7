"""Measurements over a run's frames (mass flow through a plane and a region, residence time,
tracks) against motions whose answers are known exactly.

The frames are written with granum's own particle VTK writer and read back with
granum.open_run. The "conveyor": line A, ids 0…29 on y = 0, x_i(t) = -0.005 - 0.01 i + t
(spacing d = 0.01 m, speed v = +1 m/s); line B, ids 100…129 on y = 0.05 m, moving the other way,
x_j(t) = 0.005 + 0.01 j - t; particle 999 at x = 0.025 m (y = 0) in frames 3 and 4 only (inserted,
then deleted); particle 700 at rest at x = 0.045 m (y = 0). Frames every Δ = 0.02 s, k = 0…7, in a
shuffled order each time (the engine reorders particles). Line A crosses x = 0 at
t_i = 0.005 + 0.01 i, line B at the same times: two particles each way per interval.
"""

import math

import numpy as np
import pytest

import granum as gr
from granum.analysis import (
    plane_crossings,
    plane_mass_flow,
    region_mass_flow,
    residence_times,
    tracks,
)
from granum.errors import ConfigurationError
from granum.io.frame_reader import RunReadError
from tests.analysis.synthetic import FrameWriter

DT = 0.02
FRAMES = 8
RADIUS = 2e-3
DENSITY = 1000.0
MASS = DENSITY * 4.0 / 3.0 * math.pi * RADIUS ** 3
A = np.arange(30)
B = np.arange(100, 130)


def conveyor_state(k):
    t = DT * k
    ids = [*A, *B, 700]
    x = [*(-0.005 - 0.01 * A + t), *(0.005 + 0.01 * (B - 100) - t), 0.045]
    y = [0.0] * len(A) + [0.05] * len(B) + [0.0]
    vx = [1.0] * len(A) + [-1.0] * len(B) + [0.0]
    if k in (3, 4):
        ids.append(999)
        x.append(0.025)
        y.append(0.0)
        vx.append(0.0)
    position = np.stack([x, y, np.zeros(len(x))], axis=1)
    velocity = np.stack([vx, np.zeros(len(x)), np.zeros(len(x))], axis=1)
    return t, np.array(ids), position, velocity


@pytest.fixture(scope="module")
def conveyor(tmp_path_factory):
    folder = tmp_path_factory.mktemp("conveyor")
    writer = FrameWriter(folder)
    rng = np.random.default_rng(5)
    for k in range(FRAMES):
        t, ids, position, velocity = conveyor_state(k)
        writer.write(100 * k, t, ids, position, velocity, RADIUS, rng)
    return gr.open_run(folder)


def test_mass_flow_through_a_plane_counts_each_way_by_id(conveyor):
    flow = plane_mass_flow(conveyor, point=(0, 0, 0), normal=(1, 0, 0), density=DENSITY)
    assert flow.forward_count.tolist() == [2] * (FRAMES - 1)
    assert flow.backward_count.tolist() == [2] * (FRAMES - 1)
    # each way: m v / d = 2 m per 0.02 s; tolerance: float rounding of r³ and of the sums only
    assert np.allclose(flow.forward_mass / DT, MASS * 1.0 / 0.01, rtol=1e-12)
    assert np.allclose(flow.rate, 0.0, atol=1e-15)
    # the crossing times of line A, interpolated between frames, are exact for constant speed
    crossings = plane_crossings(conveyor, (0, 0, 0), (1, 0, 0), density=DENSITY)
    forward = crossings.direction > 0
    assert np.array_equal(np.sort(crossings.ids[forward]), np.arange(14))
    order = np.argsort(crossings.ids[forward])
    assert np.allclose(crossings.time[forward][order], 0.005 + 0.01 * np.arange(14),
                       rtol=0, atol=1e-12)
    # only the crossings inside a region (line A's band): the net rate is A's m v / d
    band = gr.BoxRegion((-1, -0.025, -1), (1, 0.025, 1))
    one_way = plane_mass_flow(conveyor.frames, (0, 0, 0), (1, 0, 0), region=band,
                              density=DENSITY)
    assert np.allclose(one_way.rate, MASS / 0.01, rtol=1e-12)
    assert math.isclose(one_way.total_mass, 14 * MASS, rel_tol=1e-12)
    assert one_way.backward_count.sum() == 0


def test_frames_without_a_case_need_a_density(conveyor):
    with pytest.raises(RunReadError, match="density="):
        plane_mass_flow(conveyor, (0, 0, 0), (1, 0, 0))
    with pytest.raises(ConfigurationError, match="normal"):
        plane_mass_flow(conveyor, (0, 0, 0), (0, 0, 0), density=DENSITY)


def test_mass_into_and_out_of_a_region(conveyor):
    """Box 0 ≤ x ≤ 0.05 around y = 0 (line A, particle 700 always, 999 in frames 3-4).
    Line A particles inside at frame k: -0.005 - 0.01 i + 0.02 k in (0, 0.05) → i from
    2k - 5 to 2k - 1, i ≥ 0: 0, 2, 4, 5, 5, ... ; plus 700 and 999: 1, 3, 5, 7, 7, 6, 6, 6.
    Entering (x = 0 at 0.005 + 0.01 i): 2 per interval, plus 999 inserted in interval 2;
    leaving (x = 0.05 at 0.055 + 0.01 i): i = 0 in interval 2, then 2 per interval, plus 999
    deleted in interval 4."""
    region = gr.BoxRegion((0, -0.01, -0.01), (0.05, 0.01, 0.01))
    flow = region_mass_flow(conveyor, region, density=DENSITY)
    assert np.allclose(flow.mass / MASS, [1, 3, 5, 7, 7, 6, 6, 6], rtol=1e-12)
    assert np.allclose(flow.entered_mass / MASS, [2, 2, 3, 2, 2, 2, 2], rtol=1e-12)
    assert np.allclose(flow.left_mass / MASS, [0, 0, 1, 2, 3, 2, 2], rtol=1e-12)
    assert np.allclose(flow.net_rate, flow.inflow_rate - flow.outflow_rate, rtol=0,
                       atol=1e-15)


def test_residence_time_in_a_region(conveyor):
    """Line A takes 0.05 m / 1 m/s = 0.05 s to pass the box. Seen at frames every 0.02 s:
    entry at the first frame inside, exit at the first frame outside. Even i enter at
    0.005 + 0.02 j (seen 0.02 (j + 1)) and leave at 0.055 + 0.02 j (seen 0.06 + 0.02 j): 0.04 s;
    odd i enter at 0.015 + 0.02 j (seen 0.02 (j + 1)), leave at 0.065 + 0.02 j (seen
    0.08 + 0.02 j): 0.06 s — within Δ = 0.02 s of the true 0.05 s, either way. Exits seen by
    the last frame (0.14 s): i ≤ 8. 999: inside at frames 3, 4 → 0.06 to 0.10 s. 700: inside
    from before the first frame to after the last (both ends unknown)."""
    region = gr.BoxRegion((0, -0.01, -0.01), (0.05, 0.01, 0.01))
    result = residence_times(conveyor, region)
    table = result.table().set_index("id")
    complete = table[np.isfinite(table["exit"]) & ~table["entered_before"]]
    expected = {i: (0.04 if i % 2 == 0 else 0.06) for i in range(9)} | {999: 0.04}
    assert sorted(complete.index) == sorted(expected)
    for i, duration in expected.items():
        assert math.isclose(complete.loc[i, "duration"], duration, abs_tol=1e-12), i
        if i < 9:
            assert abs(complete.loc[i, "duration"] - 0.05) <= DT / 2 + 1e-12
    assert math.isclose(table.loc[999, "entry"], 0.06, abs_tol=1e-12)
    assert bool(table.loc[700, "entered_before"]) and math.isnan(table.loc[700, "exit"])
    assert result.complete == 10
    assert math.isclose(result.mean, (5 * 0.04 + 4 * 0.06 + 0.04) / 10, abs_tol=1e-12)
    # particles 9 … 13 entered and are still inside or just leaving at the end: no exit yet
    assert set(table.index[np.isnan(table["exit"])]) == {700, 9, 10, 11, 12, 13}


def test_tracks_follow_ids_through_reordered_frames(conveyor):
    track = tracks(conveyor, [3, 999, 120])
    t = DT * np.arange(FRAMES)
    assert np.allclose(track.time, t, rtol=0, atol=0)
    assert np.allclose(track.position[0, :, 0], -0.005 - 0.03 + t, rtol=0, atol=1e-15)
    assert np.allclose(track.position[2, :, 0], 0.005 + 0.2 - t, rtol=0, atol=1e-15)
    assert np.all(track.velocity[0, :, 0] == 1.0) and np.all(track.velocity[2, :, 0] == -1.0)
    assert track.present[1].tolist() == [k in (3, 4) for k in range(FRAMES)]
    assert np.all(np.isnan(track.position[1, [0, 1, 2, 5, 6, 7]]))
    assert np.allclose(track.path_length()[0], 0.02 * (FRAMES - 1), rtol=1e-12)
    radius = tracks(conveyor.frames, [3], fields=("radius",))
    assert np.all(radius.fields["radius"] == RADIUS)
    with pytest.raises(ConfigurationError, match=r"tracks\.ids"):
        tracks(conveyor, [3, 12345])


def test_a_first_frame_without_particles(tmp_path):
    """A factory-fed run starts empty: two beads inserted at frame 1 (t = 0.01 s, z = 0.015 m)
    fall at 1 m/s through z = 0, frames 0.01 s apart: both cross at t = 0.025 s, between frames
    2 and 3, and are first seen below it at frame 3 (t = 0.03 s)."""
    writer = FrameWriter(tmp_path)
    writer.write(0, 0.0, np.zeros(0, dtype=np.int64), np.zeros((0, 3)), np.zeros((0, 3)))
    for k in range(1, 5):
        z = 0.015 - 0.01 * (k - 1)
        writer.write(k, 0.01 * k, [7, 8], [[0, 0, z], [0.01, 0, z]], [[0, 0, -1.0]] * 2,
                     RADIUS)
    run = gr.open_run(tmp_path)
    flow = plane_mass_flow(run, (0, 0, 0), (0, 0, -1), density=DENSITY)
    assert flow.forward_count.tolist() == [0, 0, 2, 0]
    assert np.allclose(plane_crossings(run, (0, 0, 0), (0, 0, -1), density=DENSITY).time,
                       0.025, rtol=0, atol=1e-12)
    below = residence_times(run, gr.BoxRegion((-1, -1, -1), (1, 1, 0)))
    assert np.allclose(below.entry, 0.03) and np.all(np.isnan(below.exit))
    region = region_mass_flow(run, gr.BoxRegion((-1, -1, 0), (1, 1, 1)), density=DENSITY)
    assert np.allclose(region.entered_mass / MASS, [2, 0, 0, 0], rtol=1e-12)
    assert tracks(run, [7]).present[0].tolist() == [False, True, True, True, True]
