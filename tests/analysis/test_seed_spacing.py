"""Seed-spacing uniformity (ISO 7256-1; Kachman & Smith 1995) against indices worked by hand."""

import math

import numpy as np
import pytest

import granum as gr
from granum.analysis import seed_spacing, spacing_uniformity, spacings_along
from granum.errors import ConfigurationError
from tests.analysis.synthetic import FrameWriter

# set spacing X_ref = 0.2 m; one double (0.05 ≤ 0.1) and one skip (0.35 > 0.3)
SPACINGS = [0.16, 0.20, 0.24, 0.20, 0.05, 0.35, 0.20]
REFERENCE = 0.2
# by hand: N = 7; multiples D = 1/7, misses M = 1/7, quality of feed A = 5/7.
# singles 0.16, 0.20, 0.24, 0.20, 0.20: mean 0.2, deviations -0.04, 0, 0.04, 0, 0,
# s₃ = √(0.0032 / 4) = 0.02 √2, precision C = s₃ / X_ref = 0.1 √2, singles CV the same (mean 0.2).
# all seven: mean 1.4 / 7 = 0.2, deviations -0.04, 0, 0.04, 0, -0.15, 0.15, 0,
# s = √(0.0482 / 6), CV = s / 0.2.
EXPECTED = {"multiples": 1 / 7, "misses": 1 / 7, "quality_of_feed": 5 / 7,
            "precision": 0.1 * math.sqrt(2), "singles_cv": 0.1 * math.sqrt(2),
            "mean": 0.2, "cv": math.sqrt(0.0482 / 6) / 0.2}


def assert_indices(result, tolerance):
    for name, value in EXPECTED.items():
        assert math.isclose(getattr(result, name), value, rel_tol=tolerance), name
    assert result.count == len(SPACINGS) and result.reference == REFERENCE


def test_indices_of_a_spacing_sequence_worked_by_hand():
    # tolerance: float rounding only
    assert_indices(spacing_uniformity(SPACINGS, REFERENCE), 1e-12)
    # a spacing exactly at 0.5·X_ref is a multiple, exactly at 1.5·X_ref a single (≤, >)
    edge = spacing_uniformity([0.1, 0.2, 0.3, 0.2], 0.2)
    assert edge.multiples == 0.25 and edge.misses == 0.0
    # without a set spacing, the median stands for it
    assert spacing_uniformity(SPACINGS).reference == 0.2


def test_spacings_along_the_travel_direction():
    x = np.concatenate([[0.0], np.cumsum(SPACINGS)])
    rng = np.random.default_rng(2)
    seeds = np.stack([x, rng.normal(0, 0.01, x.size), np.zeros(x.size)], axis=1)
    assert np.allclose(spacings_along(rng.permutation(seeds), (2, 0, 0)), SPACINGS,
                       rtol=0, atol=1e-15)


@pytest.fixture(scope="module")
def planter(tmp_path_factory):
    """Seeds falling at 1 m/s through the plane z = 0 at times T_i whose intervals are
    SPACINGS / u, u = 2 m/s the ground speed, each dropped at x = u T_i (a planter moving at
    u): frames every 0.01 s; seed i at z = T_i - t, so it crosses at T_i exactly."""
    folder = tmp_path_factory.mktemp("planter")
    u = 2.0
    crossing = 0.055 + np.concatenate([[0.0], np.cumsum(SPACINGS) / u])
    ids = np.arange(len(crossing)) + 10
    writer = FrameWriter(folder)
    rng = np.random.default_rng(4)
    for k in range(int(crossing[-1] / 0.01) + 3):
        t = 0.01 * k
        position = np.stack([u * crossing, np.zeros_like(crossing), crossing - t], axis=1)
        velocity = np.tile([0.0, 0.0, -1.0], (len(ids), 1))
        writer.write(k, t, ids, position, velocity, 4e-3, rng)
    return gr.open_run(folder), u


def test_seed_spacing_from_crossing_times_and_from_crossing_points(planter):
    run, u = planter
    # tolerance: crossing times interpolated between frames, exact for the constant fall
    # speed up to float rounding (1e-15 s on spacings of 0.1 s)
    by_time = seed_spacing(run, (0, 0, 0), (0, 0, -1), REFERENCE, ground_speed=u)
    assert np.allclose(by_time.spacings, SPACINGS, rtol=0, atol=1e-12)
    assert_indices(by_time, 1e-9)
    by_place = seed_spacing(run, (0, 0, 0), (0, 0, -1), REFERENCE, travel=(1, 0, 0))
    assert np.allclose(by_place.spacings, SPACINGS, rtol=0, atol=1e-12)
    with pytest.raises(ConfigurationError, match="exactly one of ground_speed"):
        seed_spacing(run, (0, 0, 0), (0, 0, -1), REFERENCE)
    with pytest.raises(ConfigurationError, match="three or more seeds"):
        seed_spacing(run, (0, 0, 5.0), (0, 0, -1), REFERENCE, ground_speed=u)
    with pytest.raises(ConfigurationError, match="reference"):
        spacing_uniformity(SPACINGS, -1.0)
