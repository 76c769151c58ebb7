import numpy as np
import pytest

import granum as gr
from granum.insertion import lattice_fill, random_fill
from tests.conftest import pair_distances


@pytest.mark.parametrize("radius", [
    gr.Uniform(0.8e-3, 1.2e-3), gr.Normal(1e-3, 0.1e-3), gr.LogNormal(1e-3, 0.1),
    gr.Discrete((0.5e-3, 1.5e-3), (3, 1)), 1e-3,
])
def test_random_fill_places_every_sphere_inside_without_overlap(radius):
    lower, upper = np.zeros(3), np.array([0.02, 0.02, 0.02])
    position, radii = random_fill(lower, upper, 150, radius, seed=5)
    assert len(radii) == 150
    assert np.all(position - radii[:, None] >= lower - 1e-15)
    assert np.all(position + radii[:, None] <= upper + 1e-15)
    gap = pair_distances(position) - (radii[:, None] + radii[None, :])
    np.fill_diagonal(gap, 1.0)
    assert gap.min() >= 0.0


def test_random_fill_is_reproducible_from_its_seed():
    a = random_fill((0, 0, 0), (0.01, 0.01, 0.01), 40, gr.Uniform(4e-4, 6e-4), seed=9)
    b = random_fill((0, 0, 0), (0.01, 0.01, 0.01), 40, gr.Uniform(4e-4, 6e-4), seed=9)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_random_fill_that_cannot_fit_says_so():
    with pytest.raises(gr.FillError, match="placed only"):
        random_fill((0, 0, 0), (0.01, 0.01, 0.01), 2000, 1e-3, seed=1, max_attempts=50)


def test_random_fill_avoids_existing_particles():
    existing = np.array([[0.005, 0.005, 0.005]])
    position, radii = random_fill((0, 0, 0), (0.01, 0.01, 0.01), 30, 5e-4, seed=2,
                                  existing_position=existing, existing_radius=np.array([3e-3]))
    assert np.all(np.linalg.norm(position - existing, axis=1) >= 3e-3 + radii)


def test_lattice_fill_with_jitter_never_overlaps_and_fills_from_the_bottom():
    position, radii = lattice_fill((0, 0, 0), (0.0205, 0.0205, 0.05), 2.05e-3,
                                   gr.Uniform(0.9e-3, 1.0e-3), seed=4, jitter=0.45, count=250)
    gap = pair_distances(position) - (radii[:, None] + radii[None, :])
    np.fill_diagonal(gap, 1.0)
    assert gap.min() > 0.0
    # 10 × 10 sites per layer: 250 spheres fill two and a half layers
    assert position[:, 2].max() < 3 * 2.05e-3


@pytest.mark.parametrize("spec, key", [
    ({"type": "uniform", "low": 2e-3, "high": 1e-3}, "radius.high"),
    ({"type": "normal", "mean": 1e-3, "std": 5e-4}, "radius.std"),
    ({"type": "discrete", "values": [1e-3], "weights": [1, 2]}, "radius.weights"),
    ({"type": "constant", "value": -1.0}, "radius.value"),
])
def test_bad_distributions_name_the_parameter(spec, key):
    with pytest.raises(gr.ConfigurationError) as error:
        gr.distributions.make_distribution(spec)
    assert error.value.key == key


def test_unknown_distribution_lists_the_known_ones():
    with pytest.raises(gr.UnknownNameError, match="lognormal"):
        gr.distributions.make_distribution({"type": "weibull"})


def test_lattice_spacing_smaller_than_a_diameter_is_refused():
    with pytest.raises(gr.ConfigurationError, match="lattice.spacing"):
        lattice_fill((0, 0, 0), (0.01, 0.01, 0.01), 1e-3, 1e-3)
