"""Kuwabara–Kono visco-elastic normal force (Kuwabara & Kono 1987, Jpn. J. Appl. Phys. 26:1230;
the review's Eqs. 19–20):

    F_n = k_n δ^{3/2} + c_n δ^α δ̇,   k_n = 4/3 E* √R*,   α = 1/2 by default

Kuwabara & Kono (and Brilliantov et al. 1996, Phys. Rev. E 53:5382) derive α = 1/2 with
c_n = 3/2 A k_n, A a dissipative constant (s) of the material. Give ``dissipative_constant``
(A, s) or ``damping`` (c_n, N·s/m^{1+α}) directly. The restitution then falls with impact speed
(it is not set from the interaction's restitution); the tests compare it with an accurate
integration of the same law. ``allow_attraction`` (default True) lets the dashpot pull at the end
of the contact; False clips the total force at zero.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ...errors import ConfigurationError, require_positive, require_range
from .base import LawPart, register


@njit(cache=True, inline="always")
def kuwabara_kono_normal_force(overlap, overlap_rate, radius_eff, mass_eff, youngs_eff,
                               dissipative_constant, damping, exponent, attraction):
    prefactor = (4.0 / 3.0) * youngs_eff * math.sqrt(radius_eff)
    if damping >= 0.0:
        c = damping
    else:
        c = 1.5 * dissipative_constant * prefactor
    root = math.sqrt(overlap)
    viscous = c * overlap ** exponent
    force = prefactor * overlap * root + viscous * overlap_rate
    if force < 0.0 and attraction == 0.0:
        force = 0.0
    return force, 1.5 * prefactor * root, viscous


@register
@dataclass(frozen=True)
class KuwabaraKono(LawPart):
    """Kuwabara–Kono: give ``dissipative_constant`` (s) or ``damping`` (N·s/m^{1+α})."""

    dissipative_constant: float | None = None
    damping: float | None = None
    exponent: float = 0.5
    allow_attraction: bool = True

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "dissipative_constant": "s, > 0; A; or damping",
        "damping": "N·s/m^{1+α}, > 0; c_n; or dissipative_constant",
        "exponent": "dimensionless, in [0, 1]; α of the dissipative force",
    }
    kind = "normal"
    name = "kuwabara_kono"
    properties = ("youngs_eff", "dissipative_constant", "damping", "exponent", "attraction")
    force = staticmethod(kuwabara_kono_normal_force)

    def __post_init__(self):
        if (self.dissipative_constant is None) == (self.damping is None):
            raise ConfigurationError("contact.normal.dissipative_constant",
                                     self.dissipative_constant,
                                     "exactly one of dissipative_constant (s) or damping")
        if self.dissipative_constant is not None:
            require_positive("contact.normal.dissipative_constant", self.dissipative_constant,
                             "s")
        if self.damping is not None:
            require_positive("contact.normal.damping", self.damping, "N·s/m^(1+α)")
        require_range("contact.normal.exponent", self.exponent, 0.0, 1.0)

    def pair_values(self, pair):
        return {
            "dissipative_constant": self.dissipative_constant or 0.0,
            "damping": self.damping if self.damping is not None else -1.0,
            "exponent": self.exponent,
            "attraction": 1.0 if self.allow_attraction else 0.0,
        }
