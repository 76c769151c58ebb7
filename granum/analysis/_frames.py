"""What the frame-series measurements share: frames from a Run (or any sequence of frames),
particle masses, and a presence table of particle ids over frames.

A frame is anything with ``time`` (s), ``ids``, ``position`` (m) and, for masses, ``radius``
(m) and ``material`` or ``mass``: the frames of :func:`granum.open_run` (``run.frames``), or
objects made by hand.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConfigurationError


def particle_frames(source, minimum: int = 1) -> list:
    """The particle frames of ``source``: a :class:`granum.Run` (its ``frames``) or a sequence
    of frames, in time order."""
    frames = list(getattr(source, "frames", source))
    if len(frames) < minimum:
        raise ConfigurationError("frames", len(frames), f"at least {minimum} particle frames "
                                 "(write particles_vtk more often or run longer)")
    times = np.array([f.time for f in frames], dtype=np.float64)
    if np.any(np.diff(times) <= 0):
        raise ConfigurationError("frames", times.tolist(), "frames in increasing time")
    return frames


def masses(frame, density=None) -> np.ndarray:
    """Mass (kg) of each particle of ``frame``: ``density`` (kg/m³; one value, or one per
    material index) × the sphere volume when given, else the frame's own ``mass``."""
    if density is None:
        return np.asarray(frame.mass, dtype=np.float64)
    density = np.asarray(density, dtype=np.float64)
    if np.any(density <= 0):
        raise ConfigurationError("density", density.tolist(), "densities > 0 (kg/m³)")
    rho = density if density.ndim == 0 else density[np.asarray(frame.material)]
    return rho * (4.0 / 3.0 * np.pi) * np.asarray(frame.radius, dtype=np.float64) ** 3


def unit_vector(key: str, value) -> np.ndarray:
    v = np.asarray(value, dtype=np.float64).reshape(3)
    n = float(np.linalg.norm(v))
    if not n > 0 or not np.isfinite(n):
        raise ConfigurationError(key, list(np.asarray(value).tolist()), "a non-zero vector")
    return v / n


def matched(previous, current):
    """Slots of the particles present in both frames: ``(ids, slots in previous, slots in
    current)``, by id (the engine reorders particles between frames)."""
    return np.intersect1d(np.asarray(previous.ids), np.asarray(current.ids), assume_unique=True,
                          return_indices=True)


def presence(frames, values):
    """``(ids, table)``: every id seen in ``frames`` (sorted) and a (frames, ids) table with
    ``values(frame)`` (one per particle of the frame) at each id's column, False/NaN/0 where
    the particle is absent from a frame."""
    ids = np.unique(np.concatenate([np.asarray(f.ids) for f in frames]))
    first = np.asarray(values(frames[0]))
    table = np.zeros((len(frames), len(ids), *first.shape[1:]), dtype=first.dtype)
    if np.issubdtype(first.dtype, np.floating):
        table[:] = np.nan
    for k, frame in enumerate(frames):
        table[k, np.searchsorted(ids, np.asarray(frame.ids))] = values(frame)
    return ids, table
