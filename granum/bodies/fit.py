"""Fit a clump template to a closed triangle mesh (a scanned seed, an STL/OBJ from CAD).

Method: greedy covering by inscribed spheres on the medial axis, then one common radius scale.
1. The mesh's interior is voxelised (ray parity along z through every voxel column: each
   crossing of a column with a triangle flips inside/outside).
2. scipy.ndimage.distance_transform_edt gives each interior voxel its distance to the outside;
   less half a voxel (the surface lies between the last inside and the first outside centre)
   it is the radius of the largest sphere about that voxel inside the mesh.
3. Candidate centres are the ridge of that distance field, a voxel approximation of the medial
   axis (the centres of maximal inscribed balls), as in sphere-tree construction by medial-axis
   approximation (Bradshaw & O'Sullivan 2004, ACM Trans. Graphics 23(1)) and in multi-sphere
   fitting for DEM (Amberger, Friedl, Goniva, Pirker & Kloss 2012, "Approximation of objects by
   spheres for multisphere simulations in DEM", ECCOMAS; cf. Favier et al. 1999, Eng.
   Computations 16(4), for spheres on the axis of axisymmetric particles).
4. Spheres are chosen one at a time, each the candidate that covers the most interior voxels
   not yet covered (a greedy maximum coverage; coverage is submodular, so a lazy priority queue
   finds the same choice cheaply).
5. Inscribed spheres leave the surface's concave seams uncovered, so all radii are then scaled
   by the one factor (0.9 to 1.3) that minimises the voxels in the symmetric difference between
   the union and the interior, the volume-correspondence criterion of Price, Murariu & Morrison
   (2007, "Sphere clump generation and trajectory comparison for real particles", DEM07), and
   each radius is refined on its own (factor 0.7 to 1.3, others held) against the same
   criterion for a few passes.

``fit_errors`` reports, for N = 1, 5, 10, 20 spheres, the union's volume error against the
mesh's volume and the distance of mesh-surface samples to the union's surface (mean and max),
both relative to the mesh's size (the diameter of the sphere of equal volume).
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from granum.bodies.template import MAX_SPHERES, ClumpTemplate
from granum.errors import ConfigurationError, require_positive

DEFAULT_RESOLUTION = 48  # voxels along the mesh's longest side
_REFINE_ROUNDS = 3  # passes of the per-sphere radius refinement
_SURFACE_SAMPLES = 4000  # mesh-surface points for the distance error
_SEAM_SAMPLES = 2000  # points per sphere for the union's seams (see _union_distance)
# A fraction of a voxel, irrational, added to the grid's origin so that no column passes
# exactly through a mesh vertex or edge (where a crossing would be counted twice or not at all).
_JITTER = (np.sqrt(2.0) - 1.0) * 1e-3


@dataclass(frozen=True)
class FitErrors:
    """How well ``spheres`` spheres reproduce the mesh: ``volume_error`` (V_union − V_mesh) /
    V_mesh (signed); ``mean_distance`` and ``max_distance`` of the mesh's surface samples to the
    union's surface, divided by ``size`` (m, the mesh's equal-volume sphere diameter)."""

    spheres: int
    volume_error: float
    mean_distance: float
    max_distance: float
    size: float


@dataclass(frozen=True)
class FitResult:
    template: ClumpTemplate
    errors: FitErrors


def fit_mesh(mesh_or_path, spheres: int = 10, seed: int = 0,
             resolution: int = DEFAULT_RESOLUTION, scale: float = 1.0,
             name: str = "") -> FitResult:
    """Fit ``spheres`` (1 to MAX_SPHERES) spheres to a closed mesh: a ``trimesh.Trimesh`` or the
    path of an STL/OBJ file (``scale`` converts its units to m). ``resolution``: voxels along the
    longest side (16 to 256). ``seed``: the surface samples of the error estimate. The template
    has fewer spheres than asked where more would cover no further voxel (raise
    ``resolution``) or where refinement swallowed one; ``errors.spheres`` says how many."""
    mesh = load_closed_mesh(mesh_or_path, scale)
    spheres = _checked_count(spheres)
    grid = _Voxels(mesh, _checked_resolution(resolution))
    return _fit(mesh, grid, spheres, seed, name or _name_of(mesh_or_path))


def fit_errors(mesh_or_path, counts=(1, 5, 10, 20), seed: int = 0,
               resolution: int = DEFAULT_RESOLUTION, scale: float = 1.0) -> list[FitErrors]:
    """The fit's errors (FitErrors) for each sphere count in ``counts``, on one voxelisation."""
    mesh = load_closed_mesh(mesh_or_path, scale)
    grid = _Voxels(mesh, _checked_resolution(resolution))
    return [_fit(mesh, grid, _checked_count(n), seed, "").errors for n in counts]


def _fit(mesh, grid: _Voxels, spheres: int, seed: int, name: str) -> FitResult:
    centres, radii = grid.greedy_spheres(spheres)
    radii = grid.refined_radii(centres, radii * grid.best_scale(centres, radii))
    keep = _not_inside(centres, radii)  # a larger scale can swallow a small sphere
    template = ClumpTemplate(centres[keep], radii[keep], name=name,
                             source=f"fitted to a mesh with {spheres} spheres (granum.bodies.fit,"
                                    f" {grid.resolution} voxels along its longest side)")
    return FitResult(template, _errors(mesh, template, seed))


def _errors(mesh, template: ClumpTemplate, seed: int) -> FitErrors:
    import trimesh

    volume = abs(float(mesh.volume))
    size = (6.0 * volume / np.pi) ** (1.0 / 3.0)
    points, _ = trimesh.sample.sample_surface(mesh, _SURFACE_SAMPLES, seed=seed)
    distance = _union_distance(np.asarray(points), template.centres, template.radii)
    union = template.mass_properties().volume
    return FitErrors(len(template), (union - volume) / volume, float(distance.mean() / size),
                     float(distance.max() / size), size)


def _union_distance(points, centres, radii) -> np.ndarray:
    """Unsigned distance of each point to the surface of the union of the spheres.

    The nearest point of the union's surface is either inside one sphere's exposed cap — then it
    is the point's radial projection onto that sphere, at distance | |p − c_i| − r_i | — or on a
    seam where spheres meet, which dense samples of the exposed surface stand for (their spacing,
    ~ r √(4π / 2000) ≈ 0.08 r, bounds the error there)."""
    from scipy.spatial import cKDTree

    shift = centres.mean(axis=0)  # work about the clump, so |x|² − 2 x·c + |c|² loses no digits
    points, centres = points - shift, centres - shift
    offset = points[:, None, :] - centres[None, :, :]
    length = np.linalg.norm(offset, axis=2)  # (P, N)
    radial = np.full(len(points), np.inf)
    for i in range(len(radii)):  # a projection is exposed when it lies in no other sphere
        projection = centres[i] + radii[i] * offset[:, i] / np.maximum(length[:, i], 1e-300)[
            :, None]
        covered = _inside_any(projection, centres, radii, skip=i)
        radial = np.where(covered, radial, np.minimum(radial, np.abs(length[:, i] - radii[i])))
    surface = _exposed_surface(centres, radii)
    if len(surface):
        radial = np.minimum(radial, cKDTree(surface).query(points)[0])
    return radial


def _exposed_surface(centres, radii) -> np.ndarray:
    """Points on the union's surface: Fibonacci points of each sphere lying in no other."""
    k = np.arange(_SEAM_SAMPLES) + 0.5
    z = 1.0 - 2.0 * k / _SEAM_SAMPLES
    phi = np.pi * (1.0 + np.sqrt(5.0)) * k
    unit = np.stack([np.sqrt(1.0 - z * z) * np.cos(phi), np.sqrt(1.0 - z * z) * np.sin(phi), z],
                    axis=1)
    points = (centres[:, None, :] + radii[:, None, None] * unit[None]).reshape(-1, 3)
    owner = np.repeat(np.arange(len(radii)), _SEAM_SAMPLES)
    return points[~_inside_any(points, centres, radii, skip=owner)]


def _inside_any(points, centres, radii, skip) -> np.ndarray:
    """Whether each point lies strictly inside a sphere other than its ``skip`` (an index, or
    one per point); |x − c|² < r² as one matrix product, (1 − 1e-9) r so that a point on its
    own sphere's surface counts as outside that sphere."""
    d2 = (points * points).sum(axis=1)[:, None] - 2.0 * points @ centres.T \
        + (centres * centres).sum(axis=1)[None, :]
    inside = d2 < (radii[None, :] * (1.0 - 1e-9)) ** 2
    inside[np.arange(len(points)), skip] = False
    return inside.any(axis=1)


class _Voxels:
    """The mesh's interior on a regular grid, its distance field and the candidate centres."""

    def __init__(self, mesh, resolution: int):
        from scipy import ndimage

        self.resolution = resolution
        low, high = mesh.bounds
        self.pitch = float((high - low).max()) / resolution
        margin = 3 * self.pitch + 0.1 * float((high - low).max())  # room for scaled-up spheres
        self.origin = low - margin + (0.5 + _JITTER) * self.pitch
        self.shape = tuple(int(v) for v in np.ceil((high - low + 2 * margin) / self.pitch))
        self.inside = _interior(mesh, self.origin, self.pitch, self.shape)
        if not self.inside.any():
            raise ConfigurationError("resolution", resolution, "enough voxels to resolve the "
                                     "mesh's thinnest part (the interior holds no voxel centre)")
        distance = ndimage.distance_transform_edt(self.inside, sampling=self.pitch)
        self.radius = np.where(self.inside, distance - 0.5 * self.pitch, 0.0)
        # The ridge of the distance field: where no neighbour is higher by more than 0.7 voxel.
        # Off the medial axis the field rises by about one voxel towards it (|∇d| = 1).
        neighbour_max = ndimage.maximum_filter(distance, size=3, mode="constant")
        ridge = self.inside & (neighbour_max - distance < 0.7 * self.pitch) & (self.radius > 0)
        if not ridge.any():  # a shape one voxel thick: every interior voxel is a candidate
            ridge = self.inside & (self.radius > 0)
        self.interior_points = self._centres(np.argwhere(self.inside))
        cells = np.argwhere(ridge)
        self.candidates = self._centres(cells)
        self.candidate_radius = self.radius[tuple(cells.T)]

    def _centres(self, cells) -> np.ndarray:
        return self.origin + cells * self.pitch

    def greedy_spheres(self, count: int):
        """``count`` candidate spheres, each covering the most interior voxels left uncovered."""
        from scipy.spatial import cKDTree

        tree = cKDTree(self.interior_points)
        members = tree.query_ball_point(self.candidates, self.candidate_radius)
        covered = np.zeros(len(self.interior_points), dtype=bool)
        # lazy greedy: a stored gain is an upper bound of the current one (coverage only grows)
        heap = [(-len(m), k) for k, m in enumerate(members)]
        heapq.heapify(heap)
        chosen = []
        while heap and len(chosen) < count:
            stale, k = heapq.heappop(heap)
            gain = int((~covered[members[k]]).sum())
            if gain == 0:
                continue
            if heap and gain < -heap[0][0]:
                heapq.heappush(heap, (-gain, k))
                continue
            chosen.append(k)
            covered[members[k]] = True
        if not chosen:
            k = int(np.argmax(self.candidate_radius))
            chosen = [k]
        return self.candidates[chosen].copy(), self.candidate_radius[chosen].copy()

    def best_scale(self, centres, radii) -> float:
        """The common radius factor in [0.9, 1.3] with the fewest voxels in the symmetric
        difference of the union and the interior (exact on the grid: a voxel is in the scaled
        union when min_i |x − c_i| / r_i ≤ s, so one sort gives every s)."""
        cells = np.indices(self.shape).reshape(3, -1).T
        points = self._centres(cells)
        ratio = np.full(len(points), np.inf)
        for c, r in zip(centres, radii, strict=True):  # N ≤ 50 passes over the grid
            np.minimum(ratio, np.linalg.norm(points - c, axis=1) / r, out=ratio)
        inside = self.inside.reshape(-1)
        scales = np.linspace(0.9, 1.3, 161)  # steps of 0.0025
        # symmetric difference(s) = outside voxels with ratio ≤ s + inside voxels with ratio > s
        outside_in = np.searchsorted(np.sort(ratio[~inside]), scales, side="right")
        inside_out = inside.sum() - np.searchsorted(np.sort(ratio[inside]), scales, side="right")
        return float(scales[np.argmin(outside_in + inside_out)])

    def refined_radii(self, centres, radii, rounds: int = _REFINE_ROUNDS) -> np.ndarray:
        """Each sphere's own radius factor in [0.7, 1.3], one sphere at a time with the others
        held (coordinate descent on the same symmetric difference; it never grows, so it
        converges): lets end spheres fill the tips and seam spheres shrink back."""
        points = self._centres(np.indices(self.shape).reshape(3, -1).T)
        inside = self.inside.reshape(-1)
        radii = radii.copy()
        distance = [np.linalg.norm(points - c, axis=1) for c in centres]
        cover = np.zeros(len(points), dtype=np.int32)
        for d, r in zip(distance, radii, strict=True):
            cover += d <= r
        factors = np.linspace(0.7, 1.3, 121)
        for _ in range(rounds):
            for i, d in enumerate(distance):
                free = cover - (d <= radii[i]) == 0  # voxels no other sphere covers
                d_in, d_out = np.sort(d[free & inside]), np.sort(d[free & ~inside])
                r = radii[i] * factors
                cost = np.searchsorted(d_out, r, side="right") + len(d_in) - np.searchsorted(
                    d_in, r, side="right")
                best = r[np.argmin(cost)]
                cover += (d <= best).astype(np.int32) - (d <= radii[i])
                radii[i] = best
        return radii


def _interior(mesh, origin, pitch, shape) -> np.ndarray:
    """Which voxel centres lie inside the closed mesh: for each z-column, the triangles it
    crosses (2-D barycentric test in x, y) and the crossing heights; a centre is inside when an
    odd number of crossings lies below it (Jordan curve theorem along the column)."""
    tri = np.asarray(mesh.triangles, dtype=float)  # (T, 3, 3)
    lo = np.ceil((tri[:, :, :2].min(axis=1) - origin[:2]) / pitch).astype(np.int64)
    hi = np.floor((tri[:, :, :2].max(axis=1) - origin[:2]) / pitch).astype(np.int64)
    lo = np.maximum(lo, 0)
    hi = np.minimum(hi, np.array(shape[:2]) - 1)
    nx = np.maximum(hi[:, 0] - lo[:, 0] + 1, 0)
    ny = np.maximum(hi[:, 1] - lo[:, 1] + 1, 0)
    per = nx * ny
    owner = np.repeat(np.arange(len(tri)), per)  # one row per (triangle, column) pair
    local = np.arange(per.sum()) - np.repeat(np.cumsum(per) - per, per)
    ix = lo[owner, 0] + local // np.maximum(ny[owner], 1)
    iy = lo[owner, 1] + local % np.maximum(ny[owner], 1)
    px = origin[0] + ix * pitch
    py = origin[1] + iy * pitch
    a, b, c = tri[owner, 0], tri[owner, 1], tri[owner, 2]

    def cross(u, v, x, y):  # z of (u − p) × (v − p)
        return (u[:, 0] - x) * (v[:, 1] - y) - (u[:, 1] - y) * (v[:, 0] - x)

    area = cross(b, c, a[:, 0], a[:, 1])  # twice the projected area (signed)
    l1 = cross(b, c, px, py)
    l2 = cross(c, a, px, py)
    l3 = area - l1 - l2
    hit = (area != 0.0) & (np.sign(l1) * np.sign(area) >= 0) & (np.sign(l2) * np.sign(area) >= 0) \
        & (np.sign(l3) * np.sign(area) >= 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = (l1 * a[:, 2] + l2 * b[:, 2] + l3 * c[:, 2]) / area
    ix, iy, z = ix[hit], iy[hit], z[hit]
    first_above = np.clip(np.ceil((z - origin[2]) / pitch).astype(np.int64), 0, shape[2])
    crossings = np.zeros((shape[0], shape[1], shape[2] + 1), dtype=np.int32)
    np.add.at(crossings, (ix, iy, first_above), 1)
    return (np.cumsum(crossings, axis=2)[:, :, : shape[2]] % 2) == 1


def _not_inside(centres, radii) -> np.ndarray:
    gap = np.linalg.norm(centres[:, None, :] - centres[None, :, :], axis=2)
    inside = gap + radii[:, None] <= radii[None, :] * (1.0 + 1e-9)
    np.fill_diagonal(inside, False)
    keep = np.ones(len(radii), dtype=bool)
    for k in np.argsort(radii):  # drop the smaller of a swallowed pair, smallest first
        if inside[k, keep].any():
            keep[k] = False
    return keep


def _checked_count(spheres) -> int:
    if isinstance(spheres, bool) or not isinstance(spheres, (int, np.integer)) \
            or not 1 <= spheres <= MAX_SPHERES:
        raise ConfigurationError("spheres", spheres, f"a whole number of spheres from 1 to "
                                 f"MAX_SPHERES = {MAX_SPHERES}")
    return int(spheres)


def _checked_resolution(resolution) -> int:
    if isinstance(resolution, bool) or not isinstance(resolution, (int, np.integer)) \
            or not 16 <= resolution <= 256:
        raise ConfigurationError("resolution", resolution, "a whole number of voxels along the "
                                 "mesh's longest side from 16 to 256")
    return int(resolution)


def _name_of(mesh_or_path) -> str:
    return Path(mesh_or_path).stem if isinstance(mesh_or_path, (str, Path)) else ""


def load_closed_mesh(mesh_or_path, scale: float = 1.0):
    """The mesh as a trimesh.Trimesh in m, closed, consistently wound and outward facing, or a
    ConfigurationError naming ``mesh`` and why. Shared by the clump fit and the bonded-body
    packings (granum.bonding.packing.inside_mesh)."""
    import trimesh

    scale = require_positive("scale", scale)
    if isinstance(mesh_or_path, (str, Path)):
        path = Path(mesh_or_path)
        if not path.is_file():
            raise ConfigurationError("mesh", str(path), "an existing STL or OBJ file")
        try:
            mesh = trimesh.load(str(path), force="mesh", process=True)
        except Exception as error:  # trimesh raises many kinds for a broken file
            raise ConfigurationError("mesh", str(path), f"a readable STL or OBJ file "
                                                        f"({type(error).__name__}: {error})") \
                from None
        label = str(path)
    elif isinstance(mesh_or_path, trimesh.Trimesh):
        mesh = mesh_or_path.copy()
        mesh.merge_vertices()
        label = "a trimesh.Trimesh"
    else:
        raise ConfigurationError("mesh", type(mesh_or_path).__name__,
                                 "a trimesh.Trimesh or the path of an STL/OBJ file")
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ConfigurationError("mesh", label, "a triangle mesh with faces")
    if scale != 1.0:
        mesh.apply_scale(scale)
    if not mesh.is_watertight:
        edges = np.bincount(mesh.edges_unique_inverse, minlength=len(mesh.edges_unique))
        open_edges = int((edges == 1).sum())
        shared = int((edges > 2).sum())
        raise ConfigurationError("mesh", label, "a closed (watertight) surface, every edge "
                                 f"shared by exactly two faces: {open_edges} edges border one "
                                 f"face only (holes), {shared} are shared by more than two "
                                 "(non-manifold)")
    if not mesh.is_winding_consistent:
        raise ConfigurationError("mesh", label, "a consistently wound (manifold, orientable) "
                                 "surface: neighbouring faces are wound in opposite senses")
    extent = float((mesh.bounds[1] - mesh.bounds[0]).max())
    if not extent > 0.0 or abs(float(mesh.volume)) <= 1e-9 * extent**3:
        raise ConfigurationError("mesh", label, f"a surface enclosing a volume (it encloses "
                                 f"{float(mesh.volume):.3g} m³)")
    if mesh.volume < 0.0:  # inside-out: the fit does not care, the volume's sign does
        mesh.invert()
    return mesh
