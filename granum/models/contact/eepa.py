"""Edinburgh elasto-plastic adhesion model, EEPA (Morrissey 2013, PhD thesis, University of
Edinburgh; Thakur, Morrissey, Sun, Chen & Ooi 2014, Granular Matter 16:383):

    f = -f0 + k1 δⁿ                   on first loading        (k2 (δⁿ - δpⁿ) ≥ k1 δⁿ)
        -f0 + k2 (δⁿ - δpⁿ)           un- and reloading       (k1 δⁿ > k2 (δⁿ - δpⁿ) > -k_adh δ^χ)
        -f0 - k_adh δ^χ               adhesive branch         (-k_adh δ^χ ≥ k2 (δⁿ - δpⁿ))
    plus the viscous force 2 √(5/6) β √(S m*) δ̇,  S = n k1 δ^{n-1}

f0 is the constant pull-off force (``pull_off_force``, N; it acts on every contact, so the force
jumps by f0 when a contact opens), n the loading exponent (3/2: Hertz-like, 1: linear), χ the
tensile exponent. k2 = k1 / (1 - λ_p) with the contact plasticity ratio λ_p, so the plastic
overlap on the loading branch is δp = λ_p^{1/n} δ; on the adhesive branch δp moves down so that
reloading follows a k2 curve again (as in Luding 2008). k1 is ``loading_stiffness`` (N/m^n) or,
by default, (4/3) E* R*^{2-n} (Hertz for n = 3/2).

The adhesive stiffness is ``adhesion_stiffness`` (N/m^χ) or follows from the surface energy Δγ
as in Thakur et al. (2014): the extra tensile force at the end of unloading is
f_min = (3/2) π Δγ a, with a = √(2 R* δp,max) the radius of the circle in which the undeformed
surfaces intersect at the largest plastic overlap (capped at half the unloading force
k2 δp,maxⁿ / 2, as PFC's and LIGGGHTS' implementations do); the unloading curve reaches -f0 - f_min
at δ_min, δ_minⁿ = δp,maxⁿ - f_min/k2, and k_adh = f_min / δ_min^χ. The largest tensile force of
a contact unloaded from δ_max is then f0 + f_min (the "pull-off" of the tests).

β is the damping ratio of the interaction's restitution (``damping_scale`` multiplies it; 0 turns
it off). History: δp,max and δp. The law does not act apart.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ...errors import ConfigurationError, require_positive, require_range
from .base import LawPart, register
from .hertz import DAMPING_FACTOR


@njit(cache=True)
def eepa_adhesion_stiffness(plastic_max, k2, radius_eff, exponent, adhesion_exponent,
                            surface_energy):
    """k_adh from the surface energy and the largest plastic overlap (see the module docstring)."""
    if plastic_max <= 0.0 or surface_energy == 0.0:
        return 0.0
    plastic_n = plastic_max ** exponent
    f_min = 1.5 * math.pi * surface_energy * math.sqrt(2.0 * radius_eff * plastic_max)
    f_min = min(f_min, 0.5 * k2 * plastic_n)
    delta_min = (plastic_n - f_min / k2) ** (1.0 / exponent)
    return f_min / delta_min ** adhesion_exponent


@njit(cache=True)
def eepa_normal_force(overlap, overlap_rate, radius_eff, mass_eff, youngs_eff, damping_ratio,
                      stiffness, plasticity_ratio, exponent, adhesion_exponent, pull_off,
                      surface_energy, adhesion_stiffness, damping_scale, plastic_max, plastic):
    if stiffness > 0.0:
        k1 = stiffness
    else:
        k1 = (4.0 / 3.0) * youngs_eff * radius_eff ** (2.0 - exponent)
    k2 = k1 / (1.0 - plasticity_ratio)
    power = overlap ** exponent
    lam = plasticity_ratio ** (1.0 / exponent)
    plastic_max = max(plastic_max, lam * overlap)
    plastic = max(plastic, lam * overlap)
    if adhesion_stiffness >= 0.0:
        k_adh = adhesion_stiffness
    else:
        k_adh = eepa_adhesion_stiffness(plastic_max, k2, radius_eff, exponent, adhesion_exponent,
                                        surface_energy)
    force = k2 * (power - plastic ** exponent)
    floor = -k_adh * overlap ** adhesion_exponent
    if force < floor:
        plastic = (power - floor / k2) ** (1.0 / exponent)
        force = floor
    tangent = exponent * k1 * overlap ** (exponent - 1.0)
    damping = DAMPING_FACTOR * damping_scale * damping_ratio * math.sqrt(tangent * mass_eff)
    return (force - pull_off + damping * overlap_rate, tangent, damping, plastic_max, plastic)


@register
@dataclass(frozen=True)
class EEPA(LawPart):
    """Edinburgh elasto-plastic adhesion model (Thakur et al. 2014); see the module docstring.

    ``plasticity_ratio`` λ_p in [0, 1); ``exponent`` n in [1, 2]; ``adhesion_exponent`` χ in
    (0, 3]; ``pull_off_force`` f0 ≥ 0 N; ``surface_energy`` Δγ ≥ 0 J/m², or
    ``adhesion_stiffness`` k_adh ≥ 0 N/m^χ directly; ``loading_stiffness`` k1 (N/m^n) or None
    for (4/3) E* R*^{2-n}; ``damping_scale`` ≥ 0.
    """

    plasticity_ratio: float = 0.5
    exponent: float = 1.5
    adhesion_exponent: float = 1.5
    pull_off_force: float = 0.0
    surface_energy: float = 0.0
    adhesion_stiffness: float | None = None
    loading_stiffness: float | None = None
    damping_scale: float = 1.0

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "plasticity_ratio": "dimensionless, in [0, 1); λ_p",
        "exponent": "dimensionless, in [1, 2]; n of the loading branch",
        "adhesion_exponent": "dimensionless, in (0, 3]; χ of the adhesive branch",
        "pull_off_force": "N, ≥ 0; constant pull-off f0",
        "surface_energy": "J/m², ≥ 0; Δγ; 0 when adhesion_stiffness is given",
        "adhesion_stiffness": "N/m^χ, ≥ 0; k_adh; null: from surface_energy",
        "loading_stiffness": "N/m^n, > 0; k1; null: (4/3) E* R*^(2-n)",
        "damping_scale": "dimensionless, ≥ 0; multiplies the restitution damping; 0: none",
    }
    kind = "normal"
    name = "eepa"
    properties = ("youngs_eff", "damping_ratio", "stiffness", "plasticity_ratio", "exponent",
                  "adhesion_exponent", "pull_off", "surface_energy", "adhesion_stiffness",
                  "damping_scale")
    history = ("plastic_overlap_max", "plastic_overlap")
    force = staticmethod(eepa_normal_force)

    def __post_init__(self):
        key = "contact.normal."
        require_range(key + "plasticity_ratio", self.plasticity_ratio, 0.0, 1.0, high_open=True)
        require_range(key + "exponent", self.exponent, 1.0, 2.0)
        require_range(key + "adhesion_exponent", self.adhesion_exponent, 0.0, 3.0,
                      low_open=True)
        for name, unit in (("pull_off_force", "N"), ("surface_energy", "J/m²"),
                           ("damping_scale", "")):
            require_range(key + name, getattr(self, name), 0.0, math.inf, high_open=True,
                          unit=unit)
        if self.adhesion_stiffness is not None:
            require_range(key + "adhesion_stiffness", self.adhesion_stiffness, 0.0, math.inf,
                          high_open=True, unit="N/m^χ")
        if self.loading_stiffness is not None:
            require_positive(key + "loading_stiffness", self.loading_stiffness, "N/m^n")
        if self.adhesion_stiffness is not None and self.surface_energy != 0.0:
            # k_adh given replaces the one derived from Δγ: Δγ would have no effect
            raise ConfigurationError(key + "surface_energy", self.surface_energy,
                                     "0 when adhesion_stiffness is given (k_adh is then used "
                                     "as given, not derived from Δγ): give one of them")

    def ignores(self):
        # damping_scale 0 turns the restitution damping off
        return ("restitution",) if self.damping_scale == 0.0 else ()

    def pair_values(self, pair):
        return {
            "stiffness": self.loading_stiffness or 0.0,
            "plasticity_ratio": self.plasticity_ratio,
            "exponent": self.exponent,
            "adhesion_exponent": self.adhesion_exponent,
            "pull_off": self.pull_off_force,
            "surface_energy": self.surface_energy,
            "adhesion_stiffness": (-1.0 if self.adhesion_stiffness is None
                                   else self.adhesion_stiffness),
            "damping_scale": self.damping_scale,
        }
