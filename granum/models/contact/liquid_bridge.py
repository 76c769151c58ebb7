"""Pendular liquid bridge: capillary plus viscous force.

Capillary force, the closed form of Willett, Adams, Johnson & Seville (2000, Langmuir 16:9396)
for a bridge of volume V at surface separation S (small contact angles):

    F_cap = -2π R γ cos θ / (1 + 1.05 S̄ + 2.5 S̄²),   S̄ = S √(R / V),   R = 2 R*

(R = 2R₁R₂/(R₁+R₂), Willett's radius for unequal spheres; for a sphere on a wall R = 2r).
At contact (S ≤ 0) the force is the Laplace–Young limit -2π R γ cos θ = -4π R* γ cos θ.

Rupture distance (Lian, Thornton & Adams 1993, J. Colloid Interface Sci. 161:138):

    S_c = (1 + θ/2) V^{1/3}   (θ in radians)

Viscous force of the bridge (Reynolds lubrication, as used by Pitois, Moucheront & Chateau 2000,
J. Colloid Interface Sci. 231:26):

    F_vis = -6π η R*² Ṡ / S,   S ≥ s_min

(Ṡ = -δ̇; it resists both approach and separation). s_min (``min_separation``, m; None: 0.001
R*) keeps the force finite at contact; η = 0 turns it off. A stiff dashpot needs a small step:
keep 6π η R*² / s_min · Δt below ~m*.

The bridge forms when the particles touch and holds until S > S_c (the history records it): an
approaching pair feels no capillary force before contact, a separating one is pulled until rupture,
where the force drops to zero. Acts apart; its reach is S_c.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ...errors import ConfigurationError, require_positive, require_range
from .base import LawPart, register

# Willett et al. 2000: F* = 1 / (1 + 1.05 S̄ + 2.5 S̄²)
WILLETT_LINEAR = 1.05
WILLETT_QUADRATIC = 2.5
DEFAULT_MIN_SEPARATION_RATIO = 1e-3


@njit(cache=True)
def liquid_bridge_force(overlap, overlap_rate, radius_eff, mass_eff, dt, surface_tension,
                        cos_angle, volume, viscosity, min_separation, rupture, bridge):
    if overlap >= 0.0:
        bridge = 1.0
    elif bridge == 0.0 or -overlap > rupture:
        return 0.0, 0.0
    separation = max(-overlap, 0.0)
    radius = 2.0 * radius_eff
    scaled = separation * math.sqrt(radius / volume)
    capillary = -(2.0 * math.pi * radius * surface_tension * cos_angle
                  / (1.0 + WILLETT_LINEAR * scaled + WILLETT_QUADRATIC * scaled * scaled))
    gap = min_separation if min_separation > 0.0 else DEFAULT_MIN_SEPARATION_RATIO * radius_eff
    gap = max(separation, gap)
    viscous = 6.0 * math.pi * viscosity * radius_eff * radius_eff * overlap_rate / gap
    return capillary + viscous, bridge


def rupture_distance(volume: float, contact_angle_deg: float) -> float:
    """S_c = (1 + θ/2) V^{1/3} (m), Lian et al. 1993."""
    return (1.0 + 0.5 * math.radians(contact_angle_deg)) * volume ** (1.0 / 3.0)


@register
@dataclass(frozen=True)
class LiquidBridge(LawPart):
    """Liquid bridge (Willett et al. 2000 capillary force, Lian et al. 1993 rupture, viscous
    lubrication force).

    ``surface_tension`` γ (N/m, > 0; water 0.072), ``bridge_volume`` V (m³, > 0),
    ``contact_angle`` θ in degrees in [0, 90), ``viscosity`` η (Pa·s, ≥ 0; water 1e-3),
    ``min_separation`` s_min (m, > 0) or None for 0.001 R*.
    """

    surface_tension: float = 0.072
    bridge_volume: float = 1e-12
    contact_angle: float = 0.0
    viscosity: float = 0.0
    min_separation: float | None = None

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "surface_tension": "N/m, > 0; γ of the liquid, water 0.072",
        "bridge_volume": "m³, > 0; liquid volume V of one bridge",
        "contact_angle": "degrees, in [0, 90); θ of the liquid on the solid",
        "viscosity": "Pa·s, ≥ 0; η of the liquid, water 1e-3; 0: no lubrication force",
        "min_separation": "m, > 0; s_min bounding the gap of the viscous force, with viscosity "
                          "> 0 only; null: 0.001 R*",
    }
    kind = "cohesion"
    name = "liquid_bridge"
    properties = ("surface_tension", "cos_angle", "volume", "viscosity", "min_separation",
                  "rupture")
    history = ("bridge",)
    acts_apart = True
    force = staticmethod(liquid_bridge_force)

    def __post_init__(self):
        key = "contact.cohesion."
        require_positive(key + "surface_tension", self.surface_tension, "N/m")
        require_positive(key + "bridge_volume", self.bridge_volume, "m³")
        require_range(key + "contact_angle", self.contact_angle, 0.0, 90.0, high_open=True,
                      unit="degrees")
        require_range(key + "viscosity", self.viscosity, 0.0, math.inf, high_open=True,
                      unit="Pa·s")
        if self.min_separation is not None:
            require_positive(key + "min_separation", self.min_separation, "m")
            if self.viscosity == 0.0:
                # s_min only bounds the viscous force's gap: without viscosity it does nothing
                raise ConfigurationError(key + "min_separation", self.min_separation,
                                         "null while viscosity is 0 (s_min bounds the gap of "
                                         "the viscous force only): give viscosity > 0 or "
                                         "leave min_separation out")

    @property
    def rupture_distance(self) -> float:
        return rupture_distance(self.bridge_volume, self.contact_angle)

    def pair_values(self, pair):
        return {
            "surface_tension": self.surface_tension,
            "cos_angle": math.cos(math.radians(self.contact_angle)),
            "volume": self.bridge_volume,
            "viscosity": self.viscosity,
            "min_separation": self.min_separation or 0.0,
            "rupture": self.rupture_distance,
        }

    def reach(self, pair, largest_radius):
        return self.rupture_distance
