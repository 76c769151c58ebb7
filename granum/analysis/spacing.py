"""Seed-spacing uniformity of a precision planter: spacings, their coefficient of variation and
the ISO 7256-1 / Kachman & Smith (1995) indices.

Sources: ISO 7256-1:1984, *Sowing equipment — Test methods — Part 1: Single seed drills
(precision drills)*; S. D. Kachman and J. A. Smith (1995), *Alternative measures of accuracy in
plant spacing for planters using single seed metering*, Transactions of the ASAE 38(2):379–387.
With X_ref the theoretical (set) spacing and N spacings:

- multiples index D = n₁/N, n₁ the spacings ≤ 0.5·X_ref (two or more seeds dropped together);
- miss index M = n₂/N, n₂ the spacings > 1.5·X_ref (a skipped cell);
- quality of feed index A = n₃/N = 1 − D − M, n₃ the rest (the singles);
- precision C = s₃/X_ref, s₃ the standard deviation of the singles' spacings (Kachman & Smith:
  the spread of the singles once multiples and misses are set apart). Sample standard
  deviations (n − 1) are used throughout; ``singles_cv`` = s₃ / their mean is reported too.

The indices are fractions (0–1); multiply by 100 for the percentages the standard prints.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ConfigurationError
from ._frames import particle_frames, unit_vector
from .crossing import plane_crossings


@dataclass(frozen=True)
class SpacingResult:
    """``spacings`` (m), ``reference`` X_ref (m), their ``mean`` and coefficient of variation
    ``cv`` (all spacings), ``multiples``, ``misses``, ``quality_of_feed`` (fractions),
    ``precision`` (s of singles / X_ref), ``singles_cv`` (s of singles / their mean)."""

    spacings: np.ndarray
    reference: float
    mean: float
    cv: float
    multiples: float
    misses: float
    quality_of_feed: float
    precision: float
    singles_cv: float

    @property
    def count(self) -> int:
        return len(self.spacings)


def _sample_std(values) -> float:
    return float(np.std(values, ddof=1)) if len(values) > 1 else float("nan")


def spacing_uniformity(spacings, reference=None) -> SpacingResult:
    """The indices of the module's docstring for ``spacings`` (m) against the set spacing
    ``reference`` (m; default the median spacing, when the set spacing is not known)."""
    x = np.asarray(spacings, dtype=np.float64).reshape(-1)
    if x.size < 2 or np.any(~np.isfinite(x)) or np.any(x < 0):
        raise ConfigurationError("spacings", x.size, "two or more finite spacings ≥ 0 (m)")
    ref = float(np.median(x)) if reference is None else float(reference)
    if not ref > 0 or not np.isfinite(ref):
        raise ConfigurationError("reference", reference, "the set seed spacing, > 0 (m)")
    multiple = x <= 0.5 * ref
    miss = x > 1.5 * ref
    singles = x[~multiple & ~miss]
    n = float(x.size)
    mean = float(x.mean())
    s3 = _sample_std(singles)
    return SpacingResult(x, ref, mean, _sample_std(x) / mean if mean > 0 else float("nan"),
                         multiple.sum() / n, miss.sum() / n, singles.size / n, s3 / ref,
                         s3 / float(singles.mean()) if singles.size else float("nan"))


def spacings_along(position, travel=(1.0, 0.0, 0.0)) -> np.ndarray:
    """Spacings (m) between neighbouring seeds along the ``travel`` direction (seeds lying in
    a furrow): their positions projected on it, sorted, differenced."""
    along = np.sort(np.asarray(position, dtype=np.float64).reshape(-1, 3)
                    @ unit_vector("travel", travel))
    return np.diff(along)


def seed_spacing(source, point, normal, reference=None, ground_speed=None, travel=None,
                 region=None) -> SpacingResult:
    """Seed-spacing uniformity of the seeds crossing a plane (first crossing along ``normal``
    of each seed), from ``source`` (a Run or particle frames).

    Give one of: ``ground_speed`` (m/s): spacings = ground speed × the intervals between
    successive crossing times (a planter on a test stand above a belt moving at ground speed,
    the plane at the seed tube's exit: seeds that take equal times to fall land that far
    apart); ``travel`` (a direction): spacings between the crossing points along it (the plane
    at the furrow bottom of a planter moving over the ground). Crossing times and points are
    interpolated between frames (see :mod:`granum.analysis.crossing`): frames should be
    written at intervals well under the seed interval. ``region`` keeps crossings in it."""
    if (ground_speed is None) == (travel is None):
        raise ConfigurationError("seed_spacing", {"ground_speed": ground_speed,
                                                  "travel": travel},
                                 "exactly one of ground_speed (m/s) or travel (a direction)")
    frames = particle_frames(source, minimum=2)
    # masses do not matter here (density=1 spares the frames a case to take them from)
    crossings = plane_crossings(frames, point, normal, region, density=1.0)
    forward = crossings.direction > 0
    _, first = np.unique(crossings.ids[forward], return_index=True)  # a bouncing seed once
    time = crossings.time[forward][first]
    where = crossings.position[forward][first]
    if time.size < 3:
        raise ConfigurationError("seed_spacing.point", list(np.asarray(point, float)),
                                 f"a plane that three or more seeds cross (found {time.size})")
    if ground_speed is not None:
        if not float(ground_speed) > 0:
            raise ConfigurationError("ground_speed", ground_speed, "a speed > 0 (m/s)")
        spacings = float(ground_speed) * np.diff(np.sort(time))
    else:
        spacings = spacings_along(where, travel)
    return spacing_uniformity(spacings, reference)
