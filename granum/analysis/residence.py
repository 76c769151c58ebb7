"""Residence time of particles in a region (a mixer, a drum, a hopper's cone) from frames.

Method: a particle is in the region at a frame when its centre is. Each visit runs from the
first frame the particle is seen inside (entry) to the first frame after it at which it is
outside or gone (exit; deleted by an outlet counts as leaving). Both ends are known to one
frame interval Δ and both are seen late by 0…Δ, so the duration has no bias from the sampling
and an error under Δ. A visit under way at the first frame (``entered_before`` True) has an
unknown start, one still under way at the last frame (``exit`` NaN) an unknown end: the
statistics use the complete visits only.

Cost: one (frames × particles ever seen) table of booleans — 62 frames × 2,000 beads of the
hopper discharge is 124 kB; 1,000 frames × 1 million particles would be 1 GB (pass every n-th
frame, ``run.frames[::n]``, for such runs).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..insertion.region import make_region
from ._frames import particle_frames, presence


@dataclass(frozen=True)
class ResidenceResult:
    """One row per visit: particle ``ids``, ``entry`` and ``exit`` times (s; exit NaN while
    still inside), ``duration`` (s), ``entered_before`` (inside at the first frame). ``mean``,
    ``median``, ``complete`` (count) of the complete visits' durations."""

    ids: np.ndarray
    entry: np.ndarray
    exit: np.ndarray
    entered_before: np.ndarray

    @property
    def duration(self) -> np.ndarray:
        return self.exit - self.entry

    @property
    def is_complete(self) -> np.ndarray:
        return np.isfinite(self.exit) & ~self.entered_before

    @property
    def complete(self) -> int:
        return int(self.is_complete.sum())

    @property
    def mean(self) -> float:
        d = self.duration[self.is_complete]
        return float(d.mean()) if d.size else float("nan")

    @property
    def median(self) -> float:
        d = self.duration[self.is_complete]
        return float(np.median(d)) if d.size else float("nan")

    def table(self):
        """The visits as a pandas DataFrame (id, entry, exit, duration, entered_before)."""
        import pandas

        return pandas.DataFrame({"id": self.ids, "entry": self.entry, "exit": self.exit,
                                 "duration": self.duration,
                                 "entered_before": self.entered_before})


def residence_times(source, region) -> ResidenceResult:
    """Entry and exit times of every visit of a particle to ``region`` (see the module's
    method); ``source`` a :class:`granum.Run` or its particle frames."""
    frames = particle_frames(source, minimum=1)
    region = make_region(region)
    times = np.array([f.time for f in frames], dtype=np.float64)
    ids, inside = presence(frames, lambda f: region.contains(
        np.asarray(f.position, dtype=np.float64).reshape(-1, 3)))
    # +1 where a visit starts (frame index of its first frame inside), -1 where it ends (first
    # frame outside; the row after the last frame for visits still under way)
    edge = np.diff(np.pad(inside.astype(np.int8), ((1, 1), (0, 0))), axis=0).T
    starts = np.nonzero(edge == 1)  # (id column, frame), ordered by id then frame
    ends = np.nonzero(edge == -1)
    exit_frame = ends[1]
    exit_time = np.where(exit_frame < len(frames),
                         times[np.minimum(exit_frame, len(frames) - 1)], np.nan)
    return ResidenceResult(ids[starts[0]], times[starts[1]], exit_time, starts[1] == 0)
