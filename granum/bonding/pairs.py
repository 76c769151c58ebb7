"""Which spheres of a bonded body are bonded: the pairs within a relative gap of each other.

A bond joins two spheres that touch or nearly touch. The gap of a pair is g = d − (r_i + r_j)
(d the centre distance; g < 0 is an overlap, which is allowed), and a pair is bonded when
g ≤ tolerance × min(r_i, r_j): the tolerance is relative to the smaller sphere, so a small sphere
next to a large one is not bonded across a gap wider than itself (the same relative criterion
as Potyondy & Cundall 2004's "installation gap" of the bonded particle model).
"""

from __future__ import annotations

import numpy as np

from granum.errors import ConfigurationError, is_boolean

__all__ = ["bond_pairs", "check_pairs", "pair_gaps"]


def bond_pairs(position, radius, tolerance: float = 0.05) -> np.ndarray:
    """All pairs (i < j) with gap d − (r_i + r_j) ≤ ``tolerance`` × min(r_i, r_j).

    Returns
    -------
    (P, 2) int64 array, rows sorted lexicographically, each pair once.
    """
    from scipy.spatial import cKDTree

    position, radius = _checked_spheres(position, radius)
    tolerance = _checked_tolerance(tolerance)
    if len(radius) < 2:
        return np.zeros((0, 2), dtype=np.int64)
    # The largest centre distance any bonded pair can have: r_i + r_j + tol min(r_i, r_j)
    # ≤ (2 + tol) r_max; the tree returns every pair within it, the exact test follows.
    reach = (2.0 + tolerance) * float(radius.max())
    pairs = cKDTree(position).query_pairs(reach * (1.0 + 1e-12), output_type="ndarray")
    pairs = np.sort(pairs.astype(np.int64).reshape(-1, 2), axis=1)
    gap = pair_gaps(position, radius, pairs)
    smaller = np.minimum(radius[pairs[:, 0]], radius[pairs[:, 1]])
    pairs = pairs[gap <= tolerance * smaller * (1.0 + 1e-9)]  # lattice gaps meet it to round-off
    return _sorted(pairs)


def pair_gaps(position, radius, pairs) -> np.ndarray:
    """The gap d − (r_i + r_j) of each pair (m; negative where the spheres overlap)."""
    position = np.asarray(position, dtype=float)
    radius = np.asarray(radius, dtype=float)
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    distance = np.linalg.norm(position[pairs[:, 1]] - position[pairs[:, 0]], axis=1)
    return distance - radius[pairs[:, 0]] - radius[pairs[:, 1]]


def check_pairs(position, radius, pairs, tolerance: float = 0.05) -> np.ndarray:
    """Check pairs given by hand (or read from a file) and return them as ``bond_pairs`` would:
    i < j, sorted, int64. Raises ConfigurationError naming ``bonds.pairs`` with the first
    offending pair: an index out of range, a sphere bonded to itself, a pair given twice (in
    either order), or a pair farther apart than the tolerance allows."""
    position, radius = _checked_spheres(position, radius)
    tolerance = _checked_tolerance(tolerance)
    raw = np.asarray(pairs)
    if raw.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if raw.ndim != 2 or raw.shape[1] != 2 or not np.issubdtype(raw.dtype, np.integer):
        raise ConfigurationError("bonds.pairs", f"an array of shape {raw.shape} and type "
                                 f"{raw.dtype}", "a (P, 2) array of whole sphere indices")
    raw = raw.astype(np.int64)
    count = len(radius)
    bad = np.flatnonzero(((raw < 0) | (raw >= count)).any(axis=1))
    if len(bad):
        k = int(bad[0])
        raise _pair_error(raw, k,
                                 f"sphere indices from 0 to {count - 1}")
    same = np.flatnonzero(raw[:, 0] == raw[:, 1])
    if len(same):
        k = int(same[0])
        raise _pair_error(raw, k,
                                 "two different spheres (a sphere is not bonded to itself)")
    ordered = np.sort(raw, axis=1)
    order = np.lexsort((ordered[:, 1], ordered[:, 0]))  # stable: repeats keep their order
    repeat = (np.diff(ordered[order], axis=0) == 0).all(axis=1)
    if repeat.any():
        k = int(order[1:][repeat].min())  # the first row that repeats an earlier one
        raise _pair_error(raw, k,
                                 "each pair once (it is given twice, in either order)")
    gap = pair_gaps(position, radius, ordered)
    smaller = np.minimum(radius[ordered[:, 0]], radius[ordered[:, 1]])
    far = np.flatnonzero(gap > tolerance * smaller * (1.0 + 1e-9))
    if len(far):
        k = int(far[0])
        raise _pair_error(raw, k,
                                 f"spheres at most tolerance × min(r_i, r_j) = "
                                 f"{tolerance * smaller[k]:.4g} m apart (the gap is "
                                 f"{gap[k]:.4g} m, tolerance = {tolerance})")
    return _sorted(ordered)


def _pair_error(raw, k: int, allowed: str) -> ConfigurationError:
    return ConfigurationError("bonds.pairs", tuple(int(v) for v in raw[k]), allowed,
                              hint=f"row {k} of the pairs")


def _sorted(pairs) -> np.ndarray:
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    return np.ascontiguousarray(pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))])


def _checked_tolerance(tolerance) -> float:
    allowed = "a relative gap ≥ 0 (a fraction of the smaller radius)"
    if is_boolean(tolerance):
        raise ConfigurationError("tolerance", tolerance, allowed + ", not a truth value")
    try:
        value = float(tolerance)
    except (TypeError, ValueError):
        raise ConfigurationError("tolerance", tolerance, allowed) from None
    if not (0.0 <= value < np.inf):
        raise ConfigurationError("tolerance", tolerance, allowed)
    return value


def _checked_spheres(position, radius) -> tuple[np.ndarray, np.ndarray]:
    position = np.asarray(position, dtype=float)
    radius = np.asarray(radius, dtype=float)
    if position.ndim != 2 or position.shape[1] != 3:
        raise ConfigurationError("position", f"an array of shape {position.shape}",
                                 "an (N, 3) array of sphere centres in m")
    if radius.shape != (len(position),):
        raise ConfigurationError("radius", f"an array of shape {radius.shape}",
                                 f"one radius per sphere, shape ({len(position)},)")
    if not np.isfinite(position).all():
        raise ConfigurationError("position", "a non-finite centre", "finite centres in m")
    if len(radius) and not (np.isfinite(radius).all() and radius.min() > 0.0):
        raise ConfigurationError("radius", float(radius.min()), "finite radii > 0 in m")
    return position, radius
