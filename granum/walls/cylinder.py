"""Finite cylindrical wall (inner or outer lateral surface)."""

from __future__ import annotations

from ..errors import ConfigurationError, require_positive
from ..kernels.codes import WALL_CYLINDER
from .base import Wall, point, unit_vector


class CylinderWall(Wall):
    """Lateral surface of a cylinder of ``radius`` around the axis through ``base`` along
    ``axis``, from ``base`` to ``base + length·axis``.

    ``inner=True``: particles are inside (a container, a drum); ``inner=False``: outside
    (a shaft, a post). The rims are not contact features; close the ends with planes.
    ``label``: a name for outputs (:class:`granum.walls.base.Wall`).
    """

    kind = WALL_CYLINDER
    name = "cylinder"

    def __init__(self, base, axis, radius, length, material, inner=True,
                 label: str | None = None):
        self.base = point("cylinder.base", base)
        self.axis = unit_vector("cylinder.axis", axis)
        self.radius = require_positive("cylinder.radius", radius, "m")
        self.length = require_positive("cylinder.length", length, "m")
        if not isinstance(inner, bool):
            raise ConfigurationError("cylinder.inner", inner, "true or false")
        self.inner = inner
        super().__init__(material, self.base + 0.5 * self.length * self.axis, label)

    def _fill_geometry(self, row):
        row[0:3] = self.base
        row[3:6] = self.axis
        row[6] = self.radius
        row[7] = 0.0
        row[8] = self.length
        row[9] = 1.0 if self.inner else -1.0

    def __repr__(self):
        return (f"CylinderWall(base={self.base.tolist()}, axis={self.axis.tolist()}, "
                f"radius={self.radius}, length={self.length}, inner={self.inner})")
