"""The small typed error hierarchy of granum.

Every error names the offending key or argument, the value given and what is allowed, so a user
can fix a case without reading the source.
"""

from __future__ import annotations


class GranumError(Exception):
    """Base class of every error granum raises on purpose."""


class ConfigurationError(GranumError, ValueError):
    """A parameter is missing, of the wrong type or outside its allowed range.

    ``key`` is the argument or case-file key path (``materials[0].poisson_ratio``).
    """

    def __init__(self, key: str, value, allowed: str, hint: str = ""):
        self.key = key
        self.value = value
        self.allowed = allowed
        message = f"{key} = {value!r} is not allowed: {allowed}"
        if hint:
            message += f" ({hint})"
        super().__init__(message)


class UnknownNameError(GranumError, KeyError):
    """A registry lookup (contact law, integrator, distribution, ...) found no such name."""

    def __init__(self, kind: str, name: str, known):
        self.kind = kind
        self.name = name
        self.known = sorted(known)
        super().__init__(f"unknown {kind} {name!r}; known: {', '.join(self.known)}")

    def __str__(self) -> str:  # KeyError would quote the whole message otherwise
        return self.args[0]


class TimeStepError(GranumError, ValueError):
    """The time step is above the stability limit (Rayleigh time step)."""


class GeometryError(GranumError, ValueError):
    """Particles or regions are placed where they cannot be: outside the domain, overlapping."""


class FillError(GranumError, RuntimeError):
    """A fill or factory could not place the particles it was asked for."""


class SimulationError(GranumError, RuntimeError):
    """The run became invalid (NaN in the state, ...); the message names step and particle."""


def pop_kind(params: dict, old_key: str, where: str):
    """Pop the name of a kind from a mapping: ``type`` (the one spelling of case files), or
    the older ``old_key`` (``law``, ``motion``, ``region``, ``distribution``, ``part``), which
    still works; both at once are refused."""
    new, old = params.pop("type", None), params.pop(old_key, None)
    if new is not None and old is not None:
        raise ConfigurationError(f"{where}.{old_key}", old, f"left out: give the kind once, as "
                                                            f"type (type: {new!r} is given)")
    return new if new is not None else old


def is_boolean(value) -> bool:
    """Whether ``value`` is a truth value (``True``, ``numpy.bool_`` or a boolean array): Python
    reads ``True`` as 1, so without this check ``density=True`` would become 1 kg/m³."""
    import numpy as np

    return isinstance(value, (bool, np.bool_)) or (isinstance(value, np.ndarray)
                                                  and value.dtype == np.bool_)


def require_positive(key: str, value: float, unit: str = "") -> float:
    """Return ``value`` as float, or raise ConfigurationError unless it is finite and > 0."""
    if is_boolean(value):
        raise ConfigurationError(key, value, f"a number > 0{' in ' + unit if unit else ''}, "
                                             "not a truth value")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ConfigurationError(key, value,
                                 f"a positive number{' in ' + unit if unit else ''}") from None
    if not (number > 0.0) or number == float("inf"):
        raise ConfigurationError(key, value, f"a finite number > 0{' in ' + unit if unit else ''}")
    return number


def require_range(key: str, value: float, low: float, high: float, *, low_open: bool = False,
                  high_open: bool = False, unit: str = "") -> float:
    """Return ``value`` as float, or raise ConfigurationError unless it lies in the interval."""
    left = "(" if low_open else "["
    right = ")" if high_open else "]"
    allowed = f"a number in {left}{low}, {high}{right}{' ' + unit if unit else ''}"
    if is_boolean(value):
        raise ConfigurationError(key, value, allowed + ", not a truth value")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ConfigurationError(key, value, allowed) from None
    too_low = number <= low if low_open else number < low
    too_high = number >= high if high_open else number > high
    if number != number or too_low or too_high:
        raise ConfigurationError(key, value, allowed)
    return number
