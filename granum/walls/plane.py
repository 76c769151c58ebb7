"""Infinite planar wall."""

from __future__ import annotations

from ..kernels.codes import WALL_PLANE
from .base import Wall, point, unit_vector


class PlaneWall(Wall):
    """An infinite plane through ``point`` with unit ``normal`` pointing to the particle side.

    One-sided: a sphere whose centre is more than a radius behind the plane does not touch it.
    ``label``: a name for outputs (:class:`granum.walls.base.Wall`).
    """

    kind = WALL_PLANE
    name = "plane"

    def __init__(self, point_on_plane, normal, material, label: str | None = None):
        self.point = point("plane.point", point_on_plane)
        self.normal = unit_vector("plane.normal", normal)
        super().__init__(material, self.point, label)

    def _fill_geometry(self, row):
        row[0:3] = self.point
        row[3:6] = self.normal

    def __repr__(self):
        return f"PlaneWall(point={self.point.tolist()}, normal={self.normal.tolist()})"
