"""Hertz normal force with restitution-based viscous damping.

Elastic part (Hertz 1882; the review's Eqs. 15–18 — with the prefactor 4/3, the review's 4/2 is a
misprint, cf. Johnson 1985 Eq. 4.23):

    F_el = 4/3 E* √R* δ^{3/2},   S_n = dF_el/dδ = 2 E* √(R* δ)

Damping as in EDEM and LIGGGHTS' ``model hertz`` (Tsuji, Tanaka & Ishida 1992, Powder Technol.
71:239; the 2√(5/6) factor of Di Renzo & Di Maio 2004):

    F_d = 2 √(5/6) β √(S_n m*) δ̇,   β = -ln e / √(ln² e + π²)

With the dashpot free to pull at the end of the contact (``allow_attraction=True``, the default,
as in LIGGGHTS without ``limitForce`` and in EDEM) this damping returns the requested e at every
impact speed: an accurate integration of the law reproduces e to 1e-9 (tests/validation), in line
with the exact solution of Antypov & Elliott (2011, EPL 94:50004). ``allow_attraction=False``
clips the total force at zero; the contact then ends early and e comes out higher (0.1 → 0.25,
0.5 → 0.55, 0.9 → 0.90, measured).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from .base import LawPart, register

DAMPING_FACTOR = 2.0 * math.sqrt(5.0 / 6.0)


def damping_scale(stiffness_factor: float, damping_ratio: float) -> float:
    """2 √(5/6) β √(stiffness_factor): the pair constant of the restitution dashpot
    c = 2 √(5/6) β √(S m*) when S = stiffness_factor × √(R* δ) (Hertz: 2E*; Mindlin: 8G*), so
    that c = damping_scale × √(m* √(R* δ)). The laws use this form because the normal and the
    tangential dashpot then share one square root, √(m* √(R* δ)), which the compiler computes
    once per contact (measured: a few % of the pair loop of the settled bed)."""
    return DAMPING_FACTOR * damping_ratio * math.sqrt(stiffness_factor)


@njit(cache=True, inline="always")
def hertz_normal_force(overlap, overlap_rate, radius_eff, mass_eff, youngs_eff, damping,
                       attraction):
    """Hertz force, S_n and dashpot c; ``damping`` is ``damping_scale(2 E*, β)``."""
    root = math.sqrt(radius_eff * overlap)
    stiffness = 2.0 * youngs_eff * root
    dashpot = damping * math.sqrt(mass_eff * root)
    force = (2.0 / 3.0) * stiffness * overlap + dashpot * overlap_rate
    if force < 0.0 and attraction == 0.0:
        force = 0.0
    return force, stiffness, dashpot


@register
@dataclass(frozen=True)
class Hertz(LawPart):
    """Hertz normal contact with EDEM/LIGGGHTS restitution damping."""

    allow_attraction: bool = True

    kind = "normal"
    name = "hertz"
    properties = ("youngs_eff", "damping", "attraction")
    force = staticmethod(hertz_normal_force)

    def pair_values(self, pair):
        return {"damping": damping_scale(2.0 * pair.youngs_eff, pair.damping_ratio),
                "attraction": 1.0 if self.allow_attraction else 0.0}
