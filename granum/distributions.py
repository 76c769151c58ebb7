"""Particle size distributions (of radius, m), sampled with a seeded numpy Generator."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .errors import ConfigurationError, UnknownNameError, pop_kind, require_positive


class Distribution:
    name = ""
    parameter_units: ClassVar[dict[str, str]] = {}

    def sample(self, rng: np.random.Generator, count: int) -> np.ndarray:
        raise NotImplementedError

    @property
    def largest(self) -> float:
        raise NotImplementedError

    @property
    def smallest(self) -> float:
        raise NotImplementedError

    def to_dict(self) -> dict:
        return {"type": self.name, **self.__dict__}


@dataclass(frozen=True)
class Constant(Distribution):
    """Every particle the same: ``value`` (m)."""

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "value": "m, > 0",
    }

    value: float
    name = "constant"

    def __post_init__(self):
        require_positive("radius.value", self.value, "m")

    def sample(self, rng, count):
        return np.full(count, float(self.value))

    largest = property(lambda self: float(self.value))
    smallest = property(lambda self: float(self.value))


@dataclass(frozen=True)
class Uniform(Distribution):
    """Uniform in [low, high] (m)."""

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "low": "m, > 0; smallest radius",
        "high": "m, ≥ low; largest radius",
    }

    low: float
    high: float
    name = "uniform"

    def __post_init__(self):
        require_positive("radius.low", self.low, "m")
        require_positive("radius.high", self.high, "m")
        if self.high < self.low:
            raise ConfigurationError("radius.high", self.high, f"≥ low = {self.low}")

    def sample(self, rng, count):
        return rng.uniform(self.low, self.high, count)

    largest = property(lambda self: float(self.high))
    smallest = property(lambda self: float(self.low))


@dataclass(frozen=True)
class Normal(Distribution):
    """Normal with ``mean`` and ``std`` (m), truncated to mean ± ``clip`` std and to > 0."""

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "mean": "m, > 0; mean radius",
        "std": "m, ≥ 0; standard deviation of the radius",
        "clip": "dimensionless, > 0; truncation at mean ± clip × std (and mean - clip × std > 0)",
    }

    mean: float
    std: float
    clip: float = 3.0
    name = "normal"

    def __post_init__(self):
        require_positive("radius.mean", self.mean, "m")
        if not float(self.std) >= 0.0:
            raise ConfigurationError("radius.std", self.std, "a number ≥ 0 m")
        require_positive("radius.clip", self.clip)
        if self.mean - self.clip * self.std <= 0.0:
            raise ConfigurationError("radius.std", self.std,
                                     f"< mean / clip = {self.mean / self.clip} m so radii stay > 0")

    def sample(self, rng, count):
        values = rng.normal(self.mean, self.std, count)
        return np.clip(values, self.smallest, self.largest)

    largest = property(lambda self: float(self.mean + self.clip * self.std))
    smallest = property(lambda self: float(self.mean - self.clip * self.std))


@dataclass(frozen=True)
class LogNormal(Distribution):
    """Log-normal: ln(radius) normal with ``median`` (m) and log-std ``sigma``, truncated at
    ± ``clip`` sigma."""

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "median": "m, > 0; median radius",
        "sigma": "dimensionless, ≥ 0; standard deviation of ln(radius)",
        "clip": "dimensionless, > 0; truncation at ± clip × sigma in ln(radius)",
    }

    median: float
    sigma: float
    clip: float = 3.0
    name = "lognormal"

    def __post_init__(self):
        require_positive("radius.median", self.median, "m")
        if not float(self.sigma) >= 0.0:
            raise ConfigurationError("radius.sigma", self.sigma, "a number ≥ 0")
        require_positive("radius.clip", self.clip)

    def sample(self, rng, count):
        values = self.median * np.exp(rng.normal(0.0, self.sigma, count))
        return np.clip(values, self.smallest, self.largest)

    largest = property(lambda self: float(self.median * np.exp(self.clip * self.sigma)))
    smallest = property(lambda self: float(self.median * np.exp(-self.clip * self.sigma)))


@dataclass(frozen=True)
class Discrete(Distribution):
    """A few sizes ``values`` (m) drawn with relative ``weights`` (by number)."""

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "values": "m, each > 0; the radii",
        "weights": "dimensionless, each ≥ 0, not all 0; relative frequency by number; null: equal",
    }

    values: tuple
    weights: tuple | None = None
    name = "discrete"

    def __post_init__(self):
        values = tuple(float(v) for v in self.values)
        if not values:
            raise ConfigurationError("radius.values", self.values, "at least one radius")
        for index, v in enumerate(values):
            require_positive(f"radius.values[{index}]", v, "m")
        object.__setattr__(self, "values", values)
        if self.weights is not None:
            weights = tuple(float(w) for w in self.weights)
            if len(weights) != len(values) or min(weights) < 0 or sum(weights) <= 0:
                raise ConfigurationError("radius.weights", self.weights,
                                         f"{len(values)} non-negative numbers, not all zero")
            object.__setattr__(self, "weights", weights)

    def sample(self, rng, count):
        p = None if self.weights is None else np.asarray(self.weights) / sum(self.weights)
        return rng.choice(np.asarray(self.values), size=count, p=p)

    largest = property(lambda self: max(self.values))
    smallest = property(lambda self: min(self.values))


_DISTRIBUTIONS = {cls.name: cls for cls in (Constant, Uniform, Normal, LogNormal, Discrete)}


def make_distribution(spec) -> Distribution:
    """A distribution from an instance, a number (constant) or ``{"type": name, ...}`` (also
    spelt ``{"distribution": name, ...}``)."""
    if isinstance(spec, Distribution):
        return spec
    if isinstance(spec, (int, float)):
        return Constant(float(spec))
    if isinstance(spec, dict):
        params = dict(spec)
        name = pop_kind(params, "distribution", "radius")
        if name not in _DISTRIBUTIONS:
            raise UnknownNameError("size distribution", str(name), _DISTRIBUTIONS)
        return _DISTRIBUTIONS[name](**params)
    raise ConfigurationError("radius", spec, "a number (m), a distribution or a mapping")
