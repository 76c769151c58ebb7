"""A closed box of six inward-facing planes."""

from __future__ import annotations

import numpy as np

from ..errors import ConfigurationError
from .base import check_label
from .plane import PlaneWall

#: names of a box's planes in outputs, in ``box_walls`` order: ``<label>_<face>``
FACES = ("xmin", "xmax", "ymin", "ymax", "floor", "top")


def box_walls(lower, upper, material, open_top: bool = False,
              label: str | None = None) -> list[PlaneWall]:
    """Six planes bounding [lower, upper] with normals pointing inwards (five if ``open_top``),
    in the order x-, x+, y-, y+, z- (the floor), z+.

    ``label``: the planes are labelled ``<label>_xmin``, ``_xmax``, ``_ymin``, ``_ymax``,
    ``_floor`` and ``_top`` (:data:`FACES`) for outputs; each keeps ``box_label = label``."""
    lower = np.asarray(lower, dtype=np.float64)
    upper = np.asarray(upper, dtype=np.float64)
    if lower.shape != (3,) or upper.shape != (3,) or not np.all(upper > lower):
        raise ConfigurationError("box.upper", upper.tolist(),
                                 f"three numbers each greater than lower = {lower.tolist()}")
    check_label("box.label", label)
    walls = []
    for axis in range(3):
        normal = np.zeros(3)
        normal[axis] = 1.0
        for side, point in ((0, lower), (1, upper)):
            if open_top and axis == 2 and side == 1:
                continue
            face = FACES[2 * axis + side]
            wall = PlaneWall(point, normal if side == 0 else -normal, material,
                             label=None if label is None else f"{label}_{face}")
            wall.box_label = label
            walls.append(wall)
    return walls
