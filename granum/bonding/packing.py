"""Sphere packings of a region or a closed mesh, each returned as a BondedBody.

- ``simple_cubic``: centres on a cubic lattice of spacing a = 2r + gap; coordination 6, solid
  fraction π/6 ≈ 0.524 at gap 0.
- ``hexagonal_close``: hexagonal close packing (HCP, ABAB stacking) of spacing a = 2r + gap;
  coordination 12, solid fraction π/(3√2) ≈ 0.740 at gap 0 (Kepler's bound, as FCC).
- ``gapped``: either lattice with its centres a set ``spacing`` ≥ 2r apart.
- ``random_dense``: a dense random packing (random placement, then overlap-removal passes).
- ``inside_mesh``: any of these over a closed mesh's bounding box, keeping the spheres whose
  centre lies inside the mesh.

Each sphere's centre lies at least its radius inside the region, so the spheres stay in it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from granum.errors import (
    ConfigurationError,
    FillError,
    UnknownNameError,
    is_boolean,
    require_positive,
    require_range,
)

from .pairs import bond_pairs

__all__ = ["BondedBody", "PACKINGS", "gapped", "hexagonal_close", "inside_mesh",
           "random_dense", "simple_cubic"]

LATTICE_TOLERANCE = 0.05  # bond reach beyond the lattice's nearest-neighbour gap, × r
RANDOM_TOLERANCE = 0.1  # a random packing's near-neighbours are spread over a wider gap
RANDOM_FRACTION = 0.55  # the default solid fraction of random_dense (box volume)
MAX_RANDOM_FRACTION = 0.6  # overlap removal stalls above ~0.58 in a walled box (measured)
_OVERLAP_GOAL = 0.005  # relaxation stops at 0.5 % of the smaller radius (the promise is 1 %)
_MAX_PASSES = 3000
_MOMENTUM = 0.7  # 0.5: 960 passes, 0.7: 620, 0.85: no longer settles (φ = 0.55, measured)
_RETRIES = 10  # a small box settles with fewer spheres: each retry drops 3 % of them


@dataclass(frozen=True, eq=False)  # arrays: compare bodies with numpy, field by field
class BondedBody:
    """Spheres and the bonds between them, ready to be placed in a simulation.

    ``position`` (N, 3) m, ``radius`` (N,) m, ``pairs`` (P, 2) int64 (i < j, sorted, each pair
    once), ``group`` (N,) int64: a label per sphere (a stem's rind 0 and pith 1; 0 otherwise).
    The arrays are read-only.
    """

    position: np.ndarray
    radius: np.ndarray
    pairs: np.ndarray
    group: np.ndarray = field(default=None)

    def __post_init__(self):
        position = np.array(self.position, dtype=float).reshape(-1, 3)
        radius = np.array(self.radius, dtype=float).reshape(-1)
        pairs = np.array(self.pairs, dtype=np.int64).reshape(-1, 2)
        group = np.zeros(len(radius), dtype=np.int64) if self.group is None \
            else np.array(self.group, dtype=np.int64).reshape(-1)
        if len(radius) != len(position) or len(group) != len(position):
            raise ConfigurationError("radius", f"{len(radius)} radii and {len(group)} groups",
                                     f"one per sphere ({len(position)})")
        for name, value in (("position", position), ("radius", radius), ("pairs", pairs),
                            ("group", group)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    def __len__(self) -> int:
        return len(self.radius)

    @property
    def volume(self) -> float:
        """The spheres' total volume (m³), overlaps counted twice."""
        return float(4.0 / 3.0 * np.pi * (self.radius**3).sum())

    def coordination(self) -> np.ndarray:
        """The number of bonds of each sphere."""
        return np.bincount(self.pairs.reshape(-1), minlength=len(self)).astype(np.int64)

    def translated(self, offset) -> BondedBody:
        """The same body moved by ``offset`` (m)."""
        offset = np.asarray(offset, dtype=float).reshape(3)
        return BondedBody(self.position + offset, self.radius, self.pairs, self.group)

    def rotated(self, matrix, about=(0.0, 0.0, 0.0)) -> BondedBody:
        """The same body turned by the rotation ``matrix`` (3×3, orthonormal, det +1) about the
        point ``about`` (m)."""
        matrix = np.asarray(matrix, dtype=float)
        if matrix.shape != (3, 3) or not np.allclose(matrix @ matrix.T, np.eye(3), atol=1e-9) \
                or np.linalg.det(matrix) < 0.0:
            raise ConfigurationError("matrix", matrix.tolist(), "a 3×3 rotation matrix "
                                     "(orthonormal, determinant +1)")
        about = np.asarray(about, dtype=float).reshape(3)
        position = (self.position - about) @ matrix.T + about
        return BondedBody(position, self.radius, self.pairs, self.group)

    def subset(self, keep) -> BondedBody:
        """The spheres where ``keep`` is true, with the bonds among them (renumbered)."""
        keep = np.asarray(keep, dtype=bool).reshape(-1)
        new_index = np.cumsum(keep) - 1
        kept = keep[self.pairs].all(axis=1)
        return BondedBody(self.position[keep], self.radius[keep], new_index[self.pairs[kept]],
                          self.group[keep])


def simple_cubic(lower, upper, radius: float, gap: float = 0.0,
                 tolerance: float | None = None) -> BondedBody:
    """Spheres of ``radius`` on a cubic lattice of spacing 2 ``radius`` + ``gap``, the first
    centre at ``lower`` + ``radius``. ``tolerance`` (relative gap, × r) defaults to the lattice
    gap plus LATTICE_TOLERANCE: each sphere is bonded to its 6 face neighbours."""
    lower, upper = _checked_region(lower, upper)
    radius, gap = _checked_radius_gap(radius, gap)
    _require_fits(lower, upper, radius)
    spacing = 2.0 * radius + gap
    counts = np.floor((upper - lower - 2.0 * radius) / spacing * (1.0 + 1e-12)).astype(int) + 1
    grid = np.stack(np.meshgrid(*(np.arange(n) for n in counts), indexing="ij"), axis=-1)
    position = lower + radius + spacing * grid.reshape(-1, 3)
    return _lattice_body(position, radius, gap, tolerance)


def hexagonal_close(lower, upper, radius: float, gap: float = 0.0,
                    tolerance: float | None = None) -> BondedBody:
    """Spheres of ``radius`` in hexagonal close packing (ABAB layers along z) of spacing
    a = 2 ``radius`` + ``gap``: every sphere has 12 neighbours at distance a. ``tolerance`` as
    for ``simple_cubic``.

    Lattice (Wikipedia, "Close-packing of equal spheres", HCP coordinates; Conway & Sloane,
    Sphere Packings, Lattices and Groups, ch. 1): sphere (i, j, k) lies at
    x = (i + ((j + k) mod 2) / 2) a, y = √3/2 (j + (k mod 2) / 3) a, z = √(2/3) k a.
    """
    lower, upper = _checked_region(lower, upper)
    radius, gap = _checked_radius_gap(radius, gap)
    _require_fits(lower, upper, radius)
    a = 2.0 * radius + gap
    room = upper - lower - 2.0 * radius
    steps = np.array([a, np.sqrt(3.0) / 2.0 * a, np.sqrt(2.0 / 3.0) * a])
    counts = np.floor(room / steps * (1.0 + 1e-12)).astype(int) + 1
    i, j, k = np.meshgrid(*(np.arange(n) for n in counts), indexing="ij")
    i, j, k = i.reshape(-1), j.reshape(-1), k.reshape(-1)
    local = np.stack([(i + ((j + k) % 2) / 2.0) * a,
                      np.sqrt(3.0) / 2.0 * (j + (k % 2) / 3.0) * a,
                      np.sqrt(2.0 / 3.0) * k * a], axis=1)
    inside = (local <= room * (1.0 + 1e-12) + 1e-12 * a).all(axis=1)  # shifted rows may not fit
    return _lattice_body(lower + radius + local[inside], radius, gap, tolerance)


def gapped(lower, upper, radius: float, spacing: float, lattice: str = "simple_cubic",
           tolerance: float | None = None) -> BondedBody:
    """A gapped packing: ``lattice`` ("simple_cubic" or "hexagonal_close") with neighbouring
    centres ``spacing`` ≥ 2 ``radius`` apart; its bonds span the gap spacing − 2r."""
    radius = require_positive("radius", radius, "m")
    spacing = require_positive("spacing", spacing, "m")
    if spacing < 2.0 * radius * (1.0 - 1e-12):
        raise ConfigurationError("spacing", spacing, f"a spacing ≥ 2 × radius = {2 * radius:.6g}"
                                 " m (closer centres would overlap)")
    builders = {"simple_cubic": simple_cubic, "hexagonal_close": hexagonal_close}
    if lattice not in builders:
        raise UnknownNameError("lattice", str(lattice), builders)
    return builders[lattice](lower, upper, radius, max(spacing - 2.0 * radius, 0.0), tolerance)


def random_dense(lower, upper, radius: float, spread: float = 0.0, seed: int = 0,
                 solid_fraction: float = RANDOM_FRACTION,
                 tolerance: float = RANDOM_TOLERANCE) -> BondedBody:
    """A dense random packing filling ``solid_fraction`` of the box [lower, upper].

    Radii are uniform in ``radius`` × [1 − spread, 1 + spread] (``spread`` in [0, 0.5]). The
    spheres are placed at random (seeded by ``seed``), then pushed apart until no pair overlaps
    by more than 0.5 % of the smaller radius: a collective-rearrangement packing (Jodrey & Tory
    1985, Phys. Rev. A 32, 2347; He, Ekere & Cai 1999, Phys. Rev. E 60, 7098), see
    ``_push_apart``. Measured (8 and 10 diameters a side, 3 seeds): φ = 0.55 (the default)
    settles in 200–620 passes, φ = 0.58 does not settle in 3000 (the loose layer along the
    walls), spread 0.3 settles at φ = 0.52. Where the passes do not settle (a box a few
    diameters wide) the packing is tried again with 3 % fewer spheres, up to 10 times, so the
    body's solid fraction (its volume / the box's) may fall below ``solid_fraction`` (0.50 in
    a box 4 diameters wide); FillError after that.
    """
    lower, upper = _checked_region(lower, upper)
    radius = require_positive("radius", radius, "m")
    spread = require_range("spread", spread, 0.0, 0.5)
    fraction = require_range("solid_fraction", solid_fraction, 0.0, MAX_RANDOM_FRACTION,
                             low_open=True)
    rng = np.random.default_rng(_checked_seed(seed))
    _require_fits(lower, upper, radius * (1.0 + spread))
    box = float(np.prod(upper - lower))
    mean_volume = 4.0 / 3.0 * np.pi * radius**3 * (1.0 + spread**2)  # E[(1 + sU)³], U ∈ [−1, 1]
    count = max(1, int(round(fraction * box / mean_volume)))
    radii = radius * (1.0 + spread * rng.uniform(-1.0, 1.0, count)) if spread > 0.0 \
        else np.full(count, radius)
    low, high = lower + radii[:, None], upper - radii[:, None]
    start = low + (high - low) * rng.random((count, 3))
    for attempt in range(_RETRIES + 1):
        keep = int(round(count * 0.97**attempt))
        position = _push_apart(start[:keep], radii[:keep], low[:keep], high[:keep])
        if position is not None:
            radii = radii[:keep]
            break
    else:
        raise FillError(f"random_dense: the overlaps did not fall below {_OVERLAP_GOAL:.1%} of "
                        f"the smaller radius in {_MAX_PASSES} passes, even with "
                        f"{1 - 0.97**_RETRIES:.0%} fewer spheres; lower solid_fraction")
    return BondedBody(position, radii, bond_pairs(position, radii, tolerance))


PACKINGS = {"simple_cubic": simple_cubic, "hexagonal_close": hexagonal_close,
            "gapped": gapped, "random_dense": random_dense}


def inside_mesh(mesh_or_path, packing: str = "hexagonal_close", *, radius: float,
                scale: float = 1.0, **options) -> BondedBody:
    """The ``packing`` (a name of PACKINGS) of spheres of ``radius`` over the bounding box of
    a closed mesh (a trimesh.Trimesh or an STL/OBJ path; ``scale`` converts its units to m),
    keeping the spheres whose centre lies inside the mesh, with the bonds among them.
    ``options`` go to the packing (gap, spacing, lattice, spread, seed, solid_fraction,
    tolerance). The kept spheres reach out of the surface by up to a radius; their volume is
    close to the packing's solid fraction × the mesh's volume."""
    from granum.bodies.fit import load_closed_mesh

    if packing not in PACKINGS:
        raise UnknownNameError("packing", str(packing), PACKINGS)
    mesh = load_closed_mesh(mesh_or_path, scale)
    radius = require_positive("radius", radius, "m")
    low, high = np.asarray(mesh.bounds, dtype=float)
    # widen the box by a radius so that centres reach the whole bounding box of the mesh
    body = PACKINGS[packing](low - radius, high + radius, radius, **options)
    keep = contains(mesh, body.position)
    if not keep.any():
        raise ConfigurationError("radius", radius, "spheres small enough that one centre "
                                 "lies inside the mesh (none does)")
    return body.subset(keep)


def contains(mesh, points) -> np.ndarray:
    """Whether each point lies inside the closed mesh: the parity of the crossings of a ray
    from the point with the surface (Jordan's theorem). The ray's direction is tilted off the
    axes by fixed irrational angles, so that no ray of a lattice meets an edge or vertex of an
    axis-aligned mesh exactly (trimesh's own ``contains`` needs the optional rtree package)."""
    from scipy.spatial import cKDTree

    turn = _tilt()
    tri = np.asarray(mesh.triangles, dtype=float) @ turn.T  # (T, 3, 3); the ray runs along +z
    points = np.asarray(points, dtype=float).reshape(-1, 3) @ turn.T
    inside = np.zeros(len(points), dtype=bool)
    if not len(points):
        return inside
    low, high = tri[:, :, :2].min(axis=1), tri[:, :, :2].max(axis=1)
    near = cKDTree(points[:, :2]).query_ball_point(0.5 * (low + high),
                                                   0.5 * np.linalg.norm(high - low, axis=1)
                                                   * (1.0 + 1e-9))
    sizes = np.fromiter((len(n) for n in near), dtype=np.int64, count=len(near))
    if not sizes.sum():
        return inside
    face = np.repeat(np.arange(len(tri)), sizes)
    point = np.concatenate([np.asarray(n, dtype=np.int64) for n in near if len(n)])
    a, b, c = tri[face, 0], tri[face, 1], tri[face, 2]
    x, y = points[point, 0], points[point, 1]

    def cross(u, v):  # z of (u − p) × (v − p): twice the signed area of (p, u, v)
        return (u[:, 0] - x) * (v[:, 1] - y) - (u[:, 1] - y) * (v[:, 0] - x)

    la, lb, lc = cross(b, c), cross(c, a), cross(a, b)
    area = la + lb + lc
    hit = (area != 0.0) & (la * area >= 0) & (lb * area >= 0) & (lc * area >= 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = (la * a[:, 2] + lb * b[:, 2] + lc * c[:, 2]) / area
    above = hit & (z > points[point, 2])
    crossings = np.bincount(point[above], minlength=len(points))
    return crossings % 2 == 1


def _tilt() -> np.ndarray:
    """A fixed rotation by irrational angles (about x by √2/10 rad, then y by √3/10 rad)."""
    ax, ay = np.sqrt(2.0) / 10.0, np.sqrt(3.0) / 10.0
    rx = np.array([[1, 0, 0], [0, np.cos(ax), -np.sin(ax)], [0, np.sin(ax), np.cos(ax)]])
    ry = np.array([[np.cos(ay), 0, np.sin(ay)], [0, 1, 0], [-np.sin(ay), 0, np.cos(ay)]])
    return ry @ rx


def _push_apart(position, radii, low, high) -> np.ndarray | None:
    """Overlap removal: each pass moves both spheres of every overlapping pair apart along
    their normal by half the overlap, plus MOMENTUM × the previous pass's move (heavy-ball
    gradient descent on Σ overlap²: 620 passes instead of 1700 at φ = 0.55, measured), the
    centres held in their box. None when the overlaps do not settle within _MAX_PASSES."""
    from scipy.spatial import cKDTree

    count = len(radii)
    reach = 2.0 * float(radii.max())
    velocity = np.zeros_like(position)
    for _ in range(_MAX_PASSES):
        pairs = cKDTree(position).query_pairs(reach, output_type="ndarray")
        if not len(pairs):
            return position
        offset = position[pairs[:, 1]] - position[pairs[:, 0]]
        distance = np.linalg.norm(offset, axis=1)
        overlap = radii[pairs[:, 0]] + radii[pairs[:, 1]] - distance
        smaller = np.minimum(radii[pairs[:, 0]], radii[pairs[:, 1]])
        if (overlap / smaller).max() <= _OVERLAP_GOAL:
            return position
        push = np.where(overlap > 0.0, 0.5 * overlap, 0.0) / np.maximum(distance, 1e-12 * reach)
        shift = offset * push[:, None]
        move = np.empty_like(position)
        for axis in range(3):  # bincount sums in index order: the same numbers every run
            move[:, axis] = np.bincount(pairs[:, 1], shift[:, axis], count) \
                - np.bincount(pairs[:, 0], shift[:, axis], count)
        velocity = _MOMENTUM * velocity + move
        target = position + velocity
        position = np.clip(target, low, high)
        velocity[position != target] = 0.0  # a centre stopped by the box loses its momentum
    return None


def _lattice_body(position, radius, gap, tolerance) -> BondedBody:
    if tolerance is None:
        tolerance = gap / radius + LATTICE_TOLERANCE
    radii = np.full(len(position), radius)
    return BondedBody(position, radii, bond_pairs(position, radii, tolerance))


def _checked_region(lower, upper) -> tuple[np.ndarray, np.ndarray]:
    corners = []
    for key, value in (("lower", lower), ("upper", upper)):
        try:
            corner = np.asarray(value, dtype=float).reshape(3)
        except (TypeError, ValueError):
            raise ConfigurationError(key, value, "a corner (x, y, z) in m") from None
        if not np.isfinite(corner).all():
            raise ConfigurationError(key, value, "a corner (x, y, z) of finite numbers in m")
        corners.append(corner)
    lower, upper = corners
    if not (lower < upper).all():
        raise ConfigurationError("upper", tuple(upper.tolist()), f"a corner above lower = "
                                 f"{tuple(lower.tolist())} on every axis")
    return lower, upper


def _checked_radius_gap(radius, gap) -> tuple[float, float]:
    radius = require_positive("radius", radius, "m")
    gap = require_range("gap", gap, 0.0, np.inf, high_open=True, unit="m")
    return radius, gap


def _require_fits(lower, upper, radius) -> None:
    half = 0.5 * float((upper - lower).min())
    if radius > half * (1.0 + 1e-12):
        raise ConfigurationError("radius", radius, f"a radius ≤ {half:.6g} m, half the "
                                 "region's smallest side (a packing that does not fit the "
                                 "region holds not even one sphere)")


def _checked_seed(seed) -> int:
    if is_boolean(seed) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ConfigurationError("seed", seed, "a whole number ≥ 0")
    return int(seed)
