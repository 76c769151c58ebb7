"""Bond pairs: the relative-gap criterion, its output form and the checks of given pairs."""

import numpy as np
import pytest

from granum.bonding import bond_pairs, check_pairs, pair_gaps
from granum.errors import ConfigurationError


def _row():
    # spheres on the x axis: 0–1 touch, 1–2 a gap of 0.04 r_min, 2–3 a gap of 0.06 r_min,
    # 3–4 overlap by 0.2 r; sphere 2 is the small one (r = 0.5)
    radius = np.array([1.0, 1.0, 0.5, 1.0, 1.0])
    x = [0.0, 2.0, 2.0 + 1.5 + 0.02, 2.0 + 1.5 + 0.02 + 1.5 + 0.03, 0.0]
    x[4] = x[3] + 2.0 - 0.2
    return np.column_stack([x, np.zeros(5), np.zeros(5)]), radius


def test_bond_pairs_relative_gap():
    position, radius = _row()
    pairs = bond_pairs(position, radius, tolerance=0.05)
    # 0.04 × 0.5 ≤ 0.05 × 0.5 is bonded, 0.06 × 0.5 is not; an overlap is bonded
    assert pairs.tolist() == [[0, 1], [1, 2], [3, 4]]
    assert pairs.dtype == np.int64
    assert bond_pairs(position, radius, tolerance=0.0).tolist() == [[0, 1], [3, 4]]
    assert bond_pairs(position, radius, tolerance=0.1).tolist() == [[0, 1], [1, 2], [2, 3],
                                                                     [3, 4]]


def test_bond_pairs_matches_brute_force():
    rng = np.random.default_rng(7)
    position = rng.uniform(0.0, 10.0, (300, 3))
    radius = rng.uniform(0.3, 0.8, 300)
    pairs = bond_pairs(position, radius, tolerance=0.3)
    i, j = np.triu_indices(300, k=1)
    gap = np.linalg.norm(position[i] - position[j], axis=1) - radius[i] - radius[j]
    expected = np.column_stack([i, j])[gap <= 0.3 * np.minimum(radius[i], radius[j])]
    assert pairs.tolist() == expected.tolist()  # triu_indices is already i < j, sorted
    assert (pairs[:, 0] < pairs[:, 1]).all()


def test_check_pairs_returns_canonical_pairs():
    position, radius = _row()
    pairs = check_pairs(position, radius, [[4, 3], [1, 0], [2, 1]], tolerance=0.05)
    assert pairs.tolist() == [[0, 1], [1, 2], [3, 4]]
    assert np.allclose(pair_gaps(position, radius, pairs), [0.0, 0.02, -0.2])


@pytest.mark.parametrize("pairs, words", [
    ([[0, 1], [0, 5]], "(0, 5)"),            # index out of range
    ([[0, 1], [2, 2]], "(2, 2)"),            # a sphere bonded to itself
    ([[0, 1], [3, 4], [1, 0]], "(1, 0)"),    # given twice, in the other order
    ([[0, 1], [2, 3]], "the gap is 0.03"),   # 0.06 r_min apart, tolerance 0.05
    ([[0, 1.5]], "whole sphere indices"),
])
def test_check_pairs_names_the_offending_pair(pairs, words):
    position, radius = _row()
    with pytest.raises(ConfigurationError, match="bonds.pairs") as error:
        check_pairs(position, radius, pairs, tolerance=0.05)
    assert error.value.key == "bonds.pairs"
    assert words in str(error.value)


def test_tolerance_must_be_a_relative_gap():
    position, radius = _row()
    with pytest.raises(ConfigurationError, match=r"tolerance = -0.1 .*≥ 0"):
        bond_pairs(position, radius, tolerance=-0.1)
    with pytest.raises(ConfigurationError, match="radius"):
        bond_pairs(position, -radius, tolerance=0.1)
