"""Elastic–plastic spring–dashpot rolling resistance (EPSD, type C of Ai, Chen, Rotter & Ooi
2011, Powder Technol. 206:269, their model C; after Iwashita & Oda 1998, J. Eng. Mech.
124:285):

    M_k ← M_k - k_r ω_r Δt,          k_r = 2.25 k_n μ_r² R*²
    |M_k| ≤ M_m = μ_r R* F_n          (full mobilisation: the spring holds M_m)
    M_d = -C_r ω_r   while |M_k| < M_m,   -f C_r ω_r   once |M_k| = M_m
    C_r = 2 η_r √(I_r k_r)
    M_r = M_k + M_d

ω_r is the rolling part of ω_i - ω_j (projection on the contact plane), k_n the current
normal stiffness offered by the normal law (for Hertz the tangent 2 E* √(R* δ)), F_n the normal
force (≥ 0), μ_r the interaction's ``rolling_friction``. The spring torque M_k is the contact's
history: it is turned into the current contact plane each step (keeping its magnitude) and dropped
when the contact opens.

``damping_ratio`` is η_r, 0 by default (the undamped model); Ai et al. (2011) recommend about
0.3. The default stays 0 because the calibrated and validated cases were set up without the
dashpot and it changes bulk results a lot: the soybean heap of examples/angle_of_repose.py stands
at 24.0° (μ = 0.15) and 30.9° (μ = 0.6) with η_r = 0 but at 32.4° and 32.9° with η_r = 0.3 —
the rolling dashpot, uncapped while the spring is elastic, then holds the heap on its own and
the heap no longer follows friction (measured for issue #17; tests/validation/
test_angle_of_repose.py). Set η_r explicitly for settling cases where resting spheres must be
still. Without the dashpot (η_r = 0) a sphere that stops rolling keeps rocking on its rolling
spring: the spring is
mobilised at M_m when the sphere stops and then oscillates undamped, at an amplitude of
r M_m/√(k_r I_r) = g √(m / (2.25 × 1.4 k_n)) on a plane (3.3 mm/s for a 5 mm glass-like bead
with E = 10 MPa: tests/validation/test_rolling.py). ``plastic_damping`` is Ai's f (0: no dashpot
once the spring is fully mobilised, 1: keep it). I_r is Ai's inertia about the
contact point, (1/(I_i + m_i r_i²) + 1/(I_j + m_j r_j²))⁻¹; with only m* and R* available it
is taken as (7/5) m* R*², exact for a sphere on a wall and a lower bound for two solid spheres
(the same argument as for the type A cap in :mod:`.rolling_constant_torque`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ...errors import ConfigurationError, require_range
from ...kernels.tangential import project_spring
from .base import LawPart, register

# Ai et al. 2011: k_r = 2.25 k_n μ_r² R*²
ROLLING_STIFFNESS_FACTOR = 2.25
# I_r = CONTACT_INERTIA_FACTOR * m* R*² (sphere about its contact point: 2/5 + 1)
CONTACT_INERTIA_FACTOR = 1.4


@njit(cache=True)
def epsd_rolling(nx, ny, nz, wx, wy, wz, overlap, normal_force, normal_stiffness, radius_eff,
                 mass_eff, dt, rolling_friction, damping_ratio, plastic_damping, mx, my, mz):
    along = wx * nx + wy * ny + wz * nz
    rx = wx - along * nx
    ry = wy - along * ny
    rz = wz - along * nz
    mx, my, mz = project_spring(mx, my, mz, nx, ny, nz)
    stiffness = (ROLLING_STIFFNESS_FACTOR * max(normal_stiffness, 0.0) * rolling_friction
                 * rolling_friction * radius_eff * radius_eff)
    mx -= stiffness * rx * dt
    my -= stiffness * ry * dt
    mz -= stiffness * rz * dt
    limit = rolling_friction * radius_eff * max(normal_force, 0.0)
    magnitude = math.sqrt(mx * mx + my * my + mz * mz)
    damping = 2.0 * damping_ratio * math.sqrt(CONTACT_INERTIA_FACTOR * mass_eff * radius_eff
                                              * radius_eff * stiffness)
    if magnitude >= limit:
        if magnitude > 0.0:
            scale = limit / magnitude
            mx *= scale
            my *= scale
            mz *= scale
        damping *= plastic_damping
    return mx - damping * rx, my - damping * ry, mz - damping * rz, mx, my, mz


@register
@dataclass(frozen=True)
class EPSDRolling(LawPart):
    """Elastic–plastic spring–dashpot rolling resistance (Ai et al. 2011, type C).

    ``damping_ratio``: η_r in [0, 1] (fraction of the critical rolling damping; 0 by default,
    the undamped model, which rocks after stopping; Ai et al. 2011 recommend about 0.3, which
    brings resting spheres to rest but changes bulk results: the module docstring);
    ``plastic_damping``: Ai's f, 0 or 1 (whether the dashpot acts once the spring is mobilised).
    """

    damping_ratio: float = 0.0
    plastic_damping: float = 0.0

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "damping_ratio": "dimensionless, in [0, 1]; η_r, fraction of the critical rolling damping",
        "plastic_damping": "dimensionless, in [0, 1]; Ai's f: 1 keeps the dashpot once the "
                           "spring is mobilised, 0 drops it; needs damping_ratio > 0",
    }
    kind = "rolling"
    name = "epsd"
    properties = ("rolling_friction", "damping_ratio_r", "plastic_damping")
    history = ("torque_x", "torque_y", "torque_z")
    force = staticmethod(epsd_rolling)

    def __post_init__(self):
        require_range("contact.rolling.damping_ratio", self.damping_ratio, 0.0, 1.0)
        require_range("contact.rolling.plastic_damping", self.plastic_damping, 0.0, 1.0)
        if self.plastic_damping != 0.0 and self.damping_ratio == 0.0:
            # f scales the dashpot, which η_r = 0 leaves out: the value would have no effect
            raise ConfigurationError("contact.rolling.plastic_damping", self.plastic_damping,
                                     "0 while damping_ratio is 0 (it scales the rolling "
                                     "dashpot once the spring is mobilised, and η_r = 0 has "
                                     "none): give damping_ratio > 0 or leave plastic_damping "
                                     "out")

    def pair_values(self, pair):
        return {"damping_ratio_r": self.damping_ratio, "plastic_damping": self.plastic_damping}
