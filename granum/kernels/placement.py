"""Random sequential placement of non-overlapping spheres in a box or cylinder region
(compiled), for particle factories.

Region rows (``region`` float64 array):

- box (kind 0): lower (3), upper (3);
- cylinder (kind 1): base centre (3), unit axis (3), radius, height, and two unit vectors (6)
  completing the axis to an orthonormal basis.

Each sphere is placed wholly inside the region, at a uniform random position, clear of the
spheres already placed and of the ``existing`` ones (a cell grid over the region's bounding box
grown by the largest diameter).
"""

import math

import numpy as np
from numba import njit

REGION_BOX = 0
REGION_CYLINDER = 1


@njit(cache=True)
def _cell(x, lower, cell_size, dims, a):
    c = int(math.floor((x - lower[a]) / cell_size))
    if c < 0:
        return 0
    if c >= dims[a]:
        return dims[a] - 1
    return c


@njit(cache=True)
def _sample(kind, region, r, out):
    """A uniform random centre for a sphere of radius r wholly inside the region; returns
    False if it cannot fit."""
    if kind == REGION_BOX:
        for a in range(3):
            span = region[3 + a] - region[a] - 2.0 * r
            if span < 0.0:
                return False
            out[a] = region[a] + r + np.random.random() * span
        return True
    radius = region[6] - r
    height = region[7] - 2.0 * r
    if radius < 0.0 or height < 0.0:
        return False
    rho = radius * math.sqrt(np.random.random())
    phi = 2.0 * math.pi * np.random.random()
    h = r + np.random.random() * height
    cu = rho * math.cos(phi)
    cv = rho * math.sin(phi)
    for a in range(3):
        out[a] = region[a] + h * region[3 + a] + cu * region[8 + a] + cv * region[11 + a]
    return True


@njit(cache=True)
def place_in_region(radii, kind, region, lower, upper, existing_position, existing_radius,
                    max_attempts, seed):
    """Place spheres of ``radii`` in order; [lower, upper] bounds the region.

    Returns (positions (n, 3), placed): the first ``placed`` rows are valid; placement stops at
    the first sphere without a free spot after ``max_attempts`` tries."""
    np.random.seed(seed)
    n = radii.shape[0]
    largest = 0.0
    for r in radii:
        largest = max(largest, r)
    for r in existing_radius:
        largest = max(largest, r)
    cell_size = max(2.0 * largest, 1e-12)
    grow = 2.0 * largest
    lo = np.empty(3)
    dims = np.empty(3, dtype=np.int64)
    for a in range(3):
        lo[a] = lower[a] - grow
        dims[a] = max(1, int(math.ceil((upper[a] - lower[a] + 2.0 * grow) / cell_size)))
    total = n + existing_radius.shape[0]
    head = np.full(dims[0] * dims[1] * dims[2], -1, dtype=np.int64)
    following = np.full(total, -1, dtype=np.int64)
    px = np.empty((total, 3))
    pr = np.empty(total)
    count = 0
    for e in range(existing_radius.shape[0]):
        # element by element: a row assignment compiles Numba's shape-mismatch message (~2 s)
        for a in range(3):
            px[count, a] = existing_position[e, a]
        pr[count] = existing_radius[e]
        index = 0
        for a in range(3):
            index = index * dims[a] + _cell(px[count, a], lo, cell_size, dims, a)
        following[count] = head[index]
        head[index] = count
        count += 1
    out = np.empty((n, 3))
    x = np.empty(3)
    for p in range(n):
        r = radii[p]
        placed = False
        for _ in range(max_attempts):
            if not _sample(kind, region, r, x):
                break
            c0 = _cell(x[0], lo, cell_size, dims, 0)
            c1 = _cell(x[1], lo, cell_size, dims, 1)
            c2 = _cell(x[2], lo, cell_size, dims, 2)
            free = True
            for g0 in range(max(c0 - 1, 0), min(c0 + 2, dims[0])):
                for g1 in range(max(c1 - 1, 0), min(c1 + 2, dims[1])):
                    for g2 in range(max(c2 - 1, 0), min(c2 + 2, dims[2])):
                        q = head[(g0 * dims[1] + g1) * dims[2] + g2]
                        while q >= 0 and free:
                            d = 0.0
                            for a in range(3):
                                d += (px[q, a] - x[a]) ** 2
                            if d < (pr[q] + r) ** 2:
                                free = False
                            q = following[q]
            if free:
                placed = True
                break
        if not placed:
            return out, p
        for a in range(3):
            out[p, a] = x[a]
            px[count, a] = x[a]
        pr[count] = r
        index = (c0 * dims[1] + c1) * dims[2] + c2
        following[count] = head[index]
        head[index] = count
        count += 1
    return out, n


# -- clumps ------------------------------------------------------------------------------------
#: why a clump could not be placed (the third value :func:`place_clumps` returns)
CLUMP_PLACED = 0
CLUMP_NEVER_INSIDE = 1  # no try put every member wholly inside the region
CLUMP_NO_FREE_SPOT = 2  # tries fit the region but every one overlapped a sphere already there


@njit(cache=True)
def _inside(kind, region, x, r):
    """True when the sphere of centre x and radius r lies wholly inside the region."""
    if kind == REGION_BOX:
        for a in range(3):
            if x[a] - r < region[a] or x[a] + r > region[3 + a]:
                return False
        return True
    h = 0.0
    for a in range(3):
        h += (x[a] - region[a]) * region[3 + a]
    if h - r < 0.0 or h + r > region[7]:
        return False
    rho2 = 0.0
    for a in range(3):
        d = x[a] - region[a] - h * region[3 + a]
        rho2 += d * d
    return rho2 <= (region[6] - r) ** 2 and region[6] >= r


@njit(cache=True)
def random_quaternion(out):
    """A rotation drawn uniformly on SO(3): Shoemake's subgroup algorithm (K. Shoemake,
    "Uniform random rotations", Graphics Gems III, 1992, pp. 124-132) — three uniform numbers
    give a unit quaternion uniform on the 3-sphere, whose rotations are uniform (Haar)."""
    u1 = np.random.random()
    u2 = np.random.random()
    u3 = np.random.random()
    a = math.sqrt(1.0 - u1)
    b = math.sqrt(u1)
    out[0] = b * math.cos(2.0 * math.pi * u3)  # w
    out[1] = a * math.sin(2.0 * math.pi * u2)
    out[2] = a * math.cos(2.0 * math.pi * u2)
    out[3] = b * math.sin(2.0 * math.pi * u3)


@njit(cache=True)
def rotate(q, v, out):
    """out = R(q) v for a unit quaternion q = (w, x, y, z)."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    out[0] = (1 - 2 * (y * y + z * z)) * v[0] + 2 * (x * y - w * z) * v[1] \
        + 2 * (x * z + w * y) * v[2]
    out[1] = 2 * (x * y + w * z) * v[0] + (1 - 2 * (x * x + z * z)) * v[1] \
        + 2 * (y * z - w * x) * v[2]
    out[2] = 2 * (x * z - w * y) * v[0] + 2 * (y * z + w * x) * v[1] \
        + (1 - 2 * (x * x + y * y)) * v[2]


@njit(cache=True)
def place_clumps(offsets, member_radius, count, kind, region, lower, upper, existing_position,
                 existing_radius, max_attempts, seed):
    """Place ``count`` rigid clumps of one shape in the region (random sequential addition).

    ``offsets`` (M, 3): the members' centres about the clump's centre of mass in the shape's
    own frame; ``member_radius`` (M,). Each try draws a centre of mass uniformly in the region
    and an orientation uniformly on SO(3) (:func:`random_quaternion`); it is kept when every
    member lies wholly inside the region and clear of every sphere already there (``existing``
    and the members of the clumps placed before; the members of one clump overlap each other
    by design and are not compared).

    Returns (centres (count, 3), quaternions (count, 4) rotating the shape's frame into space,
    placed, why): the first ``placed`` rows are valid; placement stops at the first clump
    without a spot after ``max_attempts`` tries, and ``why`` says what those tries met
    (CLUMP_NEVER_INSIDE: none fitted the region at all; CLUMP_NO_FREE_SPOT: the region is too
    full)."""
    np.random.seed(seed)
    m = member_radius.shape[0]
    largest = 0.0
    for r in member_radius:
        largest = max(largest, r)
    for r in existing_radius:
        largest = max(largest, r)
    total = count * m + existing_radius.shape[0]
    grow = 2.0 * largest
    # cells of at least the largest diameter, and no more than about four per sphere (a sparse
    # fill of small clumps in a large box would otherwise allocate a huge grid)
    cell_size = max(2.0 * largest, 1e-12)
    while True:
        cells = 1.0
        for a in range(3):
            cells *= max(1.0, math.ceil((upper[a] - lower[a] + 2.0 * grow) / cell_size))
        if cells <= 4.0 * total + 64.0:
            break
        cell_size *= 1.26
    lo = np.empty(3)
    dims = np.empty(3, dtype=np.int64)
    for a in range(3):
        lo[a] = lower[a] - grow
        dims[a] = max(1, int(math.ceil((upper[a] - lower[a] + 2.0 * grow) / cell_size)))
    head = np.full(dims[0] * dims[1] * dims[2], -1, dtype=np.int64)
    following = np.full(total, -1, dtype=np.int64)
    px = np.empty((total, 3))
    pr = np.empty(total)
    stored = 0
    for e in range(existing_radius.shape[0]):
        index = 0
        for a in range(3):
            px[stored, a] = existing_position[e, a]
            index = index * dims[a] + _cell(px[stored, a], lo, cell_size, dims, a)
        pr[stored] = existing_radius[e]
        following[stored] = head[index]
        head[index] = stored
        stored += 1
    centres = np.zeros((count, 3))
    quaternions = np.zeros((count, 4))
    com = np.empty(3)
    q = np.empty(4)
    members = np.empty((m, 3))
    x = np.empty(3)
    for k in range(count):
        placed = False
        fitted = False
        for _ in range(max_attempts):
            _sample(kind, region, 0.0, com)
            random_quaternion(q)
            inside = True
            for i in range(m):
                rotate(q, offsets[i], x)
                for a in range(3):
                    members[i, a] = com[a] + x[a]
                if not _inside(kind, region, members[i], member_radius[i]):
                    inside = False
                    break
            if not inside:
                continue
            fitted = True
            free = True
            for i in range(m):
                c0 = _cell(members[i, 0], lo, cell_size, dims, 0)
                c1 = _cell(members[i, 1], lo, cell_size, dims, 1)
                c2 = _cell(members[i, 2], lo, cell_size, dims, 2)
                for g0 in range(max(c0 - 1, 0), min(c0 + 2, dims[0])):
                    for g1 in range(max(c1 - 1, 0), min(c1 + 2, dims[1])):
                        for g2 in range(max(c2 - 1, 0), min(c2 + 2, dims[2])):
                            p = head[(g0 * dims[1] + g1) * dims[2] + g2]
                            while p >= 0 and free:
                                d = 0.0
                                for a in range(3):
                                    d += (px[p, a] - members[i, a]) ** 2
                                if d < (pr[p] + member_radius[i]) ** 2:
                                    free = False
                                p = following[p]
                if not free:
                    break
            if free:
                placed = True
                break
        if not placed:
            return centres, quaternions, k, CLUMP_NO_FREE_SPOT if fitted else CLUMP_NEVER_INSIDE
        for a in range(3):
            centres[k, a] = com[a]
        for a in range(4):
            quaternions[k, a] = q[a]
        for i in range(m):
            index = 0
            for a in range(3):
                px[stored, a] = members[i, a]
                index = index * dims[a] + _cell(members[i, a], lo, cell_size, dims, a)
            pr[stored] = member_radius[i]
            following[stored] = head[index]
            head[index] = stored
            stored += 1
    return centres, quaternions, count, CLUMP_PLACED
