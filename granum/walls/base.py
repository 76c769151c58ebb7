"""What every analytic wall has: a material, a reference point for torque, its load."""

from __future__ import annotations

import re

import numpy as np

from ..errors import ConfigurationError
from ..kernels.codes import WALL_GEOMETRY_WIDTH
from ..materials import Material
from .history import WallHistory


def unit_vector(key: str, value) -> np.ndarray:
    vector = np.asarray(value, dtype=np.float64).reshape(-1)
    if vector.shape != (3,) or not np.all(np.isfinite(vector)):
        raise ConfigurationError(key, value, "three finite numbers")
    length = float(np.linalg.norm(vector))
    if length == 0.0:
        raise ConfigurationError(key, value, "a non-zero vector")
    return vector / length


# A label names series.csv columns and summary.json keys (``<label>_force_x``), so it must be
# an identifier: letters, digits and underscores, not starting with a digit.
_LABEL = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def check_label(key: str, label) -> str | None:
    """``label`` (None or an identifier-like name), else a ConfigurationError naming ``key``."""
    if label is None:
        return None
    if not isinstance(label, str) or not _LABEL.fullmatch(label):
        raise ConfigurationError(key, label, "None or a name of letters, digits and '_' that "
                                 "does not start with a digit (it names series.csv columns, "
                                 "e.g. hopper_force_z)")
    return label


def point(key: str, value) -> np.ndarray:
    vector = np.asarray(value, dtype=np.float64).reshape(-1)
    if vector.shape != (3,) or not np.all(np.isfinite(vector)):
        raise ConfigurationError(key, value, "three finite numbers (m)")
    return vector


class Wall:
    """Base of walls. After a run step, ``force`` (N) is the total contact force the
    particles exert on the wall and ``torque`` (N·m) its moment about ``center``.

    ``motion`` (None or a :mod:`granum.walls.motion` motion) moves the wall; without one,
    ``velocity`` and ``angular_velocity`` (about ``center``) are a surface velocity that moves
    nothing (a belt). ``history`` records time, force, torque about ``torque_point`` and power
    (:class:`granum.walls.history.WallHistory`).

    ``label`` (None or an identifier-like name) names the wall in outputs: series.csv columns
    and summary.json keys ``<label>_force_x`` ..., the ``label`` of walls.pvd and contacts.pvd
    (:meth:`output_name`); an unlabelled wall is ``wall<index>_<kind>``."""

    kind: int = -1
    name: str = ""

    def __init__(self, material: Material, center, label: str | None = None):
        if not isinstance(material, Material):
            raise ConfigurationError(f"{self.name}.material", material, "a granum.Material")
        self.label = check_label(f"{self.name}.label", label)
        self.material = material
        self.center = point(f"{self.name}.center", center)
        self.velocity = np.zeros(3)
        self.angular_velocity = np.zeros(3)
        self.force = np.zeros(3)
        self.torque = np.zeros(3)
        # prescribed motion (granum.walls.motion) and the recorded load history
        self.motion = None
        self.torque_point = self.center.copy()
        self.history = WallHistory()

    def key(self, index: int) -> str:
        """How messages name this wall: the case-file entry it was built from (``walls[1]``;
        a box's planes share their entry), else ``walls[index]`` of ``simulation.walls``."""
        return getattr(self, "case_key", None) or f"walls[{index}]"

    def output_name(self, index: int) -> str:
        """How outputs name this wall, ``index`` its place in ``simulation.walls``: its label,
        else ``wall<index>_<kind>`` (``wall0_plane``)."""
        return self.label or f"wall{index}_{self.name or 'wall'}"

    def reference_points(self):
        """Points whose displacement bounds the wall's (None: use the domain's corners)."""
        return None

    def geometry_row(self) -> np.ndarray:
        row = np.zeros(WALL_GEOMETRY_WIDTH)
        self._fill_geometry(row)
        return row

    def _fill_geometry(self, row: np.ndarray) -> None:
        raise NotImplementedError
