"""Regions for factories, outlets and measurements: an axis-aligned box or a cylinder."""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConfigurationError, require_positive
from ..kernels.placement import REGION_BOX, REGION_CYLINDER
from ..recording import keeps_arguments


def _vector(key, value):
    v = np.asarray(value, dtype=np.float64).reshape(-1)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ConfigurationError(key, value, "three finite numbers (m)")
    return v


class Region:
    kind = -1
    name = ""

    def contains(self, points) -> np.ndarray:
        raise NotImplementedError

    @property
    def volume(self) -> float:
        raise NotImplementedError

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def row(self) -> np.ndarray:
        raise NotImplementedError

    def boundary_points(self, spacing: float) -> np.ndarray:
        """Points on the region's surface at about ``spacing`` (overlap checks)."""
        raise NotImplementedError

    def sample(self, rng: np.random.Generator, count: int) -> np.ndarray:
        """Uniform random points inside (measurements)."""
        raise NotImplementedError


class BoxRegion(Region):
    """The box [lower, upper] (m)."""

    kind = REGION_BOX
    name = "box"

    @keeps_arguments
    def __init__(self, lower, upper):
        self.lower = _vector("region.lower", lower)
        self.upper = _vector("region.upper", upper)
        if not np.all(self.upper > self.lower):
            raise ConfigurationError("region.upper", self.upper.tolist(),
                                     f"each > lower = {self.lower.tolist()}")

    def contains(self, points):
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        return np.all((points >= self.lower) & (points <= self.upper), axis=1)

    @property
    def volume(self):
        return float(np.prod(self.upper - self.lower))

    def bounds(self):
        return self.lower.copy(), self.upper.copy()

    def row(self):
        return np.concatenate([self.lower, self.upper])

    def boundary_points(self, spacing):
        axes = [np.linspace(lo, hi, max(2, int(math.ceil((hi - lo) / spacing)) + 1))
                for lo, hi in zip(self.lower, self.upper, strict=True)]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        on_face = np.any(np.isclose(grid, self.lower) | np.isclose(grid, self.upper), axis=1)
        return grid[on_face]

    def sample(self, rng, count):
        return rng.uniform(self.lower, self.upper, size=(count, 3))

    def __repr__(self):
        return f"BoxRegion({self.lower.tolist()}, {self.upper.tolist()})"


class CylinderRegion(Region):
    """The solid cylinder of ``radius`` around the axis from ``base`` along ``axis`` over
    ``height`` (m)."""

    kind = REGION_CYLINDER
    name = "cylinder"

    @keeps_arguments
    def __init__(self, base, axis, radius, height):
        self.base = _vector("region.base", base)
        axis = _vector("region.axis", axis)
        if np.linalg.norm(axis) == 0:
            raise ConfigurationError("region.axis", axis.tolist(), "a non-zero vector")
        self.axis = axis / np.linalg.norm(axis)
        self.radius = require_positive("region.radius", radius, "m")
        self.height = require_positive("region.height", height, "m")
        helper = np.array([1.0, 0, 0]) if abs(self.axis[0]) < 0.9 else np.array([0, 1.0, 0])
        self._u = np.cross(self.axis, helper)
        self._u /= np.linalg.norm(self._u)
        self._v = np.cross(self.axis, self._u)

    def _coordinates(self, points):
        d = np.asarray(points, dtype=np.float64).reshape(-1, 3) - self.base
        h = d @ self.axis
        rho = np.linalg.norm(d - h[:, None] * self.axis, axis=1)
        return h, rho

    def contains(self, points):
        h, rho = self._coordinates(points)
        return (h >= 0) & (h <= self.height) & (rho <= self.radius)

    @property
    def volume(self):
        return math.pi * self.radius ** 2 * self.height

    def bounds(self):
        top = self.base + self.height * self.axis
        extent = self.radius * np.sqrt(np.maximum(1.0 - self.axis ** 2, 0.0))
        return np.minimum(self.base, top) - extent, np.maximum(self.base, top) + extent

    def row(self):
        return np.concatenate([self.base, self.axis, [self.radius, self.height], self._u,
                               self._v])

    def boundary_points(self, spacing):
        n_phi = max(8, int(math.ceil(2 * math.pi * self.radius / spacing)))
        n_h = max(2, int(math.ceil(self.height / spacing)) + 1)
        n_r = max(2, int(math.ceil(self.radius / spacing)) + 1)
        phi = 2 * math.pi * np.arange(n_phi) / n_phi
        ring = np.cos(phi)[:, None] * self._u + np.sin(phi)[:, None] * self._v
        side = (self.base + np.linspace(0, self.height, n_h)[:, None, None] * self.axis
                + self.radius * ring[None]).reshape(-1, 3)
        radii = np.linspace(0, self.radius, n_r)
        disc = (radii[:, None, None] * ring[None]).reshape(-1, 3)
        ends = np.concatenate([self.base + disc, self.base + self.height * self.axis + disc])
        return np.concatenate([side, ends])

    def sample(self, rng, count):
        rho = self.radius * np.sqrt(rng.random(count))
        phi = 2 * math.pi * rng.random(count)
        h = self.height * rng.random(count)
        return (self.base + h[:, None] * self.axis + (rho * np.cos(phi))[:, None] * self._u
                + (rho * np.sin(phi))[:, None] * self._v)

    def __repr__(self):
        return (f"CylinderRegion(base={self.base.tolist()}, axis={self.axis.tolist()}, "
                f"radius={self.radius}, height={self.height})")


def make_region(spec) -> Region:
    """A region from an instance or a mapping ``{"type": "box"|"cylinder", ...}`` (also spelt
    ``{"region": ...}``)."""
    if isinstance(spec, Region):
        return spec
    if isinstance(spec, dict):
        params = dict(spec)
        from ..errors import pop_kind

        name = pop_kind(params, "region", "region")
        if name == "box":
            return BoxRegion(**params)
        if name == "cylinder":
            return CylinderRegion(**params)
        raise ConfigurationError("region", name, "'box' or 'cylinder'")
    raise ConfigurationError("region", spec, "a BoxRegion, a CylinderRegion or a mapping")
