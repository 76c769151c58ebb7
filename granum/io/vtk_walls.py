"""Walls as VTK surfaces: a .vtu of triangles per frame and a .pvd time series.

Every wall kind is drawn at the pose it has at the frame's step, so a drum turns and a gate
slides in ParaView: planes are infinite and are drawn as the polygon where the plane cuts the
simulation domain (triangulated as a fan), so a box of planes draws as the box; cylinders are
triangulated lateral surfaces with ``resolution`` segments around the axis; mesh walls are their
own triangles. A moving wall's surface is its reference surface under the wall's current pose
``x → R x + o`` (the pose the stepper used for the step, published as ``wall.pose``).

Cell fields: ``wall`` (index in ``simulation.walls``: a box counts as its planes), ``force``
(N) and ``torque`` (N·m, about the wall's current centre) that the particles exert on the wall.
Field data: one array per wall named ``wall:<name>`` holding its ``wall`` index, ``<name>``
being the wall's label (``hopper``, a box's ``bin_floor``) or ``wall<index>_<kind>`` — the
names series.csv and summary.json use; ParaView lists them in its *Information* panel, and
*Threshold* on ``wall`` picks one wall out. Written with meshio.

Cost: the surfaces of walls that do not move are built once; a moving wall's are one (V, 3)
matrix product per frame (a moving plane is clipped again).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from ..errors import ConfigurationError
from ..walls import CylinderWall, MeshWall, PlaneWall
from .figures import wall_label
from .frames import FrameSeriesWriter


def plane_polygon(point, normal, lower, upper) -> np.ndarray:
    """Vertices (k, 3), in order around the polygon, of the plane clipped to the box."""
    lower = np.asarray(lower, dtype=float)
    upper = np.asarray(upper, dtype=float)
    normal = np.asarray(normal, dtype=float)
    corners = np.array(list(itertools.product(*zip(lower, upper, strict=True))))
    side = (corners - point) @ normal
    scale = float(np.max(upper - lower))
    tolerance = 1e-12 * scale
    points = [corners[i] for i in range(8) if abs(side[i]) <= tolerance]
    for i, j in itertools.combinations(range(8), 2):
        if np.count_nonzero(corners[i] != corners[j]) != 1:
            continue  # not an edge of the box
        if (side[i] < -tolerance and side[j] > tolerance) or (
                side[i] > tolerance and side[j] < -tolerance):
            t = side[i] / (side[i] - side[j])
            points.append(corners[i] + t * (corners[j] - corners[i]))
    if len(points) < 3:
        return np.zeros((0, 3))
    points = np.unique(np.round(np.array(points) / scale, 12), axis=0) * scale
    centre = points.mean(axis=0)
    u = np.cross(normal, [1.0, 0.0, 0.0])
    if np.linalg.norm(u) < 1e-6:
        u = np.cross(normal, [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    angle = np.arctan2((points - centre) @ v, (points - centre) @ u)
    return points[np.argsort(angle)]


def cylinder_surface(wall: CylinderWall, resolution: int) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and triangles of the lateral surface of a cylinder wall."""
    axis = wall.axis
    u = np.cross(axis, [1.0, 0.0, 0.0])
    if np.linalg.norm(u) < 1e-6:
        u = np.cross(axis, [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(axis, u)
    angles = 2.0 * math.pi * np.arange(resolution) / resolution
    ring = wall.radius * (np.cos(angles)[:, None] * u + np.sin(angles)[:, None] * v)
    bottom = wall.base + ring
    top = wall.base + wall.length * axis + ring
    vertices = np.vstack([bottom, top])
    k = np.arange(resolution)
    nxt = (k + 1) % resolution
    triangles = np.vstack([np.stack([k, nxt, resolution + k], axis=1),
                           np.stack([nxt, resolution + nxt, resolution + k], axis=1)])
    return vertices, triangles


def wall_pose(wall) -> tuple[np.ndarray, np.ndarray] | None:
    """The wall's current pose (R, o), or None for a wall that has not moved."""
    pose = getattr(wall, "pose", None)
    if pose is None:
        return None
    return np.asarray(pose[0], dtype=float), np.asarray(pose[1], dtype=float)


def fan(count: int) -> np.ndarray:
    """Triangles (count - 2, 3) of a convex polygon's fan from its first vertex."""
    k = np.arange(1, count - 1)
    return np.stack([np.zeros_like(k), k, k + 1], axis=1)


class WallVTK(FrameSeriesWriter):
    """Wall surfaces with their loads (``walls.pvd`` + ``walls/*.vtu``)."""

    type = "walls_vtk"
    summary = ("walls as VTK surfaces (planes clipped to the domain, triangulated cylinders, "
               "mesh walls) at their current pose, with force, torque and the walls' names, as "
               "a ParaView time series (walls.pvd)")
    prefix = "walls"
    parameter_docs = {**FrameSeriesWriter.parameter_docs,
                      "resolution": "segments around a cylinder's axis (≥ 3)"}

    def __init__(self, every: float | None = None, every_steps: int | None = None,
                 resolution: int = 48):
        super().__init__(every, every_steps)
        if int(resolution) != resolution or resolution < 3:
            raise ConfigurationError("walls_vtk.resolution", resolution, "a whole number ≥ 3")
        self.resolution = int(resolution)

    def arguments(self):
        out = super().arguments()
        if self.resolution != 48:
            out["resolution"] = self.resolution
        return out

    def start(self, simulation, directory, resume_step=None):
        super().start(simulation, directory, resume_step)
        self._walls = None

    def _reference(self, simulation):
        """Per wall: (vertices, triangles) in the reference pose (None for a plane, which is
        clipped at its current pose), cached until the walls change."""
        walls = list(simulation.walls)
        if self._walls is not None and len(self._walls) == len(walls) and all(
                a is b for a, b in zip(self._walls, walls, strict=True)):
            return self._surfaces
        self._walls = walls
        self._surfaces = []
        for wall in walls:
            if isinstance(wall, CylinderWall):
                self._surfaces.append(cylinder_surface(wall, self.resolution))
            elif isinstance(wall, MeshWall):
                self._surfaces.append((wall.mesh.vertices, wall.mesh.faces))
            else:
                self._surfaces.append(None)
        return self._surfaces

    def surface(self, simulation, index: int) -> tuple[np.ndarray, np.ndarray]:
        """Vertices (V, 3) and triangles (T, 3) of wall ``index`` at its current pose."""
        wall = simulation.walls[index]
        reference = self._reference(simulation)[index]
        pose = wall_pose(wall)
        if isinstance(wall, PlaneWall):
            point, normal = wall.point, wall.normal
            if pose is not None:
                point, normal = pose[0] @ point + pose[1], pose[0] @ normal
            domain = simulation.domain
            polygon = plane_polygon(point, normal, domain.lower, domain.upper)
            if len(polygon) < 3:
                return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
            return polygon, fan(len(polygon))
        if reference is None:  # a wall kind without a surface to draw
            return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
        vertices, triangles = reference
        if pose is not None:
            vertices = vertices @ pose[0].T + pose[1]
        return vertices, triangles

    def geometry(self, simulation):
        """Vertices, triangles and the wall index of each triangle, all walls together."""
        vertices, triangles, owner = [], [], []
        offset = 0
        for index in range(len(simulation.walls)):
            points, faces = self.surface(simulation, index)
            if len(faces) == 0:
                continue
            vertices.append(points)
            triangles.append(faces + offset)
            owner.append(np.full(len(faces), index, dtype=np.int64))
            offset += len(points)
        if not vertices:
            return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), np.zeros(0, np.int64)
        return (np.vstack(vertices), np.vstack(triangles).astype(np.int64),
                np.concatenate(owner))

    def mesh(self, simulation):
        import meshio

        vertices, triangles, owner = self.geometry(simulation)
        if len(triangles) == 0:
            return None  # no wall surface to draw
        force = np.array([w.force for w in simulation.walls]).reshape(-1, 3)
        torque = np.array([w.torque for w in simulation.walls]).reshape(-1, 3)
        names = {f"wall:{wall_label(index, wall)}": np.array([index], dtype=np.int64)
                 for index, wall in enumerate(simulation.walls)}
        return meshio.Mesh(vertices, [("triangle", triangles)],
                           cell_data={"wall": [owner], "force": [force[owner]],
                                      "torque": [torque[owner]]},
                           field_data=names)
