"""van der Waals attraction between spheres (Hamaker 1937, Physica 4:1058, in the Derjaguin
limit of surface separations small against the radii; Israelachvili, *Intermolecular and
Surface Forces*, 3rd ed. 2011, ch. 13):

    F = -A R* / (6 s²),   s = max(S, s_min)

A is the Hamaker constant (J), S = -δ the surface separation and s_min the minimum separation
(``min_separation``; 0.4 nm by default, the value common in DEM of fine powders, e.g. Yang,
Zou & Yu 2000, Phys. Rev. E 62:3900), at and below which the force keeps its contact value
-A R*/(6 s_min²), also while the spheres overlap. ``cutoff`` is the separation beyond which the
force is dropped (the law's reach; None: √1000 s_min, where the force has fallen to 0.1 % of its
contact value, so the jump to zero there is that small). Hamaker constants of solids across air
lie in about 1e-21..1e-18 J (Israelachvili ch. 13); a value outside that range warns.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

from numba import njit

from ...errors import ConfigurationError, require_positive
from .base import LawPart, register

HAMAKER_TYPICAL = (1e-21, 1e-18)
DEFAULT_MIN_SEPARATION = 4e-10
DEFAULT_CUTOFF_RATIO = math.sqrt(1000.0)


@njit(cache=True)
def van_der_waals_force(overlap, overlap_rate, radius_eff, mass_eff, dt, hamaker,
                        min_separation, cutoff):
    separation = -overlap
    if separation > cutoff:
        return 0.0
    gap = max(separation, min_separation)
    return -hamaker * radius_eff / (6.0 * gap * gap)


@register
@dataclass(frozen=True)
class VanDerWaals(LawPart):
    """Hamaker sphere–sphere attraction -A R*/(6 s²) with a minimum separation s_min.

    ``hamaker`` A (J, > 0; typically 1e-21..1e-18), ``min_separation`` s_min (m, > 0),
    ``cutoff`` (m, > s_min) or None for √1000 s_min.
    """

    hamaker: float = 1e-20
    min_separation: float = DEFAULT_MIN_SEPARATION
    cutoff: float | None = None

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "hamaker": "J, > 0; the Hamaker constant A, typically 1e-21 to 1e-18",
        "min_separation": "m, > 0; s_min, where the force stops growing",
        "cutoff": "m, > min_separation; null: √1000 × min_separation",
    }
    kind = "cohesion"
    name = "van_der_waals"
    properties = ("hamaker", "min_separation", "cutoff")
    acts_apart = True
    force = staticmethod(van_der_waals_force)

    def __post_init__(self):
        key = "contact.cohesion."
        require_positive(key + "hamaker", self.hamaker, "J")
        low, high = HAMAKER_TYPICAL
        if not low <= self.hamaker <= high:
            warnings.warn(f"{key}hamaker = {self.hamaker!r} J is outside the typical range of "
                          f"Hamaker constants, {low:g}..{high:g} J (Israelachvili 2011, ch. 13): "
                          "check the units", UserWarning, stacklevel=3)
        require_positive(key + "min_separation", self.min_separation, "m")
        if self.cutoff is not None:
            require_positive(key + "cutoff", self.cutoff, "m")
            if self.cutoff <= self.min_separation:
                raise ConfigurationError(key + "cutoff", self.cutoff,
                                         f"a distance > min_separation = {self.min_separation} m")

    @property
    def cutoff_distance(self) -> float:
        if self.cutoff is not None:
            return self.cutoff
        return DEFAULT_CUTOFF_RATIO * self.min_separation

    def pair_values(self, pair):
        return {"hamaker": self.hamaker, "min_separation": self.min_separation,
                "cutoff": self.cutoff_distance}

    def reach(self, pair, largest_radius):
        return self.cutoff_distance
