"""Luding's adhesive elastic–plastic hysteretic spring (Luding 2008, Granular Matter 10:235,
§2; the review's Eq. 21; after Walton & Braun 1986, J. Rheol. 30:949):

    f = k1 δ                 on first loading           (k2 (δ - δ0) ≥ k1 δ)
        k2 (δ - δ0)          un- and reloading          (k1 δ > k2 (δ - δ0) > -k_c δ)
        -k_c δ               adhesive branch            (-k_c δ ≥ k2 (δ - δ0))
    plus a viscous force c δ̇ (the total never below -k_c δ).

δ0 is the plastic (force-free) overlap. On the loading branch δ0 = (1 - k1/k2) δ; on the adhesive
branch it moves down, δ0 = (1 + k_c/k2) δ, so that reloading from there follows a k2 line again.
The unloading stiffness grows with the largest overlap reached, δ_max (Luding 2008):

    k2(δ_max) = k1 + (k̂2 - k1) δ_max / δ*_max   for δ_max < δ*_max,  k̂2 beyond,
    δ*_max = k̂2 / (k̂2 - k1) φ_f 2R*

(φ_f the plasticity depth, a fraction of the particle diameter); beyond δ*_max the contact is
elastic with k̂2 about the plastic overlap reached there. Without φ_f (``plasticity_depth=None``)
k2 = k̂2 at once: Walton & Braun's model, whose restitution is √(k1/k2) without damping and
adhesion.

Parameters: k1 is ``loading_stiffness`` (N/m) or ``loading_modulus`` × R* (Pa × m: k1 grows
with size in polydisperse beds); k̂2 = ``unloading_ratio`` × k1 (None: 1/e² from the
interaction's restitution e, Walton & Braun's choice); k_c = ``adhesion_ratio`` × k1;
c = 2 ``viscous_damping_ratio`` √(k1 m*) (0 by default). History: δ_max and δ0.
The law does not act apart: the adhesive branch closes at δ = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ...errors import ConfigurationError, require_positive, require_range
from .base import LawPart, register


@njit(cache=True)
def luding_normal_force(overlap, overlap_rate, radius_eff, mass_eff, restitution, stiffness,
                        modulus, unloading_ratio, adhesion_ratio, plasticity_depth,
                        viscous_damping, delta_max, delta_0):
    k1 = stiffness if stiffness > 0.0 else modulus * radius_eff
    ratio = unloading_ratio if unloading_ratio > 0.0 else 1.0 / (restitution * restitution)
    k2_hat = ratio * k1
    kc = adhesion_ratio * k1
    if plasticity_depth > 0.0 and k2_hat > k1:
        delta_star = k2_hat / (k2_hat - k1) * plasticity_depth * 2.0 * radius_eff
        if overlap > delta_max:
            delta_max = min(overlap, delta_star)
        k2 = k1 + (k2_hat - k1) * delta_max / delta_star
        loaded = min(overlap, delta_star)
    else:
        if overlap > delta_max:
            delta_max = overlap
        k2 = k2_hat
        loaded = overlap
    # loading branch: the plastic overlap follows (1 - k1/k2) δ
    delta_0 = max(delta_0, (1.0 - k1 / k2) * loaded)
    force = k2 * (overlap - delta_0)
    floor = -kc * overlap
    if force < floor:
        delta_0 = (1.0 + kc / k2) * overlap
        force = floor
    damping = 2.0 * viscous_damping * math.sqrt(k1 * mass_eff)
    force = max(force + damping * overlap_rate, floor)
    return force, k2, damping, delta_max, delta_0


@register
@dataclass(frozen=True)
class Luding(LawPart):
    """Luding (2008) adhesive elastic–plastic hysteretic spring; see the module docstring.

    Give ``loading_stiffness`` (k1, N/m) or ``loading_modulus`` (k1/R*, Pa).
    ``unloading_ratio`` k̂2/k1 > 1 (None: 1/e² from the restitution); ``adhesion_ratio`` k_c/k1
    ≥ 0; ``plasticity_depth`` φ_f in (0, 1] (None: constant k2 = k̂2);
    ``viscous_damping_ratio`` in [0, 1).
    """

    loading_stiffness: float | None = None
    loading_modulus: float | None = None
    unloading_ratio: float | None = 5.0
    adhesion_ratio: float = 0.0
    plasticity_depth: float | None = None
    viscous_damping_ratio: float = 0.0

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "loading_stiffness": "N/m, > 0; k1; or loading_modulus",
        "loading_modulus": "Pa, > 0; k1 / R*; or loading_stiffness",
        "unloading_ratio": "dimensionless, > 1; k̂2 / k1; null: 1/e² from the restitution",
        "adhesion_ratio": "dimensionless, ≥ 0; k_c / k1",
        "plasticity_depth": "dimensionless, in (0, 1]; φ_f; null: constant k2 = k̂2",
        "viscous_damping_ratio": "dimensionless, in [0, 1); fraction of the critical damping",
    }
    kind = "normal"
    name = "luding"
    properties = ("restitution", "stiffness", "modulus", "unloading_ratio", "adhesion_ratio",
                  "plasticity_depth", "viscous_damping")
    history = ("delta_max", "delta_0")
    force = staticmethod(luding_normal_force)

    def __post_init__(self):
        if (self.loading_stiffness is None) == (self.loading_modulus is None):
            raise ConfigurationError("contact.normal.loading_stiffness", self.loading_stiffness,
                                     "exactly one of loading_stiffness (N/m) or "
                                     "loading_modulus (Pa)")
        if self.loading_stiffness is not None:
            require_positive("contact.normal.loading_stiffness", self.loading_stiffness, "N/m")
        if self.loading_modulus is not None:
            require_positive("contact.normal.loading_modulus", self.loading_modulus, "Pa")
        if self.unloading_ratio is not None:
            require_range("contact.normal.unloading_ratio", self.unloading_ratio, 1.0, math.inf,
                          high_open=True)
        require_range("contact.normal.adhesion_ratio", self.adhesion_ratio, 0.0, math.inf,
                      high_open=True)
        if self.plasticity_depth is not None:
            require_range("contact.normal.plasticity_depth", self.plasticity_depth, 0.0, 1.0,
                          low_open=True)
            if self.unloading_ratio is not None and self.unloading_ratio == 1.0:
                raise ConfigurationError("contact.normal.unloading_ratio", 1.0,
                                         "a number > 1 when plasticity_depth is given")
        require_range("contact.normal.viscous_damping_ratio", self.viscous_damping_ratio, 0.0,
                      1.0, high_open=True)

    def ignores(self):
        # the restitution gives k̂2 only when unloading_ratio is null (1/e²)
        return ("restitution",) if self.unloading_ratio is not None else ()

    def pair_values(self, pair):
        return {
            "stiffness": self.loading_stiffness or 0.0,
            "modulus": self.loading_modulus or 0.0,
            "unloading_ratio": self.unloading_ratio or 0.0,
            "adhesion_ratio": self.adhesion_ratio,
            "plasticity_depth": self.plasticity_depth or 0.0,
            "viscous_damping": self.viscous_damping_ratio,
        }
