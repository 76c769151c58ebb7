"""Shared pieces of history-dependent tangential (and rolling) springs.

Used by the tangential laws in :mod:`granum.models.contact`: keeping the stored spring in the
current tangent plane, and the Coulomb cap of Eq. (5) of the review
(|F_t| ≤ μ F_n, Cundall & Strack 1979).
"""

import math

from numba import njit


@njit(cache=True, inline="always")
def project_spring(sx, sy, sz, nx, ny, nz):
    """Rotate the stored spring into the plane normal to n, keeping its length.

    The contact plane turns as the particles roll around each other; projecting and rescaling
    keeps the stored elastic displacement objective (Luding 2008, Granul. Matter 10:235, §2.2).
    """
    old = sx * sx + sy * sy + sz * sz
    if old == 0.0:
        return sx, sy, sz
    along = sx * nx + sy * ny + sz * nz
    px = sx - along * nx
    py = sy - along * ny
    pz = sz - along * nz
    # |p|² = old (1 - x) with x = along²/old: rescale by (1 - x)^(-1/2). The contact plane turns
    # by a tiny angle per step, so x is usually far below 1e-4, where the series
    # 1 + x/2 + 3x²/8 is exact to 1e-12 and spares a square root and a division.
    tilt = along * along / old if along != 0.0 else 0.0
    if tilt < 1e-4:
        scale = 1.0 + tilt * (0.5 + 0.375 * tilt)
        return px * scale, py * scale, pz * scale
    if tilt < 1.0:
        scale = 1.0 / math.sqrt(1.0 - tilt)
        return px * scale, py * scale, pz * scale
    return px, py, pz


@njit(cache=True, inline="always")
def spring_dashpot_capped(sx, sy, sz, vtx, vty, vtz, stiffness, damping, limit, dt):
    """Increment the spring by v_t dt, form F = -k s - c v_t, cap |F| at ``limit``.

    Returns (fx, fy, fz, sx, sy, sz). When the cap is reached the contact slides: the force is
    limit × the direction of the trial force, and the spring is reset to hold exactly that force
    (-F/k), so sliding is not followed by a spurious elastic rebound.
    """
    sx += vtx * dt
    sy += vty * dt
    sz += vtz * dt
    fx = -stiffness * sx - damping * vtx
    fy = -stiffness * sy - damping * vty
    fz = -stiffness * sz - damping * vtz
    fx, fy, fz, sx, sy, sz, _ = _coulomb_cap(fx, fy, fz, sx, sy, sz, stiffness, limit)
    return fx, fy, fz, sx, sy, sz


@njit(cache=True, inline="always")
def _coulomb_cap(fx, fy, fz, sx, sy, sz, stiffness, limit):
    """Cap the trial force |F| at ``limit``; when capped (sliding) the spring is reset to hold
    exactly the capped force (-F/k). Returns (fx, fy, fz, sx, sy, sz, sliding)."""
    squared = fx * fx + fy * fy + fz * fz
    if squared <= limit * limit:
        return fx, fy, fz, sx, sy, sz, False
    magnitude = math.sqrt(squared)
    if magnitude > 0.0:
        scale = limit / magnitude
        fx *= scale
        fy *= scale
        fz *= scale
    if stiffness > 0.0:
        compliance = 1.0 / stiffness
        sx = -fx * compliance
        sy = -fy * compliance
        sz = -fz * compliance
    return fx, fy, fz, sx, sy, sz, True


@njit(cache=True, inline="always")
def spring_capped_dashpot_when_sticking(sx, sy, sz, nx, ny, nz, vtx, vty, vtz, stiffness,
                                        damping, limit, dt):
    """LIGGGHTS' order of a history step (tangential_model_history.h,
    TangentialModel<TANGENTIAL_HISTORY>::surfacesIntersect, read for this note): increment the
    spring by v_t dt, then drop its normal part (no rescaling); cap the spring force -k s alone
    at ``limit``; add the dashpot -c v_t only while it sticks (uncapped), none while it slides.

    Returns (fx, fy, fz, sx, sy, sz). Sliding resets the spring to hold the capped force (-F/k),
    as in :func:`spring_dashpot_capped`.
    """
    sx += vtx * dt
    sy += vty * dt
    sz += vtz * dt
    along = sx * nx + sy * ny + sz * nz
    sx -= along * nx
    sy -= along * ny
    sz -= along * nz
    fx, fy, fz, sx, sy, sz, sliding = _coulomb_cap(-stiffness * sx, -stiffness * sy,
                                                   -stiffness * sz, sx, sy, sz, stiffness,
                                                   limit)
    if sliding:
        return fx, fy, fz, sx, sy, sz
    return fx - damping * vtx, fy - damping * vty, fz - damping * vtz, sx, sy, sz
