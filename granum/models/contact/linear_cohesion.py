"""Linear cohesion, "simplified JKR" in the cohesion-energy-density form (EDEM's linear
cohesion; LIGGGHTS' ``cohesion sjkr``; cf. Johnson, Kendall & Roberts 1971 for the idea of an
adhesive force proportional to the contact area):

    F_c = -k A,   A = π δ R*

k is the cohesion energy density (J/m³ = N/m²) and A the contact area; the force is added to
the normal force while the particles overlap and vanishes at δ = 0 (continuous at opening).
Note that codes differ in A: LIGGGHTS' ``sjkr`` uses the area of the geometric intersection
circle, ≈ 2π δ R*, so its k is half of the k that gives the same force here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ...errors import require_range
from .base import LawPart, register


@njit(cache=True)
def linear_cohesion_force(overlap, overlap_rate, radius_eff, mass_eff, dt, energy_density):
    return -energy_density * math.pi * overlap * radius_eff


@register
@dataclass(frozen=True)
class LinearCohesion(LawPart):
    """F = -k π δ R*; ``energy_density`` k in J/m³ (≥ 0)."""

    energy_density: float = 0.0

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "energy_density": "J/m³, ≥ 0; cohesion energy density k in F = -k π δ R*",
    }
    kind = "cohesion"
    name = "linear_cohesion"
    properties = ("energy_density",)
    force = staticmethod(linear_cohesion_force)

    def __post_init__(self):
        require_range("contact.cohesion.energy_density", self.energy_density, 0.0, math.inf,
                      high_open=True, unit="J/m³")

    def pair_values(self, pair):
        return {"energy_density": self.energy_density}
