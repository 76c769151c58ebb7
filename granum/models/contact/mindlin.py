"""Mindlin no-slip tangential force with restitution damping and Coulomb cap (Mindlin 1949;
Di Renzo & Di Maio 2004, Chem. Eng. Sci. 59:525; stiffness and dashpot as in EDEM's
"Hertz-Mindlin (no slip)" manual page and LIGGGHTS' ``tangential history``):

    S_t = 8 G* √(R* δ),   c_t = 2 √(5/6) β √(S_t m*),   ξ ← ξ + v_t Δt

ξ is the accumulated tangential displacement, kept in the current tangent plane and dropped when
the contact opens. The current stiffness multiplies the whole stored displacement, as in
LIGGGHTS (not energy-consistent on unloading; Thornton et al. 2011 discuss incremental schemes).

Two conventions for the rest (``convention``), which differ in three places (and a minor
fourth). On damped oblique impacts of a soft sphere on a plane and on another sphere (R = 5 mm,
E = 10 MPa, e = 0.5 and 0.9, μ = 0.3, v_n = 1 m/s, v_t = 0.2–4 m/s:
tests/validation/test_liggghts_convention.py) their rebound spins differ by 1.8–13.4 % and
their rebound tangential velocities by 0.6–4.4 %.

``"granum"`` (default), granum's own choice:

    F_t = -S_t ξ - c_t v_t,   capped: |F_t| ≤ μ max(F_n, 0)

- the cap bounds the whole tangential force, spring plus dashpot, so |F_t| ≤ μ F_n holds at every
  step (on sliding the spring is reset to hold the capped force, -F_t/S_t); in the sliding regime
  the tangential impulse is then exactly μ × the normal impulse, the identity the rigid-body
  theory of Chung & Ooi (2011) uses (tests/validation/test_chung_ooi.py);
- a contact under net tension (the normal dashpot pulls near the end of an impact) has no
  friction: the cap uses max(F_n, 0);
- the lever arm from each centre to the contact point, for the torque and for the spin part of
  v_t, is the radius r (Cundall & Strack 1979).

``"liggghts"``, LIGGGHTS-PUBLIC 3.8 ``model hertz tangential history`` (read in its source for
this note: src/tangential_model_history.h, ``TangentialModel<TANGENTIAL_HISTORY>::
surfacesIntersect``; src/surface_model_default.h, ``SurfaceModel<SURFACE_DEFAULT>::
surfacesIntersect``; src/normal_model_hertz.h, ``NormalModel<HERTZ>::surfacesIntersect``):

- the cap bounds the spring force alone, |S_t ξ| ≤ μ |F_n|; while sliding the dashpot is dropped,
  while sticking it is added uncapped (so |F_t| may exceed μ |F_n|);
- the normal force in the cap is |F_n|, F_n the Hertz force with its dashpot (which may pull:
  ``limitForce`` is off by default), so a contact under net tension keeps friction;
- the lever arm is r - δ/2, for the torque and for v_t, on particle pairs and on walls; the
  engine reads it from the pair table (``lever_shortening``, codes.PAIR_LEVER_COLUMN);
- (a fourth, minor one) ξ is incremented and then projected onto the tangent plane without
  rescaling, where granum rescales it to keep its length (kernels/tangential.project_spring).

Use ``"liggghts"`` with a parameter set calibrated in LIGGGHTS, with ``gr.Hertz()`` (whose
default, ``allow_attraction=True``, is LIGGGHTS' Hertz without ``limitForce``). EDEM's manual
page says only that the tangential force "is limited by" μ_s F_n; which of the two caps EDEM
applies is not stated there, so neither convention is claimed to be EDEM's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from numba import njit

from ...errors import ConfigurationError
from ...kernels.tangential import (
    project_spring,
    spring_capped_dashpot_when_sticking,
    spring_dashpot_capped,
)
from .base import LawPart, register
from .hertz import damping_scale

CONVENTIONS = ("granum", "liggghts")
# lever arm r - LIGGGHTS_LEVER_SHORTENING δ (surface_model_default.h: cri = radi - 0.5 deltan)
LIGGGHTS_LEVER_SHORTENING = 0.5


@njit(cache=True, inline="always")
def mindlin_tangential_force(nx, ny, nz, vtx, vty, vtz, overlap, normal_force, normal_stiffness,
                             normal_damping, radius_eff, mass_eff, dt, shear_eff, friction,
                             damping, sx, sy, sz):
    """granum's convention (the module docstring). ``damping`` is
    ``hertz.damping_scale(8 G*, β)``: c_t = damping × √(m* √(R* δ))."""
    root = math.sqrt(radius_eff * overlap)
    stiffness = 8.0 * shear_eff * root
    dashpot = damping * math.sqrt(mass_eff * root)
    sx, sy, sz = project_spring(sx, sy, sz, nx, ny, nz)
    limit = friction * max(normal_force, 0.0)
    return spring_dashpot_capped(sx, sy, sz, vtx, vty, vtz, stiffness, dashpot, limit, dt)


@njit(cache=True, inline="always")
def mindlin_liggghts_tangential_force(nx, ny, nz, vtx, vty, vtz, overlap, normal_force,
                                      normal_stiffness, normal_damping, radius_eff, mass_eff,
                                      dt, shear_eff, friction, damping, sx, sy, sz):
    """LIGGGHTS' convention (the module docstring), same arguments and stiffness and damping as
    :func:`mindlin_tangential_force`: the spring alone capped at μ |F_n|, the dashpot added
    only while sticking."""
    root = math.sqrt(radius_eff * overlap)
    stiffness = 8.0 * shear_eff * root
    dashpot = damping * math.sqrt(mass_eff * root)
    return spring_capped_dashpot_when_sticking(sx, sy, sz, nx, ny, nz, vtx, vty, vtz,
                                               stiffness, dashpot, friction * abs(normal_force),
                                               dt)


@register
@dataclass(frozen=True)
class Mindlin(LawPart):
    """Mindlin no-slip tangential spring with restitution damping and Coulomb cap.

    ``convention``: ``"granum"`` (default) or ``"liggghts"`` — how the Coulomb cap, the normal
    force in it and the lever arm are taken (the module docstring: LIGGGHTS' ``tangential
    history`` caps the spring alone with μ |F_n| and uses the lever arm r - δ/2).
    """

    convention: Literal["granum", "liggghts"] = "granum"

    kind = "tangential"
    name = "mindlin"
    properties = ("shear_eff", "friction", "damping")
    history = ("spring_x", "spring_y", "spring_z")
    force = staticmethod(mindlin_tangential_force)

    def __post_init__(self):
        if self.convention not in CONVENTIONS:
            raise ConfigurationError("contact.tangential.convention", self.convention,
                                     f"one of: {', '.join(CONVENTIONS)}")

    def force_function(self):
        # one function per convention: the default kernel carries no branch for the other
        if self.convention == "liggghts":
            return mindlin_liggghts_tangential_force
        return mindlin_tangential_force

    def pair_values(self, pair):
        return {"damping": damping_scale(8.0 * pair.shear_eff, pair.damping_ratio)}

    def lever_shortening(self) -> float:
        return LIGGGHTS_LEVER_SHORTENING if self.convention == "liggghts" else 0.0
