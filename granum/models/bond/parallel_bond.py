"""Parallel bond of Potyondy & Cundall (2004), "A bonded-particle model for rock", Int. J. Rock
Mech. Min. Sci. 41:1329–1364 (PC 2004), section 2.2 and Eqs. 10–14.

The bond is a disc of cement of radius R̄ = λ̄ min(R_A, R_B) glued between spheres A and B, a set
of elastic springs spread uniformly over the disc (per unit area: normal k̄_n, shear k̄_s, in Pa/m)
that acts in parallel with the ordinary contact law of the pair. Its section (PC 2004 Eq. 11):

    A = π R̄²,   I = π R̄⁴/4 (about a diameter),   J = π R̄⁴/2 (polar)

Over one step dt, from the relative motion at the bond centre (PC 2004 Eq. 12):

    ΔF_n = k̄_n A Δu_n,   ΔF_s = -k̄_s A Δu_s,   ΔM_t = -k̄_s J Δθ_n,   ΔM_b = -k̄_n I Δθ_s

with v = the velocity of B's material point at the bond centre relative to A's (centre
velocities plus the spin parts ω × (bond centre − particle centre), computed by the caller),
w = ω_B − ω_A, n the unit normal from A to B, and

    Δu_n = -(v · n) dt (> 0 when the spheres approach),   Δu_s = (v - (v · n) n) dt,
    Δθ_n = (w · n) dt,   Δθ_s = (w - (w · n) n) dt.

Peak stresses at the rim of the bond (PC 2004 Eq. 14, beam theory on the disc):

    σ_max = -F_n/A + |M_b| R̄/I,   τ_max = |F_s|/A + |M_t| R̄/J

Sign conventions (PC 2004's, as in PFC):

- F_n > 0 is compression (the bond pushes the spheres apart), F_n < 0 is tension; σ_max > 0 is
  tensile, so a bond stretched by δ holds F_n = -k̄_n A δ and σ_max = k̄_n δ.
- The loads are those the bond exerts on B: force F_n n + F_s, moment M_t n + M_b (acting at the
  bond centre). A gets the opposite force and moment; the engine adds the moments of the forces
  about each sphere centre (lever arm: bond centre − sphere centre).

Rotation of the stored vectors with the contact plane. F_s and M_b live in the plane normal to n,
which turns with the pair. Before the increments are added they are carried to the new plane
(PC 2004 give the update in the contact plane without spelling out how the stored vectors
follow it; the form below is granum's choice: it separates the two ways the plane can move, and
writes each as an exact rotation so the length is kept to round-off):

1. tilt: the rotation about n_old × n_new that takes the previous normal onto the current one
   (Rodrigues' formula in the division-free form R v = c v + k × v + k (k · v)/(1 + c),
   k = n_old × n_new, c = n_old · n_new);
2. spin: the rotation about n_new by the pair's mean spin ½ (ω_A + ω_B) · n dt, which the tilt
   cannot see (a pair turning about its own axis).

The two together follow a rigid rotation of the pair exactly when its axis is normal to n, and
otherwise with an error over a given turn that falls as the square of the step angle (measured:
1.2e-7 over a quarter turn in 1000 steps about an oblique axis); they never change |F_s| or |M_b|
beyond round-off (tests/models/bond/test_parallel_bond.py checks both).

No damping is built in: PC 2004 damp the particles (local damping), not the bond.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from numba import njit

from ...errors import require_positive
from .increment import bond_increment
from .strength import BondStrengthParameters


# not cached: it inlines increment.py, whose edits Numba's cache of this file would miss
@njit
def parallel_bond_update(nx, ny, nz, vx, vy, vz, wx, wy, wz, normal_spin, dt,
                         normal_stiffness, shear_stiffness, bond_radius,
                         normal_force, shear_force_x, shear_force_y, shear_force_z,
                         twisting_moment, bending_moment_x, bending_moment_y, bending_moment_z,
                         old_nx, old_ny, old_nz):
    """One step of the parallel bond (module docstring).

    Inputs: the current unit normal n (A to B); v, the relative velocity at the bond centre (m/s);
    w = ω_B − ω_A (rad/s); ``normal_spin`` = ½ (ω_A + ω_B) · n (rad/s); dt (s); k̄_n, k̄_s (Pa/m);
    R̄ (m); the stored state: F_n (N), F_s (N), M_t (N m), M_b (N m) and the normal of the
    previous step.

    Returns ``(normal_force, shear_force_x, shear_force_y, shear_force_z, twisting_moment,
    bending_moment_x, bending_moment_y, bending_moment_z, nx, ny, nz, sigma_max, tau_max)``:
    the new state (n to be stored as the next step's previous normal) and the peak stresses (Pa).
    """
    # section of the cement disc, PC 2004 Eq. 11: the four stiffnesses k̄_n A, k̄_s A, k̄_s J,
    # k̄_n I of the shared increment
    r2 = bond_radius * bond_radius
    area = math.pi * r2
    inertia = 0.25 * math.pi * r2 * r2
    return bond_increment(nx, ny, nz, vx, vy, vz, wx, wy, wz, normal_spin, dt,
                          normal_stiffness * area, shear_stiffness * area,
                          shear_stiffness * 2.0 * inertia, normal_stiffness * inertia,
                          bond_radius, normal_force, shear_force_x, shear_force_y, shear_force_z,
                          twisting_moment, bending_moment_x, bending_moment_y, bending_moment_z,
                          old_nx, old_ny, old_nz)


def section(bond_radius: float) -> tuple[float, float, float]:
    """(A, I, J) of a circular bond of radius R̄ (PC 2004 Eq. 11): πR̄², πR̄⁴/4, πR̄⁴/2."""
    area = math.pi * bond_radius**2
    inertia = 0.25 * math.pi * bond_radius**4
    return area, inertia, 2.0 * inertia


@dataclass(frozen=True)
class ParallelBond(BondStrengthParameters):
    """Parameters of the parallel bond (module docstring).

    - ``normal_stiffness``, ``shear_stiffness``: k̄_n, k̄_s, stiffness per area (Pa/m), > 0;
    - ``radius_multiplier``: λ̄ in (0, 1]: R̄ = λ̄ min(R_A, R_B). λ̄ = 1 makes the cement as wide
      as the smaller sphere (PC 2004 use λ̄ = 1); a wider disc would stick out of the smaller
      sphere's silhouette and, on a dense packing, overlap its neighbours' bonds, so it is refused;
    - ``tensile_strength``, ``shear_strength``: σ̄_c, τ̄_c, the mean strengths (Pa), > 0;
    - ``strength_distribution``: ``"constant"`` (default), ``"normal"`` or ``"weibull"``, and
      ``strength_spread``: the coefficient of variation (std/mean, > 0) for ``"normal"``, the
      Weibull modulus m (> 0) for ``"weibull"``, unused (0) for ``"constant"``; per-bond
      strengths are drawn by :func:`granum.models.bond.strength.sample_strengths`.
    """

    normal_stiffness: float
    shear_stiffness: float
    tensile_strength: float
    shear_strength: float
    radius_multiplier: float = 1.0
    strength_distribution: str = "constant"
    strength_spread: float = 0.0

    name: ClassVar[str] = "parallel"
    where: ClassVar[str] = "bond"
    update = staticmethod(parallel_bond_update)

    def __post_init__(self):
        where = self.where
        for key in ("normal_stiffness", "shear_stiffness"):
            object.__setattr__(self, key, require_positive(f"{where}.{key}",
                                                           getattr(self, key), "Pa/m"))
        self._check_shared()

    def stiffnesses(self, bond_radius: float, length: float) -> tuple[float, float, float, float]:
        """(K_n, K_s, K_t, K_b) = (k̄_n A, k̄_s A, k̄_s J, k̄_n I) of a bond of radius R̄
        (PC 2004 Eq. 12; the length does not enter: the stiffnesses are per area of the disc),
        what the engine's bond pass updates the bond with (granum.kernels.bonds)."""
        area, inertia, polar = section(require_positive("bond.radius", bond_radius, "m"))
        return (self.normal_stiffness * area, self.shear_stiffness * area,
                self.shear_stiffness * polar, self.normal_stiffness * inertia)
