"""Linear spring–dashpot normal force (Cundall & Strack 1979; the review's Eq. 4).

    F_n = k_n δ + c_n δ̇

The stiffness is given directly (``stiffness``, N/m) or from a contact duration (``contact_time``,
s) as k_n = m* (π² + ln² e) / t_c², so that every pair, whatever its mass, touches for t_c.
Unless ``damping`` (N·s/m) is given, c_n = 2 β √(k_n m*) with β = -ln e / √(ln² e + π²): the
damping ratio for which a free linear oscillator returns with exactly the restitution e of the
interaction (e.g. Schäfer, Dippel & Wolf 1996, J. Phys. I France 6:5, Eq. 17).

The map is exact when the contact ends at δ = 0, i.e. when the force may turn attractive near
the end of the contact (``allow_attraction=True``, the default — as in LIGGGHTS without
``limitForce`` and EDEM, so restitutions calibrated there carry over). With
``allow_attraction=False`` the total force is clipped at zero (a dashpot cannot pull two
separating grains together); the contact then ends earlier and the restitution comes out higher
(measured in tests/validation/test_restitution.py: e = 0.1 → 0.25, 0.5 → 0.55, 0.9 → 0.90).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ...errors import ConfigurationError, require_positive
from .base import LawPart, register


@njit(cache=True, inline="always")
def linear_normal_force(overlap, overlap_rate, radius_eff, mass_eff, damping_ratio, stiffness,
                        contact_time, damping, attraction):
    if stiffness > 0.0:
        k = stiffness
    else:
        # π² + ln²e = π² / (1 - β²), from the definition of β
        k = mass_eff * math.pi * math.pi / ((1.0 - damping_ratio * damping_ratio)
                                            * contact_time * contact_time)
    if damping >= 0.0:
        c = damping
    else:
        c = 2.0 * damping_ratio * math.sqrt(k * mass_eff)
    force = k * overlap + c * overlap_rate
    if force < 0.0 and attraction == 0.0:
        force = 0.0
    return force, k, c


@register
@dataclass(frozen=True)
class Linear(LawPart):
    """Linear spring–dashpot. Give ``stiffness`` (N/m) or ``contact_time`` (s), not both."""

    stiffness: float | None = None
    contact_time: float | None = None
    damping: float | None = None
    allow_attraction: bool = True

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "stiffness": "N/m, > 0; k_n; or contact_time",
        "contact_time": "s, > 0; the contact duration that sets k_n; or stiffness",
        "damping": "N·s/m, ≥ 0; c_n; null: from the restitution",
    }
    kind = "normal"
    name = "linear"
    properties = ("damping_ratio", "stiffness", "contact_time", "damping", "attraction")
    force = staticmethod(linear_normal_force)

    def __post_init__(self):
        if (self.stiffness is None) == (self.contact_time is None):
            raise ConfigurationError("contact.normal.stiffness", self.stiffness,
                                     "exactly one of stiffness (N/m) or contact_time (s)")
        if self.stiffness is not None:
            require_positive("contact.normal.stiffness", self.stiffness, "N/m")
        if self.contact_time is not None:
            require_positive("contact.normal.contact_time", self.contact_time, "s")
        if self.damping is not None and not float(self.damping) >= 0.0:
            raise ConfigurationError("contact.normal.damping", self.damping, "a number ≥ 0 N·s/m")

    def ignores(self):
        # with its own stiffness and damping the restitution enters neither k nor c
        return ("restitution",) if self.stiffness is not None and self.damping is not None \
            else ()

    def pair_values(self, pair):
        return {
            "stiffness": self.stiffness if self.stiffness is not None else 0.0,
            "contact_time": self.contact_time if self.contact_time is not None else 0.0,
            "damping": self.damping if self.damping is not None else -1.0,
            "attraction": 1.0 if self.allow_attraction else 0.0,
        }
