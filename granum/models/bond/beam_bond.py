"""Timoshenko beam bond: a circular elastic beam of radius R̄ = λ̄ min(R_A, R_B) between the two
sphere centres, its length L the centre distance when the bond is made.

The beam-bond family of Brown, Chen & Ooi (2014), "A bond model for DEM simulation of
cementitious materials and deformable structures", Granular Matter 16:299–311
(doi:10.1007/s10035-014-0494-4), which takes its stiffnesses from Timoshenko beam theory; the
difference between such beam bonds and the parallel (spring) bond is set out in "A comparative
assessment and unification of bond models in DEM simulations", Granular Matter 24 (2022),
doi:10.1007/s10035-021-01187-2. With G = E / (2 (1 + ν)), A = πR̄², I = πR̄⁴/4, J = πR̄⁴/2:

    axial      K_n = E A / L                      (N/m)
    shear      K_s = 12 E I / (L³ (1 + Φ))        (N/m),  Φ = 12 E I / (κ G A L²)
    twist      K_t = G J / L                      (N m/rad)
    bending    K_b = E I / L                      (N m/rad)

K_s is the force of a clamped–clamped (guided) beam whose ends are offset by δ without rotating,
per δ; Φ is the shear-deformation parameter (Przemieniecki 1968, Theory of Matrix Structural
Analysis, section 5.4), Φ → 0 for a slender beam (L ≫ R̄), where K_s reaches the Euler–Bernoulli
12 E I / L³. κ is the shear coefficient of a solid circular section, κ = 6 (1 + ν) / (7 + 6 ν)
(Cowper 1966, J. Appl. Mech. 33:335, Table 1). K_b is the beam's stiffness in pure bending (a
uniform moment M = E I θ / L for a relative end rotation θ).

Simplification: the four modes are kept uncoupled and updated incrementally exactly as the
parallel bond is (same state, same rotation of F_s and M_b with the contact plane, same sign
conventions and peak stresses: granum/models/bond/parallel_bond.py). The full Timoshenko
element also couples shear and end rotation (end moments 6 E I δ / (L² (1 + Φ)), and the
(4 + Φ) / (2 − Φ) split of a one-sided end rotation); those terms need each end's rotation
relative to the chord, i.e. more per-bond state, and are left out. The guided shear and the
pure bending load cases are exact; a cantilever of one bond is not.

Peak stresses as PC 2004 Eq. 14 (Brown et al. 2014 use the same beam-theory rim stresses):
σ_max = -F_n/A + |M_b| R̄/I,  τ_max = |F_s|/A + |M_t| R̄/J.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from numba import njit

from ...errors import require_positive, require_range
from .increment import bond_increment
from .strength import BondStrengthParameters


# not cached: it inlines increment.py, whose edits Numba's cache of this file would miss
@njit
def beam_bond_update(nx, ny, nz, vx, vy, vz, wx, wy, wz, normal_spin, dt,
                     axial_stiffness, shear_stiffness, twisting_stiffness, bending_stiffness,
                     bond_radius, normal_force, shear_force_x, shear_force_y, shear_force_z,
                     twisting_moment, bending_moment_x, bending_moment_y, bending_moment_z,
                     old_nx, old_ny, old_nz):
    """One step of the beam bond; arguments and results as
    :func:`granum.models.bond.parallel_bond.parallel_bond_update`, with the four stiffnesses
    K_n, K_s (N/m), K_t, K_b (N m/rad) of :meth:`BeamBond.stiffnesses` in place of k̄_n, k̄_s."""
    return bond_increment(nx, ny, nz, vx, vy, vz, wx, wy, wz, normal_spin, dt, axial_stiffness,
                          shear_stiffness, twisting_stiffness, bending_stiffness, bond_radius,
                          normal_force, shear_force_x, shear_force_y, shear_force_z,
                          twisting_moment, bending_moment_x, bending_moment_y, bending_moment_z,
                          old_nx, old_ny, old_nz)


def shear_coefficient(poisson_ratio: float) -> float:
    """κ of a solid circular section, Cowper (1966): 6 (1 + ν) / (7 + 6 ν)."""
    return 6.0 * (1.0 + poisson_ratio) / (7.0 + 6.0 * poisson_ratio)


@dataclass(frozen=True)
class BeamBond(BondStrengthParameters):
    """Parameters of the Timoshenko beam bond (module docstring).

    - ``youngs_modulus``: E of the bond material (Pa), > 0;
    - ``poisson_ratio``: ν in [0, 0.5): G = E / (2 (1 + ν)); ν = 0.5 (incompressible) is refused,
      as for the contact materials;
    - ``radius_multiplier``: λ̄ in (0, 1], R̄ = λ̄ min(R_A, R_B) (as ParallelBond: a beam wider
      than the smaller sphere would overlap the neighbouring bonds of a dense packing);
    - ``tensile_strength``, ``shear_strength`` (Pa), > 0, with ``strength_distribution`` and
      ``strength_spread`` as in :class:`granum.models.bond.parallel_bond.ParallelBond`.
    """

    youngs_modulus: float
    poisson_ratio: float
    tensile_strength: float
    shear_strength: float
    radius_multiplier: float = 1.0
    strength_distribution: str = "constant"
    strength_spread: float = 0.0

    name: ClassVar[str] = "beam"
    where: ClassVar[str] = "bond"
    update = staticmethod(beam_bond_update)

    def __post_init__(self):
        where = self.where
        object.__setattr__(self, "youngs_modulus",
                           require_positive(f"{where}.youngs_modulus", self.youngs_modulus, "Pa"))
        object.__setattr__(self, "poisson_ratio",
                           require_range(f"{where}.poisson_ratio", self.poisson_ratio, 0.0, 0.5,
                                         high_open=True))
        self._check_shared()

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + ν)) (Pa)."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))

    def shear_deformation(self, bond_radius: float, length: float) -> float:
        """Φ = 12 E I / (κ G A L²) (dimensionless; → 0 as L/R̄ grows)."""
        bond_radius = require_positive("bond.radius", bond_radius, "m")
        length = require_positive("bond.length", length, "m")
        area = math.pi * bond_radius**2
        inertia = 0.25 * math.pi * bond_radius**4
        kappa = shear_coefficient(self.poisson_ratio)
        return (12.0 * self.youngs_modulus * inertia
                / (kappa * self.shear_modulus * area * length**2))

    def stiffnesses(self, bond_radius: float, length: float) -> tuple[float, float, float, float]:
        """(K_n, K_s, K_t, K_b) of a bond of radius R̄ and length L (module docstring), the
        arguments :func:`beam_bond_update` takes; computed once when the bond is made."""
        phi = self.shear_deformation(bond_radius, length)
        area = math.pi * bond_radius**2
        inertia = 0.25 * math.pi * bond_radius**4
        polar = 2.0 * inertia
        youngs = self.youngs_modulus
        return (youngs * area / length,
                12.0 * youngs * inertia / (length**3 * (1.0 + phi)),
                self.shear_modulus * polar / length,
                youngs * inertia / length)
