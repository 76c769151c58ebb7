"""JKR adhesive elastic contact (Johnson, Kendall & Roberts 1971, Proc. R. Soc. Lond. A 324:301;
in the form of Johnson 1985, *Contact Mechanics*, §5.5):

    δ = a²/R* - √(2π Γ a / E*)
    F = 4 E* a³ / (3 R*) - √(8π Γ E* a³)

a is the contact radius, Γ the work of adhesion (J/m²; Γ = 2γ for two like surfaces of surface
energy γ: EDEM's and LIGGGHTS' "surface energy" γ gives Γ = 2γ). The force is solved for the
stable branch of a(δ) by Newton's method on x = √a (x⁴/R* - c x = δ is convex in x; starting to
the right of the root Newton converges monotonically).

- Pull-off (largest tensile force, reached under force control): F_c = -(3/2) π Γ R*.
- Approach: no force until the surfaces touch (δ = 0), where the contact snaps in to
  F = -(8/9) F_c. The contact is the law's history (``attached``).
- Separation under displacement control: the contact holds beyond touching (δ < 0) down to
  δ_c = -(3/4) (π² Γ² R* / E*²)^{1/3}, where F = -(5/9) F_c, and then breaks (force to zero).
  The law acts apart: its reach is |δ_c| for the largest particle.

Damping: as Hertz in EDEM/LIGGGHTS, 2 √(5/6) β √(S m*) δ̇ with the contact stiffness
S = 2 E* a and β from the interaction's restitution (``damping_scale`` multiplies it; 0 turns it
off). The returned normal stiffness is S.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ...errors import require_positive, require_range
from .base import LawPart, register
from .hertz import DAMPING_FACTOR


@njit(cache=True)
def jkr_contact_radius(overlap, radius, youngs, work):
    """Contact radius a ≥ a_c on the stable JKR branch for ``overlap`` ≥ δ_c (radius R*)."""
    if work == 0.0:
        return math.sqrt(radius * max(overlap, 0.0))
    c = math.sqrt(2.0 * math.pi * work / youngs)
    # x0 = (R δ)^{1/4} + (c R)^{1/3} has f(x0) ≥ 0 (binomial bound), i.e. lies right of the root
    x = (radius * max(overlap, 0.0)) ** 0.25 + (c * radius) ** (1.0 / 3.0)
    for _ in range(100):
        x2 = x * x
        f = x2 * x2 / radius - c * x - overlap
        slope = 4.0 * x2 * x / radius - c
        if slope <= 0.0:
            break
        step = f / slope
        x -= step
        if step <= 1e-15 * x:
            break
    return x * x


@njit(cache=True)
def jkr_force_of_radius(a, radius, youngs, work):
    """F(a) = 4 E* a³ / (3 R) - √(8π Γ E* a³)."""
    a3 = a * a * a
    return 4.0 * youngs * a3 / (3.0 * radius) - math.sqrt(8.0 * math.pi * work * youngs * a3)


@njit(cache=True)
def jkr_overlap_of_radius(a, radius, youngs, work):
    """δ(a) = a²/R - √(2π Γ a / E*)."""
    return a * a / radius - math.sqrt(2.0 * math.pi * work * a / youngs)


@njit(cache=True)
def jkr_rupture_overlap(radius, youngs, work):
    """δ_c = -(3/4) (π² Γ² R / E*²)^{1/3}: where a displacement-controlled contact breaks."""
    return -0.75 * (math.pi * math.pi * work * work * radius / (youngs * youngs)) ** (1.0 / 3.0)


def rupture_distance(radius: float, youngs: float, work: float) -> float:
    """|δ_c| (m) for effective radius ``radius`` (host side, for reaches)."""
    return 0.75 * (math.pi ** 2 * work ** 2 * radius / youngs ** 2) ** (1.0 / 3.0)


@njit(cache=True)
def jkr_normal_force(overlap, overlap_rate, radius_eff, mass_eff, youngs_eff, damping_ratio,
                     work, damping_scale, attached):
    if attached == 0.0 and overlap < 0.0:
        return 0.0, 0.0, 0.0, 0.0
    if overlap < jkr_rupture_overlap(radius_eff, youngs_eff, work):
        return 0.0, 0.0, 0.0, 0.0
    a = jkr_contact_radius(overlap, radius_eff, youngs_eff, work)
    force = jkr_force_of_radius(a, radius_eff, youngs_eff, work)
    stiffness = 2.0 * youngs_eff * a
    damping = DAMPING_FACTOR * damping_scale * damping_ratio * math.sqrt(stiffness * mass_eff)
    return force + damping * overlap_rate, stiffness, damping, 1.0


@register
@dataclass(frozen=True)
class JKR(LawPart):
    """JKR adhesive elastic contact. ``work_of_adhesion``: Γ in J/m² (> 0), pull-off
    (3/2) π Γ R*; ``damping_scale`` ≥ 0 multiplies the restitution damping."""

    work_of_adhesion: float = 0.05
    damping_scale: float = 1.0

    # unit, range and meaning of each parameter (the case-file reference)
    parameter_units = {
        "work_of_adhesion": "J/m², > 0; Γ, pull-off (3/2) π Γ R*",
        "damping_scale": "dimensionless, ≥ 0; multiplies the restitution damping; 0: none",
    }
    kind = "normal"
    name = "jkr"
    properties = ("youngs_eff", "damping_ratio", "work", "damping_scale")
    history = ("attached",)
    acts_apart = True
    force = staticmethod(jkr_normal_force)

    def __post_init__(self):
        require_positive("contact.normal.work_of_adhesion", self.work_of_adhesion, "J/m²")
        require_range("contact.normal.damping_scale", self.damping_scale, 0.0, math.inf,
                      high_open=True)

    def ignores(self):
        # damping_scale 0 turns the restitution damping off
        return ("restitution",) if self.damping_scale == 0.0 else ()

    def pair_values(self, pair):
        return {"work": self.work_of_adhesion, "damping_scale": self.damping_scale}

    def reach(self, pair, largest_radius):
        # δ_c grows with R*; the largest R* is a sphere of the largest radius on a wall
        return 1.01 * rupture_distance(largest_radius, pair.youngs_eff, self.work_of_adhesion)
