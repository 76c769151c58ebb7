"""Bonded bodies of agricultural materials: stems, sheets (leaves) and soil aggregates.

Each generator returns a BondedBody in its own frame (stated per generator); place it with
``translated`` and ``rotated``.
"""

from __future__ import annotations

import numpy as np

from granum.errors import ConfigurationError, UnknownNameError, is_boolean, require_positive

from .packing import (
    LATTICE_TOLERANCE,
    PACKINGS,
    BondedBody,
    hexagonal_close,
    inside_mesh,
    simple_cubic,
)
from .pairs import bond_pairs

__all__ = ["RIND", "PITH", "aggregate", "aggregate_from_mesh", "sheet", "stem"]

RIND, PITH = 0, 1  # a stem's group labels: the outer ring layer, the layers inside it
_STEM_PACKINGS = ("hexagonal", "simple_cubic")


def stem(length: float, outer_diameter: float, inner_diameter: float = 0.0,
         sphere_radius: float | None = None, curvature_radius: float | None = None,
         layers: int | None = None, packing: str = "hexagonal",
         tolerance: float | None = None) -> BondedBody:
    """A stem: straw, a maize or cotton stalk, a hollow internode or a solid pithy stalk.

    Geometry: the axis runs along x from 0 to ``length``; the cross-section (y-z plane) holds
    ``layers`` concentric rings of spheres of ``sphere_radius``, 2 r apart radially, the outer
    ring touching the outer diameter. A hollow stem (``inner_diameter`` > 0) holds as many rings
    as its wall (outer − inner diameter)/2 allows, or ``layers``; a solid one fills its disc to
    the axis (a sphere on the axis where the last ring leaves room). Each ring holds the most
    spheres that do not overlap, evenly spaced. Sections follow each other along the axis: with
    ``packing`` "simple_cubic" 2 r apart, aligned; with "hexagonal" each odd section turned by
    half a ring pitch and the sections brought as close as the rings allow (as in a stalk's
    staggered fibres). ``outer_diameter`` = 2 ``sphere_radius`` (inner 0) is a one-sphere chain.

    With ``curvature_radius`` the axis is an arc of that radius in the x-y plane, starting at
    the origin along +x and bending towards +y (a lodged or bent stem); ``length`` is the arc
    length. The section spacing is set on the inner side of the bend, so the outer side opens.

    ``sphere_radius`` defaults to the wall / (2 ``layers``), ``layers`` to 1. ``group``: 0
    (RIND) on the outer ring, 1 (PITH) inside. ``tolerance`` defaults to the largest gap between
    ring neighbours and section neighbours (× r) plus 0.05, so that each sphere is bonded to
    them.
    """
    length = require_positive("length", length, "m")
    outer = require_positive("outer_diameter", outer_diameter, "m") / 2.0
    inner = _checked_inner(inner_diameter, 2.0 * outer) / 2.0
    if packing not in _STEM_PACKINGS:
        raise UnknownNameError("stem packing", str(packing), _STEM_PACKINGS)
    wall = outer - inner
    layers = _checked_layers(layers)
    if sphere_radius is None:
        r = wall / (2.0 * (layers or 1))
    else:
        r = require_positive("sphere_radius", sphere_radius, "m")
    chain = inner == 0.0 and abs(r - outer) <= 1e-9 * outer
    if not chain and r > wall / 2.0 * (1.0 + 1e-9):
        allowed = f"at most half the wall thickness, (outer − inner diameter)/4 = {wall / 2:.6g} m"
        if inner == 0.0:
            allowed += f", or outer_diameter / 2 = {outer:.6g} m for a one-sphere chain"
        raise ConfigurationError("sphere_radius", r, allowed)
    if length < 2.0 * r * (1.0 - 1e-9):
        raise ConfigurationError("length", length, f"at least one sphere: ≥ 2 × sphere_radius "
                                 f"= {2 * r:.6g} m")
    most = 0 if chain else int(np.floor(wall / (2.0 * r) * (1.0 + 1e-9)))
    if layers is not None and not chain and layers > most:
        raise ConfigurationError("layers", layers, f"at most {most} rings of spheres of radius "
                                 f"{r:.6g} m in a wall {wall:.6g} m thick")
    count = most if layers is None else (layers if not chain else 0)
    rings = outer - r - 2.0 * r * np.arange(count)  # ring radii ρ_k of the centres
    per_ring = np.floor(np.pi / np.arcsin(np.minimum(1.0, r / rings)) * (1.0 + 1e-9)).astype(int) \
        if count else np.zeros(0, dtype=int)
    axis_sphere = inner == 0.0 and (count == 0 or rings[-1] >= 2.0 * r * (1.0 - 1e-9))
    staggered = packing == "hexagonal"
    # Ring k's neighbours in a ring lie a chord 2ρ sin(π/n) apart; across a staggered section
    # at a chord c = 2ρ sin(π/2n) and an axial step h, so |d|² = c² + h² ≥ (2r)² sets h.
    chord = 2.0 * rings * np.sin(np.pi / (2 * np.maximum(per_ring, 1))) if staggered \
        else np.zeros(count)
    step = float(np.sqrt(np.maximum(4.0 * r * r - chord**2, 0.0)).max()) if count else 2.0 * r
    bend = None
    if curvature_radius is not None:
        bend = _checked_curvature(curvature_radius, length, outer)
        # the inner side of the bend keeps the step as a chord: 2 (R − ρ₀) sin(Δφ/2) = step
        inside = bend - (rings[0] if count else 0.0)
        step = bend * 2.0 * float(np.arcsin(min(1.0, step / (2.0 * inside))))
    sections = int(np.floor((length - 2.0 * r) / step * (1.0 + 1e-9))) + 1
    start = 0.5 * (length - (sections - 1) * step)  # centre the sections on the length
    position, group = [], []
    for j in range(sections):
        s = start + j * step
        for k in range(count):
            phase = np.pi / per_ring[k] if staggered and j % 2 else 0.0
            theta = 2.0 * np.pi * np.arange(per_ring[k]) / per_ring[k] + phase
            local = np.stack([np.full(per_ring[k], s), rings[k] * np.cos(theta),
                              rings[k] * np.sin(theta)], axis=1)
            position.append(local)
            group.append(np.full(per_ring[k], RIND if k == 0 else PITH))
        # an axis chain closer than 2 r apart (a staggered step) takes every other section
        if axis_sphere and (step >= 2.0 * r * (1.0 - 1e-9) or j % 2 == 0):
            position.append(np.array([[s, 0.0, 0.0]]))
            group.append(np.array([RIND if count == 0 else PITH]))
    position, group = np.concatenate(position), np.concatenate(group)
    if bend is not None:
        position = _bent(position, bend)
    if tolerance is None:
        tolerance = _stem_tolerance(rings, per_ring, chord, step, bend, r)
    radii = np.full(len(position), r)
    return BondedBody(position, radii, bond_pairs(position, radii, tolerance), group)


def sheet(length: float, width: float, thickness: float, sphere_radius: float,
          packing: str = "simple_cubic", tolerance: float | None = None) -> BondedBody:
    """A thin sheet: a leaf blade, a husk, a film of residue. Geometry: x from 0 to ``length``,
    y from 0 to ``width``, z from −``thickness``/2 to +``thickness``/2, filled with spheres of
    ``sphere_radius`` in ``packing`` "simple_cubic" (square layers) or "hexagonal" (HCP:
    triangular layers, the densest in-plane). A thickness below 4 r (cubic) or 2r + √(8/3) r
    (hexagonal) holds one layer. ``tolerance`` as for the packings."""
    r = require_positive("sphere_radius", sphere_radius, "m")
    sides = {}
    for key, value in (("length", length), ("width", width), ("thickness", thickness)):
        sides[key] = require_positive(key, value, "m")
        if sides[key] < 2.0 * r * (1.0 - 1e-9):
            raise ConfigurationError(key, value, f"a {key} ≥ 2 × sphere_radius = {2 * r:.6g} m "
                                     "(one sphere)")
    builders = {"simple_cubic": simple_cubic, "hexagonal": hexagonal_close}
    if packing not in builders:
        raise UnknownNameError("sheet packing", str(packing), builders)
    half = 0.5 * sides["thickness"]
    return builders[packing]((0.0, 0.0, -half), (sides["length"], sides["width"], half), r,
                             0.0, tolerance)


def aggregate(radius: float, sphere_radius: float, packing: str = "random_dense",
              seed: int = 0, **options) -> BondedBody:
    """A spherical soil aggregate (a clod) of ``radius`` centred at the origin: the spheres of
    a ``packing`` (a name of PACKINGS; options such as spread, solid_fraction, gap, tolerance
    go to it) whose centre lies in the ball, the rule of ``inside_mesh``: the spheres' volume
    is close to the packing's solid fraction × the ball's, and the outermost spheres reach out
    to radius + sphere_radius. Clods are crushed between plates to calibrate a soil's bond
    strengths; a random dense packing avoids a lattice's preferred cleavage planes. A sphere
    without a bond (a rattler of the random packing) is kept, as a loose grain."""
    radius = require_positive("radius", radius, "m")
    r = require_positive("sphere_radius", sphere_radius, "m")
    if r > radius * (1.0 + 1e-9):
        raise ConfigurationError("sphere_radius", r, f"at most the aggregate's radius = "
                                 f"{radius:.6g} m")
    reach = radius + r  # centres reach the whole ball
    body = _packed(packing, (-reach,) * 3, (reach,) * 3, r, seed, options)
    inside = np.linalg.norm(body.position, axis=1) <= radius * (1.0 + 1e-9)
    if not inside.any():  # a lattice's first sphere sits in the cube's corner
        raise ConfigurationError("sphere_radius", r, "small enough that a centre of the "
                                 "packing lies inside the aggregate (none does)")
    return body.subset(inside)


def aggregate_from_mesh(mesh, sphere_radius: float, packing: str = "random_dense",
                        seed: int = 0, scale: float = 1.0, **options) -> BondedBody:
    """A soil aggregate (or any bonded body) shaped as a closed mesh, e.g. a scanned clod:
    ``inside_mesh`` with spheres of ``sphere_radius``, a random dense packing by default."""
    if packing == "random_dense":
        options["seed"] = seed
    return inside_mesh(mesh, packing, radius=sphere_radius, scale=scale, **options)


def _packed(packing, lower, upper, radius, seed, options) -> BondedBody:
    if packing not in PACKINGS:
        raise UnknownNameError("packing", str(packing), PACKINGS)
    if packing == "random_dense":
        options = {**options, "seed": seed}
    return PACKINGS[packing](lower, upper, radius, **options)


def _bent(position, bend) -> np.ndarray:
    """Wrap the straight stem onto an arc of radius ``bend`` about the axis through
    (0, bend, z): arc length x at angle φ = x / bend, a point y off the axis at radius
    bend − y from the centre of curvature."""
    phi = position[:, 0] / bend
    arm = bend - position[:, 1]
    return np.stack([arm * np.sin(phi), bend - arm * np.cos(phi), position[:, 2]], axis=1)


def _stem_tolerance(rings, per_ring, chord, step, bend, r) -> float:
    """The largest gap (× r) between a sphere and its ring or section neighbours, + 0.05."""
    if not len(rings):
        return (step - 2.0 * r) / r + LATTICE_TOLERANCE
    ring_gap = np.where(per_ring > 1, 2.0 * rings * np.sin(np.pi / np.maximum(per_ring, 1)), 0.0)
    ring_gap = np.maximum(ring_gap - 2.0 * r, 0.0)
    # on the outer side of a bend the step opens to step (bend + ρ) / bend
    axial = step * (bend + rings) / bend if bend is not None else np.full(len(rings), step)
    section_gap = np.sqrt(chord**2 + axial**2) - 2.0 * r
    return float(max(ring_gap.max(), section_gap.max(), 0.0)) / r + LATTICE_TOLERANCE


def _checked_inner(inner_diameter, outer_diameter) -> float:
    allowed = f"a number in [0, outer_diameter = {outer_diameter:.6g}) m (0: a solid stem)"
    if is_boolean(inner_diameter):
        raise ConfigurationError("inner_diameter", inner_diameter, allowed)
    try:
        value = float(inner_diameter)
    except (TypeError, ValueError):
        raise ConfigurationError("inner_diameter", inner_diameter, allowed) from None
    if not 0.0 <= value < outer_diameter:
        raise ConfigurationError("inner_diameter", inner_diameter, allowed)
    return value


def _checked_layers(layers) -> int | None:
    if layers is None:
        return None
    if is_boolean(layers) or not isinstance(layers, (int, np.integer)) or layers < 1:
        raise ConfigurationError("layers", layers, "a whole number of rings ≥ 1")
    return int(layers)


def _checked_curvature(curvature_radius, length, outer) -> float:
    bend = require_positive("curvature_radius", curvature_radius, "m")
    least = max(2.0 * outer, (length + 2.0 * outer) / (2.0 * np.pi))
    if bend < least:
        raise ConfigurationError("curvature_radius", curvature_radius, f"a radius ≥ {least:.6g}"
                                 " m: at least the outer diameter, and room for the arc not to "
                                 "close on itself (length + outer_diameter ≤ 2π × radius)")
    return bend
