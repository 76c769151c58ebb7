"""Linear tangential spring with Coulomb cap (Cundall & Strack 1979; the review's Eq. 5).

    ξ ← (ξ rotated into the tangent plane) + v_t Δt
    F_t = -k_t ξ - c_t v_t,   |F_t| ≤ μ F_n

k_t is ``stiffness`` (N/m) when given, else ``stiffness_ratio`` × the normal law's current
stiffness (2/7 by default, which gives tangential and normal oscillations of a sphere the same
period: Schäfer et al. 1996). c_t = 2 β √(k_t m*) × ``damping_scale``, β from the restitution,
so the tangential oscillator is damped like the normal one. The spring is the contact's history:
it is carried over neighbour-list rebuilds and dropped when the contact opens.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ...errors import ConfigurationError, require_positive
from ...kernels.tangential import project_spring, spring_dashpot_capped
from .base import LawPart, register

# k_t / k_n giving tangential and normal oscillations of a sphere the same period (module docs)
DEFAULT_STIFFNESS_RATIO = 2.0 / 7.0


@njit(cache=True, inline="always")
def linear_tangential_force(nx, ny, nz, vtx, vty, vtz, overlap, normal_force, normal_stiffness,
                            normal_damping, radius_eff, mass_eff, dt, friction, damping_ratio,
                            stiffness, stiffness_ratio, damping_scale, sx, sy, sz):
    k = stiffness if stiffness > 0.0 else stiffness_ratio * normal_stiffness
    c = 2.0 * damping_scale * damping_ratio * math.sqrt(k * mass_eff)
    sx, sy, sz = project_spring(sx, sy, sz, nx, ny, nz)
    limit = friction * max(normal_force, 0.0)
    return spring_dashpot_capped(sx, sy, sz, vtx, vty, vtz, k, c, limit, dt)


@register
@dataclass(frozen=True)
class LinearTangential(LawPart):
    """Linear tangential spring–dashpot with Coulomb cap."""

    stiffness: float | None = None
    stiffness_ratio: float = DEFAULT_STIFFNESS_RATIO
    damping_scale: float = 1.0

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "stiffness": "N/m, > 0; k_t; null: stiffness_ratio × the normal stiffness",
        "stiffness_ratio": "dimensionless, > 0; k_t / k_n, when stiffness is null",
        "damping_scale": "dimensionless, ≥ 0; multiplies the restitution damping; 0: none",
    }
    kind = "tangential"
    name = "linear"
    properties = ("friction", "damping_ratio", "stiffness", "stiffness_ratio", "damping_scale")
    history = ("spring_x", "spring_y", "spring_z")
    force = staticmethod(linear_tangential_force)

    def __post_init__(self):
        if self.stiffness is not None:
            require_positive("contact.tangential.stiffness", self.stiffness, "N/m")
        require_positive("contact.tangential.stiffness_ratio", self.stiffness_ratio)
        if self.stiffness is not None and self.stiffness_ratio != DEFAULT_STIFFNESS_RATIO:
            # k_t given is used as it is: the ratio to the normal stiffness would do nothing
            raise ConfigurationError("contact.tangential.stiffness_ratio", self.stiffness_ratio,
                                     f"{DEFAULT_STIFFNESS_RATIO:.6g} (the default) when "
                                     "stiffness is given: give one of stiffness or "
                                     "stiffness_ratio")
        if not float(self.damping_scale) >= 0.0:
            raise ConfigurationError("contact.tangential.damping_scale", self.damping_scale,
                                     "a number ≥ 0")

    def ignores(self):
        # damping_scale 0 turns the restitution damping of the tangential spring off
        return ("restitution",) if self.damping_scale == 0.0 else ()

    def pair_values(self, pair):
        return {"stiffness": self.stiffness or 0.0, "stiffness_ratio": self.stiffness_ratio,
                "damping_scale": self.damping_scale}
