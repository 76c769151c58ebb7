"""Mass flow through a plane and into and out of a region, from particle frames.

Method (plane): a particle crosses the plane through ``point`` with unit ``normal`` between two
consecutive frames when the signed distance s = (x - point)·n of its centre changes sign
(s < 0 before and s ≥ 0 after: forward, along the normal; the reverse: backward). Particles
are matched between frames by id. The crossing time and point are interpolated linearly
between the two frames (exact for motion at constant velocity between frames; otherwise the
error is of order the distance travelled between frames). With a ``region`` only crossings
whose point lies in it count (an orifice, a belt's width). The net mass flow rate of an
interval is (forward − backward mass) / interval (kg/s).

Limits: a particle crossing twice between two frames (there and back) is not seen, nor one
inserted and crossing, or crossing and deleted, between two frames — write frames often enough
that a particle moves less than the distance to the plane's neighbourhood it leaves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..insertion.region import make_region
from ._frames import masses, matched, particle_frames, unit_vector


@dataclass(frozen=True)
class Crossings:
    """Each crossing of a plane: particle ``ids``, ``time`` (s, interpolated), ``position``
    (m, the crossing point), ``direction`` (+1 along the normal, -1 against), ``mass`` (kg)
    and ``interval`` (index k: between frames k and k + 1). Sorted by time."""

    ids: np.ndarray
    time: np.ndarray
    position: np.ndarray
    direction: np.ndarray
    mass: np.ndarray
    interval: np.ndarray

    def __len__(self):
        return len(self.ids)


@dataclass(frozen=True)
class PlaneFlow:
    """Flow through a plane per frame interval: ``start``, ``end`` (s), ``forward_mass`` and
    ``backward_mass`` (kg), their ``forward_count`` / ``backward_count``, the ``net_mass``
    (kg), the net ``rate`` (kg/s) and the ``crossings`` themselves."""

    start: np.ndarray
    end: np.ndarray
    forward_mass: np.ndarray
    backward_mass: np.ndarray
    forward_count: np.ndarray
    backward_count: np.ndarray
    crossings: Crossings

    @property
    def net_mass(self) -> np.ndarray:
        return self.forward_mass - self.backward_mass

    @property
    def rate(self) -> np.ndarray:
        return self.net_mass / (self.end - self.start)

    @property
    def cumulative_mass(self) -> np.ndarray:
        """Net mass (kg) passed by each interval's end (for :func:`mass_flow_rate`)."""
        return np.cumsum(self.net_mass)

    @property
    def total_mass(self) -> float:
        return float(self.net_mass.sum())


def plane_crossings(source, point, normal, region=None, density=None) -> Crossings:
    """Every crossing of the plane through ``point`` with ``normal`` (see the module's
    method) in ``source`` (a Run or particle frames); masses as :func:`plane_mass_flow`."""
    frames = particle_frames(source, minimum=2)
    point = np.asarray(point, dtype=np.float64).reshape(3)
    normal = unit_vector("normal", normal)
    region = None if region is None else make_region(region)
    parts = []
    for k in range(len(frames) - 1):
        before, after = frames[k], frames[k + 1]
        ids, i0, i1 = matched(before, after)
        x0 = np.asarray(before.position, dtype=np.float64)[i0]
        x1 = np.asarray(after.position, dtype=np.float64)[i1]
        s0 = (x0 - point) @ normal
        s1 = (x1 - point) @ normal
        forward = (s0 < 0.0) & (s1 >= 0.0)
        backward = (s0 >= 0.0) & (s1 < 0.0)
        hit = np.flatnonzero(forward | backward)
        fraction = s0[hit] / (s0[hit] - s1[hit])
        where = x0[hit] + fraction[:, None] * (x1[hit] - x0[hit])
        keep = np.ones(len(hit), bool) if region is None else region.contains(where)
        hit, fraction, where = hit[keep], fraction[keep], where[keep]
        parts.append((ids[hit], before.time + fraction * (after.time - before.time), where,
                      np.where(forward[hit], 1, -1), masses(after, density)[i1[hit]],
                      np.full(len(hit), k)))
    ids, time, where, direction, mass, interval = (np.concatenate(p) for p in zip(*parts,
                                                                                 strict=True))
    order = np.argsort(time, kind="stable")
    return Crossings(ids[order], time[order], where[order].reshape(-1, 3), direction[order],
                     mass[order], interval[order])


def plane_mass_flow(source, point, normal, region=None, density=None) -> PlaneFlow:
    """Mass flow (kg/s) through a plane over time, per frame interval (see the module's method).

    ``source``: a :class:`granum.Run` or its particle frames. ``region``: count only crossings
    inside it (a BoxRegion/CylinderRegion or its mapping). ``density`` (kg/m³, one value or one
    per material): masses as density × sphere volume; default the frames' own masses (a run's
    materials)."""
    frames = particle_frames(source, minimum=2)
    crossings = plane_crossings(frames, point, normal, region, density)
    n = len(frames) - 1
    times = np.array([f.time for f in frames])
    fwd = crossings.direction > 0

    def per_interval(weights, mask):
        return np.bincount(crossings.interval[mask], weights[mask], minlength=n)

    ones = np.ones(len(crossings))
    return PlaneFlow(times[:-1], times[1:], per_interval(crossings.mass, fwd),
                     per_interval(crossings.mass, ~fwd), per_interval(ones, fwd).astype(int),
                     per_interval(ones, ~fwd).astype(int), crossings)


@dataclass(frozen=True)
class RegionFlow:
    """Mass in a region at each frame (``time``, ``mass``, kg) and, per frame interval
    (``start``, ``end``), the mass that came in (``entered_mass``: moved in or was inserted
    inside) and went out (``left_mass``: moved out or was deleted inside), kg; rates in kg/s."""

    time: np.ndarray
    mass: np.ndarray
    start: np.ndarray
    end: np.ndarray
    entered_mass: np.ndarray
    left_mass: np.ndarray

    @property
    def inflow_rate(self) -> np.ndarray:
        return self.entered_mass / (self.end - self.start)

    @property
    def outflow_rate(self) -> np.ndarray:
        return self.left_mass / (self.end - self.start)

    @property
    def net_rate(self) -> np.ndarray:
        """d(mass in region)/dt over each interval (= inflow − outflow rate)."""
        return np.diff(self.mass) / (self.end - self.start)


def region_mass_flow(source, region, density=None) -> RegionFlow:
    """Mass in ``region`` over time and the mass flowing into and out of it per frame interval.

    Method: a particle is in the region when its centre is; between consecutive frames,
    particles matched by id that were outside (or absent: inserted) and are inside count as
    entered, those inside and then outside (or absent: deleted by an outlet) as left, each with
    its mass. entered − left = the change of the mass in the region, exactly, when masses do not
    change. ``density`` as in :func:`plane_mass_flow`."""
    frames = particle_frames(source, minimum=2)
    region = make_region(region)
    times = np.array([f.time for f in frames])
    inside, mass = [], []
    for frame in frames:
        inside.append(region.contains(np.asarray(frame.position, dtype=np.float64).reshape(-1, 3)))
        mass.append(masses(frame, density))
    entered, left = np.zeros(len(frames) - 1), np.zeros(len(frames) - 1)
    for k in range(len(frames) - 1):
        ids0, ids1 = np.asarray(frames[k].ids), np.asarray(frames[k + 1].ids)
        # inside after but not inside before (outside or absent before)
        was_in = np.isin(ids1, ids0[inside[k]], assume_unique=True)
        entered[k] = mass[k + 1][inside[k + 1] & ~was_in].sum()
        still_in = np.isin(ids0, ids1[inside[k + 1]], assume_unique=True)
        left[k] = mass[k][inside[k] & ~still_in].sum()
    content = np.array([m[i].sum() for m, i in zip(mass, inside, strict=True)])
    return RegionFlow(times, content, times[:-1], times[1:], entered, left)
