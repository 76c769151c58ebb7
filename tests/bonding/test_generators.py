"""Generators: a stem's diameters, length, curvature and groups; sheets; aggregates."""

import numpy as np
import pytest
import trimesh
from scipy.spatial import cKDTree

from granum.bonding import PITH, RIND, aggregate, aggregate_from_mesh, sheet, stem
from granum.errors import ConfigurationError, UnknownNameError


def _no_overlap(body):
    """The closest centres are at least 2r apart (to round-off of the ring trigonometry)."""
    nearest = cKDTree(body.position).query(body.position, k=2)[0][:, 1]
    return nearest.min() >= 2.0 * body.radius.min() * (1.0 - 1e-9)


@pytest.mark.parametrize("packing", ["hexagonal", "simple_cubic"])
def test_hollow_straw_diameters_length_and_groups(packing):
    # wheat straw: 4 mm outside, 3 mm inside; two rings of r = 0.125 mm fill the 0.5 mm wall
    body = stem(0.05, 0.004, 0.003, layers=2, packing=packing)
    r = body.radius[0]
    assert r == pytest.approx(0.125e-3)
    rho = np.hypot(body.position[:, 1], body.position[:, 2])
    # the rings touch both surfaces when the wall holds whole layers: exact to round-off
    assert 2.0 * (rho.max() + r) == pytest.approx(0.004, rel=1e-12)
    assert 2.0 * (rho.min() - r) == pytest.approx(0.003, rel=1e-12)
    x = body.position[:, 0]
    assert x.min() - r >= 0.0 and x.max() + r <= 0.05
    step = np.diff(np.unique(np.round(x, 12))).max()
    assert x.max() - x.min() + 2.0 * r >= 0.05 - step  # short of the length by < one section
    assert _no_overlap(body)
    outer = np.isclose(rho, rho.max())
    assert (body.group[outer] == RIND).all() and (body.group[~outer] == PITH).all()
    # every sphere keeps its ring and section neighbours (the default tolerance spans them):
    # 2 in its ring and, away from the ends, 1 (aligned) or 2 (staggered) in each next section
    middle = (x > x.min() + 1e-9) & (x < x.max() - 1e-9)
    assert body.coordination()[middle].min() >= 4


@pytest.mark.parametrize("outer, rings, axis", [(0.020, [1, 3, 5, 7, 9], False),
                                                 (0.022, [0, 2, 4, 6, 8, 10], True)])
def test_solid_stalk_fills_to_the_axis(outer, rings, axis):
    # a maize stalk section, spheres of 1 mm: rings 2 r apart from the outside in; the last
    # ring is a pair of touching spheres at ρ = r, or leaves room for a sphere on the axis
    body = stem(0.03, outer, sphere_radius=0.001, packing="simple_cubic")
    rho = np.hypot(body.position[:, 1], body.position[:, 2])
    assert np.allclose(np.unique(np.round(rho, 9)), np.array(rings) * 1e-3)
    assert 2.0 * (rho.max() + 0.001) == pytest.approx(outer, rel=1e-12)
    assert (body.group[np.isclose(rho, rho.max())] == RIND).all()
    assert (body.group[rho < rho.max() - 1e-6] == PITH).all()
    assert np.isclose(rho, 0.0).any() == axis
    assert _no_overlap(body)


def test_chain_is_the_thin_limit():
    body = stem(0.02, 0.002, sphere_radius=0.001)
    assert len(body) == 10 and np.allclose(body.position[:, 1:], 0.0)
    assert body.pairs.tolist() == [[k, k + 1] for k in range(9)]
    assert (body.group == RIND).all()


@pytest.mark.parametrize("outer, inner, radius", [(0.002, 0.0, 0.001), (0.004, 0.003, None),
                                                  (0.01, 0.0, 0.001)])
def test_curved_stem_centreline_radius(outer, inner, radius):
    bend = 0.05
    body = stem(0.08, outer, inner, sphere_radius=radius, curvature_radius=bend)
    r = body.radius[0]
    # distance of each centre from the axis of curvature, the line x = 0, y = bend
    arm = np.hypot(body.position[:, 0], body.position[:, 1] - bend)
    # each ring's spheres are spread evenly in angle, so their offsets towards and away from
    # the centre of curvature cancel: the mean arm is the centreline radius to round-off
    assert arm.mean() == pytest.approx(bend, rel=1e-9)
    assert arm.max() + r == pytest.approx(bend + outer / 2.0, rel=1e-9)
    angle = np.arctan2(body.position[:, 0], bend - body.position[:, 1])
    assert angle.min() * bend >= r * (1.0 - 1e-9) and angle.max() * bend <= 0.08 - r * 0.999
    assert _no_overlap(body)  # the inner side of the bend keeps its spheres apart
    assert body.coordination().min() >= 1


@pytest.mark.parametrize("packing, layers", [("simple_cubic", 2), ("hexagonal", 2)])
def test_sheet_layers_and_extent(packing, layers):
    r = 0.25e-3
    body = sheet(0.02, 0.01, 1.0e-3, r, packing=packing)  # a leaf 1 mm thick
    z = np.unique(np.round(body.position[:, 2], 12))
    assert len(z) == layers  # 4 r holds two cubic layers; two HCP layers need 2r + 1.63 r
    assert (body.position[:, 2] - r >= -0.5e-3 - 1e-12).all()
    assert (body.position[:, 2] + r <= 0.5e-3 + 1e-12).all()
    assert body.position[:, 0].min() == pytest.approx(r) and body.position[:, 1].min() >= r
    interior = (body.position[:, 0] > 4 * r) & (body.position[:, 0] < 0.02 - 4 * r) \
        & (body.position[:, 1] > 4 * r) & (body.position[:, 1] < 0.01 - 4 * r)
    # square layers: 4 in-plane + 1 across; triangular: 6 in-plane + 3 across
    assert (body.coordination()[interior] == (5 if packing == "simple_cubic" else 9)).all()


def test_aggregate_is_seeded_and_dense():
    clod = aggregate(0.01, 0.001, seed=5)
    assert (np.linalg.norm(clod.position, axis=1) <= 0.01 * (1 + 1e-9)).all()
    # the centres-inside rule keeps ~ the packing's fraction (measured 0.59: the middle of a
    # random packing is denser than its walled box's 0.55)
    assert clod.volume / (4.0 / 3.0 * np.pi * 0.01**3) >= 0.5
    again = aggregate(0.01, 0.001, seed=5)
    assert np.array_equal(clod.position, again.position)
    assert np.array_equal(clod.pairs, again.pairs)
    lattice = aggregate(0.01, 0.001, packing="hexagonal_close")
    assert lattice.volume / (4.0 / 3.0 * np.pi * 0.01**3) == pytest.approx(0.7405, rel=0.03)


def test_aggregate_from_mesh():
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.008)
    clod = aggregate_from_mesh(mesh, 0.001, seed=2)
    assert len(clod) > 100
    assert clod.volume / mesh.volume >= 0.5
    assert np.array_equal(clod.position, aggregate_from_mesh(mesh, 0.001, seed=2).position)


@pytest.mark.parametrize("call, pattern", [
    (lambda: stem(0.1, 0.004, 0.004), r"inner_diameter = 0.004 .*\[0, outer_diameter"),
    (lambda: stem(0.1, 0.004, 0.003, sphere_radius=0.0003),
     r"sphere_radius = 0.0003 .*half the wall thickness"),
    (lambda: stem(0.1, 0.01, sphere_radius=0.004), r"sphere_radius = 0.004 .*one-sphere chain"),
    (lambda: stem(0.0001, 0.004, 0.003), r"length = 0.0001 .*≥ 2 × sphere_radius"),
    (lambda: stem(0.1, 0.004, 0.003, sphere_radius=0.0001, layers=3), r"layers = 3 .*at most 2"),
    (lambda: stem(0.1, 0.004, 0.003, layers=0), r"layers = 0 .*≥ 1"),
    (lambda: stem(0.1, 0.004, curvature_radius=0.003), r"curvature_radius = 0.003"),
    (lambda: stem(0.1, -0.004), r"outer_diameter = -0.004 .*> 0"),
    (lambda: sheet(0.02, 0.01, 0.0004, 0.00025), r"thickness = 0.0004 .*≥ 2 × sphere_radius"),
    (lambda: sheet(0.02, 0.0001, 0.001, 0.00025), r"width = 0.0001"),
    (lambda: aggregate(0.001, 0.002), r"sphere_radius = 0.002 .*aggregate's radius"),
])
def test_bad_input_names_its_key(call, pattern):
    with pytest.raises(ConfigurationError, match=pattern):
        call()


def test_unknown_packings():
    with pytest.raises(UnknownNameError, match="stem packing"):
        stem(0.1, 0.004, 0.003, packing="random")
    with pytest.raises(UnknownNameError, match="sheet packing"):
        sheet(0.02, 0.01, 0.001, 0.00025, packing="random_dense")
    with pytest.raises(UnknownNameError, match="packing"):
        aggregate(0.01, 0.001, packing="hexagonal")
