"""Triangle-mesh walls: from STL/OBJ files (read with trimesh) or from generated parts.

A :class:`MeshWall` is a wall like a plane or a cylinder (one material, one motion, one load),
made of triangles. Contact is with the closest point of each triangle (face, edge or vertex),
two-sided, with one contact per touching feature where neighbouring triangles meet (the rule is
in :mod:`granum.kernels.mesh`). Triangles are binned in a cell grid so a particle only looks
at the triangles near it.

Checks on construction (:meth:`TriangleMesh.check`): vertices must be finite and faces must
index them; degenerate triangles (zero area) and duplicated faces are refused with their ids
unless ``repair=True`` drops them (with a warning); an inconsistent winding (neighbouring faces
with opposite orientation) is reported with a warning — contact is two-sided, so forces do not
depend on it — and ``repair=True`` fixes it.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from ..errors import ConfigurationError, GeometryError
from ..kernels.codes import WALL_MESH
from ..recording import keeps_arguments
from .base import Wall, point


class MeshWarning(UserWarning):
    """A mesh was accepted but has a defect (winding, repaired triangles)."""


class TriangleMesh:
    """Vertices (V, 3) in m and faces (F, 3) of vertex indices; ``source`` says what made the
    mesh (a part of :mod:`granum.walls.parts` or a file read by :func:`read_mesh`; None for
    arrays and transformed meshes, which a case file cannot name)."""

    def __init__(self, vertices, faces):
        vertices = np.asarray(vertices, dtype=np.float64)
        faces = np.asarray(faces)
        if vertices.ndim != 2 or vertices.shape[1] != 3:
            raise GeometryError(f"mesh vertices have shape {vertices.shape}, expected (V, 3)")
        if faces.ndim != 2 or faces.shape[1] != 3 or faces.shape[0] == 0:
            raise GeometryError(f"mesh faces have shape {faces.shape}, expected (F, 3), F ≥ 1")
        if not np.issubdtype(faces.dtype, np.integer):
            if not np.all(np.mod(faces, 1) == 0):
                raise GeometryError("mesh faces must hold whole vertex indices")
        self.vertices = np.ascontiguousarray(vertices)
        self.faces = np.ascontiguousarray(faces, dtype=np.int64)
        self.source: dict | None = None

    @property
    def triangles(self) -> np.ndarray:
        """(F, 3, 3) corner coordinates."""
        return self.vertices[self.faces]

    def __len__(self):
        return self.faces.shape[0]

    def transformed(self, rotation=None, offset=(0.0, 0.0, 0.0), scale=1.0) -> TriangleMesh:
        """x → rotation · (scale x) + offset."""
        rotation = np.eye(3) if rotation is None else np.asarray(rotation, dtype=np.float64)
        vertices = (scale * self.vertices) @ rotation.T + np.asarray(offset, dtype=np.float64)
        return TriangleMesh(vertices, self.faces)

    def merged(self, *others: TriangleMesh) -> TriangleMesh:
        vertices = [self.vertices]
        faces = [self.faces]
        count = len(self.vertices)
        for other in others:
            vertices.append(other.vertices)
            faces.append(other.faces + count)
            count += len(other.vertices)
        return TriangleMesh(np.concatenate(vertices), np.concatenate(faces)).welded()

    def welded(self, tolerance: float = 1e-9) -> TriangleMesh:
        """Merge vertices closer than ``tolerance`` × the bounding-box diagonal."""
        span = float(np.linalg.norm(np.ptp(self.vertices, axis=0))) or 1.0
        keys = np.round(self.vertices / (tolerance * span)).astype(np.int64)
        _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
        return TriangleMesh(self.vertices[first], inverse.reshape(-1)[self.faces])

    def areas(self) -> np.ndarray:
        t = self.triangles
        return 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)

    def centroid(self) -> np.ndarray:
        """Area-weighted centroid of the surface (m)."""
        areas = self.areas()
        centres = self.triangles.mean(axis=1)
        if areas.sum() == 0:
            return centres.mean(axis=0)
        return (areas[:, None] * centres).sum(axis=0) / areas.sum()

    def check(self) -> dict:
        """Defects: ``degenerate`` and ``duplicate`` face ids, ``inconsistent`` (winding) and
        ``bad`` (non-finite vertices or out-of-range faces) — see the module docstring."""
        report = {"bad": [], "degenerate": [], "duplicate": [], "inconsistent": False}
        if not np.all(np.isfinite(self.vertices)):
            rows = np.flatnonzero(~np.all(np.isfinite(self.vertices), axis=1))
            report["bad"].append(f"non-finite vertices {rows[:10].tolist()}")
        out = np.flatnonzero(np.any((self.faces < 0) | (self.faces >= len(self.vertices)), axis=1))
        if out.size:
            report["bad"].append(f"faces {out[:10].tolist()} index missing vertices "
                                 f"(there are {len(self.vertices)})")
        if report["bad"]:
            return report
        span = float(np.linalg.norm(np.ptp(self.vertices, axis=0))) or 1.0
        areas = self.areas()
        repeated = ((self.faces[:, 0] == self.faces[:, 1]) | (self.faces[:, 1] == self.faces[:, 2])
                    | (self.faces[:, 0] == self.faces[:, 2]))
        report["degenerate"] = np.flatnonzero(repeated | (areas <= 1e-12 * span * span)).tolist()
        ordered = np.sort(self.faces, axis=1)
        _, first, counts = np.unique(ordered, axis=0, return_index=True, return_counts=True)
        unique_rows = np.zeros(len(self.faces), dtype=bool)
        unique_rows[first] = True
        report["duplicate"] = np.flatnonzero(~unique_rows).tolist()
        # winding: an interior edge used twice in the same direction
        edges = np.concatenate([self.faces[:, [0, 1]], self.faces[:, [1, 2]],
                                self.faces[:, [2, 0]]])
        _, directed = np.unique(edges, axis=0, return_counts=True)
        report["inconsistent"] = bool(np.any(directed > 1))
        return report

    def repaired(self, report: dict | None = None) -> TriangleMesh:
        """A copy without degenerate or duplicated faces and with a consistent winding."""
        report = report or self.check()
        drop = np.zeros(len(self.faces), dtype=bool)
        drop[report["degenerate"]] = True
        drop[report["duplicate"]] = True
        mesh = TriangleMesh(self.vertices, self.faces[~drop])
        if mesh.check()["inconsistent"]:
            mesh = TriangleMesh(mesh.vertices, _consistent_winding(mesh.faces))
        return mesh


def _consistent_winding(faces: np.ndarray) -> np.ndarray:
    """Flip faces so that neighbours traverse each shared edge in opposite directions
    (breadth-first over edge-connected faces; each connected piece keeps its first face's
    orientation)."""
    faces = faces.copy()
    by_edge: dict[tuple[int, int], list[int]] = {}
    for f, (a, b, c) in enumerate(faces.tolist()):
        for u, v in ((a, b), (b, c), (c, a)):
            by_edge.setdefault((min(u, v), max(u, v)), []).append(f)
    done = np.zeros(len(faces), dtype=bool)
    for seed in range(len(faces)):
        if done[seed]:
            continue
        done[seed] = True
        queue = [seed]
        while queue:
            f = queue.pop()
            a, b, c = faces[f].tolist()
            for u, v in ((a, b), (b, c), (c, a)):
                for g in by_edge[(min(u, v), max(u, v))]:
                    if done[g]:
                        continue
                    x, y, z = faces[g].tolist()
                    if (u, v) in ((x, y), (y, z), (z, x)):  # same direction: flip g
                        faces[g] = faces[g][::-1]
                    done[g] = True
                    queue.append(g)
    return faces


def _as_mesh(mesh) -> TriangleMesh:
    if isinstance(mesh, TriangleMesh):
        return mesh
    if isinstance(mesh, tuple) and len(mesh) == 2:
        return TriangleMesh(*mesh)
    if hasattr(mesh, "vertices") and hasattr(mesh, "faces"):  # trimesh.Trimesh
        return TriangleMesh(np.asarray(mesh.vertices), np.asarray(mesh.faces))
    raise ConfigurationError("mesh", type(mesh).__name__,
                             "a TriangleMesh, a trimesh.Trimesh or (vertices, faces)")


def _binary_stl_defect(path: Path) -> str | None:
    """Why an .stl file cannot be a whole binary STL, or None (an ASCII STL, or a binary one of
    the right length). A binary STL is an 80-byte header, a triangle count (uint32) and 50
    bytes per triangle, so its length is known; trimesh reports a truncated file as a failed
    text decoding ("No module named 'charset_normalizer'")."""
    if path.suffix.lower() != ".stl":
        return None
    size = path.stat().st_size
    with path.open("rb") as file:
        head = file.read(1024)
    if head.lstrip().startswith(b"solid") and (b"facet" in head or b"endsolid" in head):
        return None  # ASCII
    if size < 84:
        return (f"{size} bytes is shorter than the 84-byte header of a binary STL (and it is "
                "not an ASCII STL)")
    count = int.from_bytes(head[80:84], "little")
    expected = 84 + 50 * count
    if size != expected:
        return (f"a binary STL whose header announces {count} triangles ({expected} bytes) but "
                f"the file has {size} bytes: it is truncated or damaged")
    return None


def read_mesh(path, scale: float = 1.0) -> TriangleMesh:
    """Read an STL, OBJ (or any format trimesh reads) file; ``scale`` converts its units to m
    (``scale=1e-3`` for millimetres). Vertices are merged (trimesh ``process=True``)."""
    path = Path(path)
    if path.is_dir():
        raise GeometryError(f"cannot read mesh file {str(path)!r}: it is a folder, not a file")
    if not path.is_file():
        raise GeometryError(f"cannot read mesh file {str(path)!r}: no such file")
    defect = _binary_stl_defect(path)
    if defect:
        raise GeometryError(f"cannot read mesh file {str(path)!r}: {defect}")
    try:
        import trimesh

        # read as written (process=False) so that non-finite vertices are seen, not dropped
        loaded = trimesh.load(str(path), force="mesh", process=False)
    except Exception as error:  # trimesh raises many kinds for a broken file
        raise GeometryError(f"cannot read mesh file {str(path)!r}: {error}") from error
    if not hasattr(loaded, "faces") or len(loaded.faces) == 0:
        raise GeometryError(f"cannot read mesh file {str(path)!r}: it holds no triangles")
    vertices = np.asarray(loaded.vertices, dtype=np.float64)
    bad = np.flatnonzero(~np.all(np.isfinite(vertices), axis=1))
    if bad.size:
        raise GeometryError(f"cannot read mesh file {str(path)!r}: {bad.size} vertices have "
                            f"non-finite coordinates (NaN or inf), e.g. vertex {int(bad[0])} "
                            f"at {vertices[bad[0]].tolist()}")
    loaded = trimesh.Trimesh(vertices=vertices, faces=np.asarray(loaded.faces),
                             process=True)  # merge duplicated vertices, as before
    mesh = _as_mesh(loaded).transformed(scale=float(scale))
    mesh.source = {"file": str(path), "scale": scale}
    return mesh


class MeshWall(Wall):
    """A wall made of triangles.

    Parameters
    ----------
    mesh: a :class:`TriangleMesh` (e.g. from :mod:`granum.walls.parts`), a ``trimesh.Trimesh``
        or ``(vertices, faces)``; coordinates in m.
    material: the wall's :class:`granum.Material`.
    motion: a :mod:`granum.walls.motion` motion (None: fixed).
    center: reference point of the wall (m): torque is reported about it and rotations of a
        kinematics row refer to it (default: the surface's area centroid).
    torque_point: the point (m, moving with the wall) about which ``history`` reports torque
        (default ``center``): a point on an auger's axis, a tool's hitch point.
    repair: drop degenerate and duplicated triangles and fix the winding instead of refusing.
    label: a name for output and messages.
    """

    kind = WALL_MESH
    name = "mesh"

    @keeps_arguments
    def __init__(self, mesh, material, motion=None, center=None, torque_point=None,
                 repair: bool = False, label: str | None = None):
        mesh = _as_mesh(mesh)
        # what made the mesh (a part or a file), kept through a repair: the case form
        self.source = mesh.source
        report = mesh.check()
        if report["bad"]:
            raise GeometryError("mesh refused: " + "; ".join(report["bad"]))
        problems = []
        if report["degenerate"]:
            problems.append(f"{len(report['degenerate'])} degenerate (zero-area) triangles, ids "
                            f"{report['degenerate'][:10]}")
        if report["duplicate"]:
            problems.append(f"{len(report['duplicate'])} duplicated triangles, ids "
                            f"{report['duplicate'][:10]}")
        if problems and not repair:
            raise GeometryError("mesh refused: " + "; ".join(problems)
                                + " — pass repair=True to drop them")
        if len(set(report["degenerate"]) | set(report["duplicate"])) == len(mesh):
            raise GeometryError(f"mesh refused: all {len(mesh)} triangles are degenerate "
                                "(zero area) or duplicated, so repair=True would leave none; "
                                "check the file's contents and its scale")
        if repair and (problems or report["inconsistent"]):
            mesh = mesh.repaired(report)
            warnings.warn(f"mesh repaired: {'; '.join(problems) or 'winding fixed'}",
                          MeshWarning, stacklevel=2)
        elif report["inconsistent"]:
            warnings.warn("mesh has inconsistent normals (neighbouring triangles wound "
                          "oppositely); contact is two-sided so forces are unaffected, but pass "
                          "repair=True to fix the winding for output", MeshWarning, stacklevel=2)
        self.mesh = mesh
        centre = mesh.centroid() if center is None else point("mesh.center", center)
        super().__init__(material, centre, label)
        self.torque_point = (self.center.copy() if torque_point is None
                             else point("mesh.torque_point", torque_point))
        if motion is not None:
            self.motion = motion

    @classmethod
    def from_file(cls, path, material, scale: float = 1.0, **options) -> MeshWall:
        """A mesh wall from an STL/OBJ file (see :func:`read_mesh`); options as the class."""
        return cls(read_mesh(path, scale), material, **options)

    from_stl = from_file
    from_obj = from_file

    @property
    def triangles(self) -> np.ndarray:
        """(F, 3, 3) corners in the reference pose."""
        return self.mesh.triangles

    def _fill_geometry(self, row):
        row[:] = 0.0

    def reference_points(self) -> np.ndarray:
        """Corners of the reference bounding box (displacement bounds)."""
        lo = self.mesh.vertices.min(axis=0)
        hi = self.mesh.vertices.max(axis=0)
        return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                         for z in (lo[2], hi[2])])

    def __repr__(self):
        return f"MeshWall({len(self.mesh)} triangles{', ' + self.label if self.label else ''})"
