"""Packings: coordination, solid fraction, spacing, the random packing's overlaps, meshes."""

import numpy as np
import pytest
import trimesh
from scipy.spatial import cKDTree

from granum.bonding import (
    BondedBody,
    gapped,
    hexagonal_close,
    inside_mesh,
    random_dense,
    simple_cubic,
)
from granum.bonding.packing import contains
from granum.errors import ConfigurationError, UnknownNameError

SC_FRACTION = np.pi / 6.0  # one sphere per cube of side 2r
HCP_FRACTION = np.pi / (3.0 * np.sqrt(2.0))  # Kepler's density, shared by HCP and FCC


def _interior(body, margin):
    """Spheres whose centre is farther than ``margin`` from the block's faces."""
    low = body.position.min(axis=0) + margin
    high = body.position.max(axis=0) - margin
    return ((body.position > low) & (body.position < high)).all(axis=1)


def _window_fraction(body, corner, period, cells):
    """Solid fraction in a window of whole lattice periods: it holds exactly the spheres of
    its cells, so it equals the lattice's fraction to round-off (no surface effect)."""
    low = corner - 1e-3 * period  # just below a centre plane, so no centre lies on a face
    high = low + cells * period
    inside = ((body.position >= low) & (body.position < high)).all(axis=1)
    return inside.sum() * 4.0 / 3.0 * np.pi / np.prod(high - low)


def test_simple_cubic_coordination_and_fraction():
    body = simple_cubic((0, 0, 0), (20, 20, 20), 1.0)
    assert len(body) == 10**3  # 20 / 2r spheres a side
    # the block side is a whole number of spacings, so the whole block is exact too
    assert body.volume / 20**3 == pytest.approx(SC_FRACTION, rel=1e-12)
    interior = _interior(body, margin=2.5)  # more than a spacing from the faces
    assert interior.sum() == 6**3
    assert (body.coordination()[interior] == 6).all()
    gaps = np.linalg.norm(np.diff(body.position[body.pairs], axis=1)[:, 0], axis=1)
    assert np.allclose(gaps, 2.0, rtol=1e-12)  # the bonds join touching face neighbours only
    assert _window_fraction(body, body.position[3 * 100 + 3 * 10 + 3] - 1.0, np.full(3, 2.0),
                            4) == pytest.approx(SC_FRACTION, rel=1e-12)


def test_hexagonal_close_coordination_fraction_and_stacking():
    a = 2.0
    body = hexagonal_close((0, 0, 0), (24, 24, 24), 1.0)
    interior = _interior(body, margin=2.5)
    assert interior.sum() > 300
    assert (body.coordination()[interior] == 12).all()
    distance = np.linalg.norm(np.diff(body.position[body.pairs], axis=1)[:, 0], axis=1)
    assert np.allclose(distance, a, rtol=1e-12)
    # ABAB: layers √(2/3) a apart; layer 2 sits over layer 0, layer 1 is shifted (not FCC's C)
    z = np.unique(np.round(body.position[:, 2], 9))
    assert np.allclose(np.diff(z), np.sqrt(2.0 / 3.0) * a)
    layer = [body.position[np.isclose(body.position[:, 2], z[k])][:, :2] for k in range(3)]
    assert cKDTree(layer[0]).query(layer[2])[0].max() < 1e-9
    assert cKDTree(layer[0]).query(layer[1])[0].min() > 0.5
    # the orthorhombic HCP cell a × √3 a × 2√(2/3) a holds 4 spheres: exact in whole cells
    period = np.array([a, np.sqrt(3.0) * a, 2.0 * np.sqrt(2.0 / 3.0) * a])
    corner = body.position[0] + period
    assert _window_fraction(body, corner, period, 3) == pytest.approx(HCP_FRACTION, rel=1e-12)
    # The finite block loses less than one lattice step per axis to the faces (and a sphere
    # in every other row), so φ_block / φ_HCP ≥ (1 − a / L)³ = 0.77 at L = 24; measured 0.86.
    ratio = body.volume / 24**3 / HCP_FRACTION
    assert (1.0 - a / 24) ** 3 <= ratio <= 1.0


def test_gapped_spacing():
    for lattice, neighbours in (("simple_cubic", 6), ("hexagonal_close", 12)):
        body = gapped((0, 0, 0), (30, 30, 30), 1.0, spacing=2.6, lattice=lattice)
        nearest = cKDTree(body.position).query(body.position, k=2)[0][:, 1]
        assert np.allclose(nearest, 2.6, rtol=1e-12)
        # the default tolerance spans the gap: every neighbour at the spacing is bonded
        assert (body.coordination()[_interior(body, 3.0)] == neighbours).all()
    with pytest.raises(ConfigurationError, match=r"spacing = 1.9 .*≥ 2 × radius = 2"):
        gapped((0, 0, 0), (30, 30, 30), 1.0, spacing=1.9)
    with pytest.raises(UnknownNameError, match="lattice"):
        gapped((0, 0, 0), (30, 30, 30), 1.0, spacing=2.5, lattice="fcc")


def _max_overlap(body):
    """The largest overlap of any pair, relative to the smaller radius (all pairs in reach)."""
    pairs = cKDTree(body.position).query_pairs(2.0 * body.radius.max(), output_type="ndarray")
    distance = np.linalg.norm(body.position[pairs[:, 1]] - body.position[pairs[:, 0]], axis=1)
    overlap = body.radius[pairs].sum(axis=1) - distance
    return float((overlap / body.radius[pairs].min(axis=1)).max())


def test_random_dense_fraction_overlap_and_determinism():
    body = random_dense((0, 0, 0), (20, 20, 20), 1.0, seed=3)
    fraction = body.volume / 20**3
    assert fraction >= 0.5  # measured 0.550 (the default solid_fraction, reached)
    assert _max_overlap(body) <= 0.01  # the promise; the relaxation stops at 0.5 %
    inside = (body.position >= 1.0 - 1e-12) & (body.position <= 19.0 + 1e-12)
    assert inside.all()  # every sphere within the box
    # a random packing near contact: most spheres keep ≥ 4 bonds at tolerance 0.1
    assert np.median(body.coordination()) >= 4
    again = random_dense((0, 0, 0), (20, 20, 20), 1.0, seed=3)
    for name in ("position", "radius", "pairs", "group"):
        assert np.array_equal(getattr(body, name), getattr(again, name))
    other = random_dense((0, 0, 0), (20, 20, 20), 1.0, seed=4)
    assert not np.array_equal(other.position[:10], body.position[:10])


def test_random_dense_polydisperse():
    body = random_dense((0, 0, 0), (16, 16, 16), 1.0, spread=0.3, solid_fraction=0.52)
    assert body.radius.min() >= 0.7 and body.radius.max() <= 1.3
    assert body.volume / 16**3 >= 0.5
    assert _max_overlap(body) <= 0.01


def test_random_dense_small_box_retries_with_fewer_spheres():
    # 4 diameters a side: 0.55 does not settle against the walls, so the retries drop spheres
    # (3 % each) until it does; measured 0.499, hence the looser bound here
    body = random_dense((0, 0, 0), (8, 8, 8), 1.0, seed=0)
    assert 0.45 <= body.volume / 8**3 < 0.55
    assert _max_overlap(body) <= 0.01


def test_contains_matches_the_ball():
    mesh = trimesh.creation.icosphere(subdivisions=3)  # vertices on the unit sphere
    points = np.random.default_rng(1).uniform(-1.2, 1.2, (5000, 3))
    length = np.linalg.norm(points, axis=1)
    inside = contains(mesh, points)
    # the icosphere lies between the ball of its face distance (> 0.99) and the unit ball
    assert inside[length < 0.98].all()
    assert not inside[length > 1.0].any()


def test_inside_mesh_fraction_near_the_packings():
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.01)
    for packing, fraction in (("hexagonal_close", HCP_FRACTION), ("simple_cubic", SC_FRACTION)):
        body = inside_mesh(mesh, packing, radius=0.0005)
        assert contains(mesh, body.position).all()
        # Keeping the centres inside is unbiased to first order (a sphere half out balances a
        # hole half in); what is left is the lattice's count fluctuation along the surface,
        # ~ (surface / volume) × a / N^{1/3}: a few % at 20 diameters across. Measured:
        # HCP +0.3 %, SC −0.2 %.
        assert body.volume / mesh.volume == pytest.approx(fraction, rel=0.03)
        assert np.array_equal(body.pairs, _rebonded(body))


def _rebonded(body):
    from granum.bonding import bond_pairs

    return bond_pairs(body.position, body.radius, 0.05)


def test_inside_mesh_refuses_an_unclosed_mesh():
    mesh = trimesh.creation.icosphere(subdivisions=2)
    mesh.update_faces(np.arange(len(mesh.faces)) != 0)  # a hole
    with pytest.raises(ConfigurationError, match=r"mesh = .*closed \(watertight\)"):
        inside_mesh(mesh, radius=0.1)
    with pytest.raises(UnknownNameError, match="packing"):
        inside_mesh(trimesh.creation.icosphere(), "cubic", radius=0.1)


@pytest.mark.parametrize("call, pattern", [
    (lambda: simple_cubic((0, 0, 0), (1, 1, 1), 0.0), r"radius = 0.0 .*> 0"),
    (lambda: hexagonal_close((0, 0, 0), (1, 1, 1), -0.1), r"radius = -0.1 .*> 0"),
    (lambda: simple_cubic((0, 0, 0), (1, 1, 1), 0.1, gap=-0.01), r"gap = -0.01 .*\[0.0, inf\)"),
    (lambda: simple_cubic((0, 0, 0), (1, 0, 1), 0.1), r"upper = .*above lower"),
    (lambda: hexagonal_close((0, 0, 0), (1, 1, 0.15), 0.1),
     r"radius = 0.1 .*≤ 0.075 m.*does not fit the region"),
    (lambda: random_dense((0, 0, 0), (1, 1, 1), 0.1, spread=0.7), r"spread = 0.7 .*\[0.0, 0.5\]"),
    (lambda: random_dense((0, 0, 0), (1, 1, 1), 0.1, solid_fraction=0.7),
     r"solid_fraction = 0.7 .*\(0.0, 0.6\]"),
    (lambda: random_dense((0, 0, 0), (1, 1, 1), 0.1, seed=-1), r"seed = -1 .*≥ 0"),
    (lambda: simple_cubic((0, 0, 0), (1, 1, 1), 0.1, tolerance=-1.0), r"tolerance = -1.0"),
])
def test_bad_input_names_its_key(call, pattern):
    with pytest.raises(ConfigurationError, match=pattern):
        call()


def test_bonded_body_moves_and_is_read_only():
    body = simple_cubic((0, 0, 0), (4, 4, 4), 1.0)
    moved = body.translated((1.0, 2.0, 3.0))
    assert np.allclose(moved.position - body.position, (1.0, 2.0, 3.0))
    turn = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # 90° about z
    turned = body.rotated(turn, about=(2.0, 2.0, 2.0))
    assert np.allclose(np.sort(turned.position, axis=0), np.sort(body.position, axis=0))
    assert np.array_equal(turned.pairs, body.pairs)
    with pytest.raises(ConfigurationError, match="matrix"):
        body.rotated(2.0 * np.eye(3))
    with pytest.raises(ValueError):
        body.position[0, 0] = 5.0  # the arrays are read-only: the dataclass is frozen
    assert isinstance(body, BondedBody) and body.group.dtype == np.int64
