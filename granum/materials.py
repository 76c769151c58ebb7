"""Materials, pair interactions and the effective pair properties contact laws need.

A :class:`Material` holds what belongs to one solid (density, Young's modulus, Poisson ratio).
An :class:`Interaction` holds what belongs to a *pair* of materials (restitution, friction,
rolling friction, the contact model). Pairs that are not set explicitly use the simulation's
default interaction (documented in :meth:`granum.Simulation.set_default_interaction`).

Effective (pair) properties follow the usual Hertz–Mindlin definitions (Johnson 1985,
*Contact Mechanics*, ch. 4 and 7; Di Renzo & Di Maio 2004, Chem. Eng. Sci. 59:525):

    1/E* = (1 - ν_i²)/E_i + (1 - ν_j²)/E_j
    1/G* = (2 - ν_i)/G_i + (2 - ν_j)/G_j,   G = E / (2 (1 + ν))
    1/R* = 1/R_i + 1/R_j,                   1/m* = 1/m_i + 1/m_j

A wall has infinite radius and mass, so R* = R_particle and m* = m_particle there. A rigid
material (``youngs_modulus=inf``) contributes nothing to 1/E* and 1/G*.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .errors import ConfigurationError, is_boolean, require_positive, require_range


@dataclass(frozen=True)
class Material:
    """A solid material.

    Parameters
    ----------
    name: unique label, used in output and case files.
    density: kg/m³, > 0.
    youngs_modulus: Pa, > 0; ``float('inf')`` for a rigid wall material.
    poisson_ratio: dimensionless, in (-1, 0.5).
    """

    name: str
    density: float
    youngs_modulus: float
    poisson_ratio: float

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ConfigurationError("material.name", self.name, "a non-empty string")
        key = f"material[{self.name}]"
        object.__setattr__(self, "density", require_positive(f"{key}.density", self.density,
                                                             "kg/m³"))
        modulus = self.youngs_modulus
        if not (isinstance(modulus, float) and modulus == math.inf):  # rigid: a wall material
            modulus = require_positive(f"{key}.youngs_modulus", modulus, "Pa")
        object.__setattr__(self, "youngs_modulus", modulus)
        object.__setattr__(self, "poisson_ratio", require_range(
            f"{key}.poisson_ratio", self.poisson_ratio, -1.0, 0.5, low_open=True, high_open=True))

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + ν)), Pa."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def is_rigid(self) -> bool:
        return self.youngs_modulus == math.inf


def effective_youngs_modulus(a: Material, b: Material) -> float:
    """E* of a pair (Hertz), Pa; see the module docstring."""
    compliance = sum((1.0 - m.poisson_ratio ** 2) / m.youngs_modulus for m in (a, b))
    return math.inf if compliance == 0.0 else 1.0 / compliance


def effective_shear_modulus(a: Material, b: Material) -> float:
    """G* of a pair (Mindlin), Pa; see the module docstring."""
    compliance = sum((2.0 - m.poisson_ratio) / m.shear_modulus for m in (a, b))
    return math.inf if compliance == 0.0 else 1.0 / compliance


def damping_ratio_from_restitution(restitution: float) -> float:
    """β = -ln e / sqrt(ln² e + π²), in [0, 1).

    The damping ratio of a linear oscillator whose amplitude ratio over half a period is e; used by
    the linear spring–dashpot (exactly) and, as EDEM and LIGGGHTS do, by Hertz–Mindlin
    (Tsuji et al. 1992, Powder Technol. 71:239; LIGGGHTS ``model hertz``). Sign is positive here:
    the dissipative force is always written as opposing the relative velocity.
    """
    log_e = math.log(restitution)
    return -log_e / math.sqrt(log_e * log_e + math.pi * math.pi)


@dataclass(frozen=True)
class Interaction:
    """What belongs to a pair of materials.

    Parameters
    ----------
    restitution: coefficient of normal restitution, in (0, 1].
    friction: Coulomb (sliding) friction coefficient μ, ≥ 0.
    rolling_friction: rolling friction coefficient μ_r, ≥ 0 (used by rolling-resistance laws).
    contact: the :class:`granum.ContactModel` for this pair, or None for the simulation's model.
    given: the names of the values set explicitly (``Simulation.set_interaction`` records
    them): each must be read by a law of the pair's contact model
    (:mod:`granum.models.contact.usage`); values taken from defaults are not checked.
    """

    restitution: float = 0.5
    friction: float = 0.5
    rolling_friction: float = 0.0
    contact: object = field(default=None, compare=False)
    given: frozenset = field(default=frozenset(), compare=False)

    def __post_init__(self):
        object.__setattr__(self, "restitution", require_range(
            "interaction.restitution", self.restitution, 0.0, 1.0, low_open=True))
        friction = _number("interaction.friction", self.friction)
        if not friction >= 0.0 or friction == math.inf:
            raise ConfigurationError("interaction.friction", self.friction, "a number ≥ 0")
        object.__setattr__(self, "friction", friction)
        rolling = _number("interaction.rolling_friction", self.rolling_friction)
        if not rolling >= 0.0 or rolling == math.inf:
            raise ConfigurationError("interaction.rolling_friction", self.rolling_friction,
                                     "a number ≥ 0")
        object.__setattr__(self, "rolling_friction", rolling)
        object.__setattr__(self, "given", frozenset(self.given))


def _number(key: str, value) -> float:
    """``value`` as a float; a truth value or a word is refused naming ``key``."""
    try:
        if is_boolean(value):
            raise TypeError
        return float(value)
    except (TypeError, ValueError):
        raise ConfigurationError(key, value, "a number ≥ 0") from None


@dataclass(frozen=True)
class PairInput:
    """Everything a contact law may use to compute its per-pair values (host side, once)."""

    first: Material
    second: Material
    interaction: Interaction

    @property
    def youngs_eff(self) -> float:
        return effective_youngs_modulus(self.first, self.second)

    @property
    def shear_eff(self) -> float:
        return effective_shear_modulus(self.first, self.second)

    @property
    def damping_ratio(self) -> float:
        return damping_ratio_from_restitution(self.interaction.restitution)

    def standard_values(self) -> dict[str, float]:
        """The pair values every law may ask for by name."""
        return {
            "youngs_eff": self.youngs_eff,
            "shear_eff": self.shear_eff,
            "restitution": self.interaction.restitution,
            "damping_ratio": self.damping_ratio,
            "friction": self.interaction.friction,
            "rolling_friction": self.interaction.rolling_friction,
        }
