"""Fills of a box region: seeded random non-overlapping, and (jittered) cubic lattice."""

from __future__ import annotations

import numpy as np

from ..distributions import Distribution, make_distribution
from ..errors import ConfigurationError, FillError, require_positive, require_range
from ..kernels.placement import REGION_BOX, place_in_region
from ..memory import require_fits


def _box(key, lower, upper):
    lower = np.asarray(lower, dtype=np.float64)
    upper = np.asarray(upper, dtype=np.float64)
    if lower.shape != (3,) or upper.shape != (3,) or not np.all(upper > lower):
        raise ConfigurationError(f"{key}.upper", np.asarray(upper).tolist(),
                                 f"three numbers greater than lower = {np.asarray(lower).tolist()}")
    return lower, upper


def random_fill(lower, upper, count: int, radius: Distribution, seed: int = 0,
                existing_position=None, existing_radius=None, max_attempts: int = 2000):
    """``count`` non-overlapping spheres at random inside [lower, upper]; returns
    (positions, radii). Radii are drawn from ``radius`` and placed largest first (which packs
    polydisperse beds more densely). Raises :class:`FillError` if they do not fit."""
    lower, upper = _box("fill", lower, upper)
    if int(count) != count or count < 0:
        raise ConfigurationError("fill.count", count, "a whole number ≥ 0")
    existing = 0 if existing_position is None else len(existing_position)
    require_fits("fill.count", existing + int(count), value=count)  # before any allocation
    distribution = make_distribution(radius)
    rng = np.random.default_rng(seed)
    radii = np.sort(distribution.sample(rng, int(count)))[::-1].copy()
    if count and 2.0 * radii[0] > float(np.min(upper - lower)):
        raise FillError(f"a sphere of radius {radii[0]} m does not fit in the fill region "
                        f"{lower.tolist()}–{upper.tolist()}")
    if existing_position is None:
        existing_position = np.zeros((0, 3))
        existing_radius = np.zeros(0)
    positions, placed = place_in_region(radii, REGION_BOX, np.concatenate([lower, upper]), lower,
                                        upper, np.ascontiguousarray(existing_position, dtype=float),
                                        np.ascontiguousarray(existing_radius, dtype=float),
                                        int(max_attempts), int(rng.integers(2 ** 31)))
    if placed < count:
        volume = float(np.prod(upper - lower))
        solid = float(np.sum(4.0 / 3.0 * np.pi * radii ** 3)) / volume
        raise FillError(f"random fill placed only {placed} of {count} spheres in "
                        f"{lower.tolist()}–{upper.tolist()} (requested solid fraction "
                        f"{solid:.2f}; random placement jams near 0.3–0.35): enlarge the region, "
                        "ask for fewer spheres or use a lattice fill")
    return positions, radii


def lattice_sites(lower, upper, spacing: float) -> np.ndarray:
    """Lattice sites along x, y and z of a lattice fill of [lower, upper] (nothing allocated:
    the memory check counts them before the fill)."""
    return np.floor((np.asarray(upper, dtype=np.float64) - np.asarray(lower, dtype=np.float64))
                    / float(spacing)).astype(np.int64)


def lattice_fill(lower, upper, spacing: float, radius, seed: int = 0, jitter: float = 0.0,
                 count: int | None = None):
    """Spheres on a simple cubic lattice of ``spacing`` (m) filling [lower, upper] from the
    bottom (lowest z first); returns (positions, radii).

    ``jitter`` in [0, 1): each sphere moves by up to ``jitter`` × its free gap
    (spacing/2 - radius) along each axis, so spheres stay inside their own lattice cell and never
    overlap. ``count`` limits the number of spheres (default: every lattice site).
    """
    lower, upper = _box("lattice", lower, upper)
    spacing = require_positive("lattice.spacing", spacing, "m")
    jitter = require_range("lattice.jitter", jitter, 0.0, 1.0, high_open=True)
    distribution = make_distribution(radius)
    if 2.0 * distribution.largest > spacing:
        raise ConfigurationError("lattice.spacing", spacing,
                                 f"≥ the largest diameter {2 * distribution.largest} m")
    sites = lattice_sites(lower, upper, spacing)
    if np.any(sites < 1):
        raise FillError(f"lattice spacing {spacing} m is larger than the region")
    total = int(np.prod([int(s) for s in sites]))  # Python ints: no overflow
    if count is None:
        require_fits("lattice.spacing", total, value=spacing)  # before the grid is allocated
    else:
        require_fits("lattice.count", min(total, int(count)), value=count)
    grid = np.stack(np.meshgrid(*[np.arange(s) for s in sites], indexing="ij"), axis=-1)
    grid = grid.reshape(-1, 3)
    grid = grid[np.lexsort((grid[:, 0], grid[:, 1], grid[:, 2]))]
    if count is not None:
        if int(count) != count or count < 0 or count > len(grid):
            raise ConfigurationError("lattice.count", count, f"a whole number in [0, {len(grid)}]")
        grid = grid[: int(count)]
    rng = np.random.default_rng(seed)
    radii = distribution.sample(rng, len(grid))
    positions = lower + (grid + 0.5) * spacing
    if jitter > 0.0:
        gap = 0.5 * spacing - radii
        positions += rng.uniform(-1.0, 1.0, positions.shape) * (jitter * gap)[:, None]
    return positions, radii
