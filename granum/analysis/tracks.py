"""Particle tracks: chosen particles' positions, velocities (any per-particle field) over frames,
matched by id (the engine reorders particles between frames)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ConfigurationError
from ._frames import particle_frames


@dataclass(frozen=True)
class Tracks:
    """``time`` (frames,) s; ``ids`` (tracks,); ``present`` (tracks, frames) bool; and per
    field an array (tracks, frames, ...) in ``fields`` (NaN where the particle is absent:
    not yet inserted or already deleted). ``position`` and ``velocity`` are shorthands."""

    time: np.ndarray
    ids: np.ndarray
    present: np.ndarray
    fields: dict

    @property
    def position(self) -> np.ndarray:
        return self.fields["position"]

    @property
    def velocity(self) -> np.ndarray:
        return self.fields["velocity"]

    def path_length(self) -> np.ndarray:
        """Distance (m) along each track over the frames it is present in consecutively."""
        step = np.linalg.norm(np.diff(self.position, axis=1), axis=2)
        return np.nansum(step, axis=1)


#: fields frames offer as attributes (a frame made by hand may have no ``[]``)
ATTRIBUTES = ("position", "velocity", "angular_velocity", "force", "radius", "mass", "material")


def _field(frame, name):
    return np.asarray(getattr(frame, name) if name in ATTRIBUTES else frame[name])


def tracks(source, ids, fields=("position", "velocity")) -> Tracks:
    """Tracks of the particles with ``ids`` through ``source`` (a Run or particle frames).

    ``fields``: per-particle arrays to follow (``position``, ``velocity``, ``angular_velocity``,
    ``force``, ``radius`` or any frame field by name)."""
    frames = particle_frames(source, minimum=1)
    wanted = np.asarray(ids).reshape(-1)
    if len(np.unique(wanted)) != len(wanted):
        raise ConfigurationError("tracks.ids", wanted.tolist(), "distinct particle ids")
    times = np.array([f.time for f in frames], dtype=np.float64)
    present = np.zeros((len(wanted), len(frames)), dtype=bool)
    out = {}
    for k, frame in enumerate(frames):
        frame_ids = np.asarray(frame.ids)
        order = np.argsort(frame_ids)
        where = np.searchsorted(frame_ids, wanted, sorter=order)
        slot = order[np.minimum(where, len(frame_ids) - 1)] if len(frame_ids) else where
        found = (where < len(frame_ids)) & (frame_ids[slot] == wanted if len(frame_ids)
                                            else False)
        present[:, k] = found
        for name in fields:
            values = np.asarray(_field(frame, name), dtype=np.float64)
            if name not in out:
                out[name] = np.full((len(wanted), len(frames), *values.shape[1:]), np.nan)
            out[name][found, k] = values[slot[found]]
    never = wanted[~present.any(axis=1)]
    if never.size:
        raise ConfigurationError("tracks.ids", never.tolist()[:10],
                                 "ids of particles present in at least one frame")
    return Tracks(times, wanted, present, out)
