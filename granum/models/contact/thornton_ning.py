"""Thornton–Ning adhesive elastic–plastic sphere contact (Thornton & Ning 1998, Powder Technol.
99:154; without adhesion it is the elastic–perfectly-plastic model of Thornton 1997, J. Appl.
Mech. 64:383).

Loading (δ at its largest so far, δ_max):

- elastic: JKR (see :mod:`.jkr`) with R*, until the Hertzian part of the JKR pressure reaches the
  limiting contact pressure p_y at the centre, i.e. at the contact radius a_y = π R* p_y / (2 E*),
  overlap δ_y = δ_JKR(a_y) and force F_y = F_JKR(a_y);
- plastic: F = F_y + π p_y R* (δ - δ_y), the contact radius growing as a² = a_y² + R* (δ - δ_y)
  (Thornton 1997: the contact radius follows a² = R* δ once plastic).

Unloading and reloading below δ_max are elastic: a JKR curve with an enlarged radius of
curvature R_p and an offset δ_p chosen so that it passes through the state at δ_max:

    F_max = 4 E* a_p³ / (3 R_p) - √(8π Γ E* a_p³)   →   R_p
    δ_max - δ_p = a_p²/R_p - √(2π Γ a_p / E*)        →   δ_p

so the pull-off force grows to (3/2) π Γ R_p. The contact breaks at δ - δ_p = δ_c(R_p) (force
-(5/9) of that pull-off) and reforms when δ comes back to δ_p; a contact that has not yielded
unloads along its loading JKR curve. Whether the spheres stick (impact speed below the sticking
velocity) or rebound follows from this cycle; there is no viscous damping. With Γ = 0 the
restitution coefficient is exactly Thornton's (1997) analytic expression (the tests check it).

History: δ_max and whether the contact is attached; every other quantity follows from them.
The law acts apart (the contact holds beyond touching); its reach is |δ_c| for eight times the
largest radius (R_p reaches ~6 R* at 100 times the yield velocity); a contact still attached past
it breaks there. The returned normal stiffness is 2 E* a.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ...errors import require_positive, require_range
from .base import LawPart, register
from .jkr import (
    jkr_contact_radius,
    jkr_force_of_radius,
    jkr_overlap_of_radius,
    jkr_rupture_overlap,
    rupture_distance,
)

# a plastically flattened contact unloads with R_p up to several R*: reach covers R_p = 8 R*
REACH_RADIUS_FACTOR = 8.0


@njit(cache=True)
def thornton_ning_unloading(delta_max, radius, youngs, work, yield_pressure):
    """(R_p, δ_p) of the elastic unloading curve after loading to ``delta_max``."""
    a_y = math.pi * radius * yield_pressure / (2.0 * youngs)
    d_y = jkr_overlap_of_radius(a_y, radius, youngs, work)
    if delta_max <= d_y:
        return radius, 0.0
    f_y = jkr_force_of_radius(a_y, radius, youngs, work)
    a_p = math.sqrt(a_y * a_y + radius * (delta_max - d_y))
    f_max = f_y + math.pi * yield_pressure * radius * (delta_max - d_y)
    a3 = a_p * a_p * a_p
    radius_p = 4.0 * youngs * a3 / (3.0 * (f_max + math.sqrt(8.0 * math.pi * work * youngs * a3)))
    delta_p = delta_max - jkr_overlap_of_radius(a_p, radius_p, youngs, work)
    return radius_p, delta_p


@njit(cache=True)
def thornton_ning_normal_force(overlap, overlap_rate, radius_eff, mass_eff, youngs_eff, work,
                               yield_pressure, delta_max, attached):
    if attached == 0.0:
        radius_p, delta_p = thornton_ning_unloading(delta_max, radius_eff, youngs_eff, work,
                                                    yield_pressure)
        if overlap < delta_p:
            return 0.0, 0.0, 0.0, delta_max, 0.0
        attached = 1.0
    if overlap >= delta_max:
        delta_max = overlap
        a_y = math.pi * radius_eff * yield_pressure / (2.0 * youngs_eff)
        d_y = jkr_overlap_of_radius(a_y, radius_eff, youngs_eff, work)
        if overlap <= d_y:
            a = jkr_contact_radius(overlap, radius_eff, youngs_eff, work)
            force = jkr_force_of_radius(a, radius_eff, youngs_eff, work)
        else:
            a = math.sqrt(a_y * a_y + radius_eff * (overlap - d_y))
            force = (jkr_force_of_radius(a_y, radius_eff, youngs_eff, work)
                     + math.pi * yield_pressure * radius_eff * (overlap - d_y))
        return force, 2.0 * youngs_eff * a, 0.0, delta_max, attached
    radius_p, delta_p = thornton_ning_unloading(delta_max, radius_eff, youngs_eff, work,
                                                yield_pressure)
    elastic = overlap - delta_p
    if elastic < jkr_rupture_overlap(radius_p, youngs_eff, work) or (work == 0.0
                                                                      and elastic <= 0.0):
        return 0.0, 0.0, 0.0, delta_max, 0.0
    a = jkr_contact_radius(elastic, radius_p, youngs_eff, work)
    return jkr_force_of_radius(a, radius_p, youngs_eff, work), 2.0 * youngs_eff * a, 0.0, \
        delta_max, attached


@register
@dataclass(frozen=True)
class ThorntonNing(LawPart):
    """Thornton–Ning adhesive elastic–plastic contact.

    ``yield_pressure``: the limiting contact pressure p_y (Pa, > 0);
    ``work_of_adhesion``: Γ (J/m², ≥ 0; 0 gives Thornton's 1997 non-adhesive model).
    """

    yield_pressure: float = 1e7
    work_of_adhesion: float = 0.0

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "yield_pressure": "Pa, > 0; limiting contact pressure p_y",
        "work_of_adhesion": "J/m², ≥ 0; Γ; 0: Thornton's non-adhesive model",
    }
    kind = "normal"
    name = "thornton_ning"
    properties = ("youngs_eff", "work", "yield_pressure")
    history = ("delta_max", "attached")
    acts_apart = True
    force = staticmethod(thornton_ning_normal_force)

    def __post_init__(self):
        require_positive("contact.normal.yield_pressure", self.yield_pressure, "Pa")
        require_range("contact.normal.work_of_adhesion", self.work_of_adhesion, 0.0, math.inf,
                      high_open=True, unit="J/m²")

    def pair_values(self, pair):
        return {"work": self.work_of_adhesion, "yield_pressure": self.yield_pressure}

    def reach(self, pair, largest_radius):
        if self.work_of_adhesion == 0.0:
            return 0.0
        return 1.01 * rupture_distance(REACH_RADIUS_FACTOR * largest_radius, pair.youngs_eff,
                                       self.work_of_adhesion)

    def yield_velocity(self, radius_eff: float, mass_eff: float, youngs_eff: float) -> float:
        """Impact speed V_y (m/s) at which a non-adhesive contact starts to yield:
        ½ m* V_y² = (2/5) F_y δ_y (Thornton 1997)."""
        a_y = math.pi * radius_eff * self.yield_pressure / (2.0 * youngs_eff)
        d_y = a_y * a_y / radius_eff
        f_y = 4.0 * youngs_eff * a_y ** 3 / (3.0 * radius_eff)
        return math.sqrt(0.8 * f_y * d_y / mass_eff)
