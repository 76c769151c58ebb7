"""Mindlin no-slip tangential force with Coulomb cap (Mindlin 1949; Di Renzo & Di Maio 2004,
Chem. Eng. Sci. 59:525; the convention of EDEM's Hertz–Mindlin and LIGGGHTS' ``tangential
history``):

    S_t = 8 G* √(R* δ),   F_t = -S_t ξ - 2 √(5/6) β √(S_t m*) v_t,   |F_t| ≤ μ F_n

ξ is the accumulated tangential displacement, rotated into the current tangent plane every step
and dropped when the contact opens. As in LIGGGHTS the current stiffness multiplies the whole
stored displacement (not energy-consistent on unloading; Thornton et al. 2011 discuss better
incremental schemes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ...kernels.tangential import project_spring, spring_dashpot_capped
from .base import LawPart, register
from .hertz import damping_scale


@njit(cache=True, inline="always")
def mindlin_tangential_force(nx, ny, nz, vtx, vty, vtz, overlap, normal_force, normal_stiffness,
                             normal_damping, radius_eff, mass_eff, dt, shear_eff, friction,
                             damping, sx, sy, sz):
    """``damping`` is ``hertz.damping_scale(8 G*, β)``: c_t = damping × √(m* √(R* δ))."""
    root = math.sqrt(radius_eff * overlap)
    stiffness = 8.0 * shear_eff * root
    dashpot = damping * math.sqrt(mass_eff * root)
    sx, sy, sz = project_spring(sx, sy, sz, nx, ny, nz)
    limit = friction * max(normal_force, 0.0)
    return spring_dashpot_capped(sx, sy, sz, vtx, vty, vtz, stiffness, dashpot, limit, dt)


@register
@dataclass(frozen=True)
class Mindlin(LawPart):
    """Mindlin no-slip tangential spring with restitution damping and Coulomb cap."""

    kind = "tangential"
    name = "mindlin"
    properties = ("shear_eff", "friction", "damping")
    history = ("spring_x", "spring_y", "spring_z")
    force = staticmethod(mindlin_tangential_force)

    def pair_values(self, pair):
        return {"damping": damping_scale(8.0 * pair.shear_eff, pair.damping_ratio)}
