"""The contact-law extension point: law parts, their registry and the per-pair contact model.

A law part is a frozen dataclass (its parameters, validated on construction) with:

- ``kind``: ``"normal"``, ``"tangential"``, ``"rolling"`` or ``"cohesion"``;
- ``name``: the registry name used in case files;
- ``properties``: the per-pair values its force function takes, in order. Names from
  :meth:`granum.materials.PairInput.standard_values` (``youngs_eff``, ``friction``, ...) are
  filled by the engine; any other name must be returned by :meth:`LawPart.pair_values`;
- ``history``: the names of its per-contact history slots (the engine allocates, zeroes and
  carries them over neighbour-list rebuilds);
- ``force``: a Numba function with the signature of its kind (below);
- ``acts_apart`` / :meth:`LawPart.reach`: whether and how far beyond contact it acts.

Force-function signatures (all scalars; n points from particle i to j; forces act on i):

- normal: ``f(overlap, overlap_rate, radius_eff, mass_eff, *properties, *history)
  -> (normal_force, stiffness, damping, *history)`` — normal_force > 0 is repulsive;
  stiffness and damping are the current tangent values, offered to the tangential law.
- tangential: ``f(nx, ny, nz, vtx, vty, vtz, overlap, normal_force, normal_stiffness,
  normal_damping, radius_eff, mass_eff, dt, *properties, *history) -> (ftx, fty, ftz, *history)``
  — v_t is the tangential velocity of i relative to j at the contact.
- rolling: ``f(nx, ny, nz, wx, wy, wz, overlap, normal_force, normal_stiffness, radius_eff,
  mass_eff, dt, *properties, *history) -> (tx, ty, tz, *history)`` — w = ω_i - ω_j; the torque
  acts on i (and its opposite on j).
- cohesion: ``f(overlap, overlap_rate, radius_eff, mass_eff, dt, *properties, *history)
  -> (normal_force, *history)`` — added to the normal force; negative is attractive.

Adding a law: write its module with the dataclass and force function, decorate the class with
``@register``, import the module in ``granum/models/contact/__init__.py``. Nothing else changes:
the composer generates the fused kernel from these declarations.
"""

from __future__ import annotations

import dataclasses
import inspect
from dataclasses import dataclass
from typing import ClassVar

from ...errors import ConfigurationError, UnknownNameError, pop_kind
from ...materials import PairInput

KINDS = ("normal", "tangential", "rolling", "cohesion")
STANDARD_PROPERTIES = ("youngs_eff", "shear_eff", "restitution", "damping_ratio", "friction",
                       "rolling_friction")

_REGISTRY: dict[str, dict[str, type]] = {kind: {} for kind in KINDS}


class LawPart:
    """Base of all law parts (see the module docstring)."""

    kind: ClassVar[str] = ""
    name: ClassVar[str] = ""
    properties: ClassVar[tuple[str, ...]] = ()
    history: ClassVar[tuple[str, ...]] = ()
    acts_apart: ClassVar[bool] = False
    force: ClassVar[object] = None
    # "unit, range; meaning" of each parameter, for the case-file reference (a test checks
    # that every numeric key of the case schema states a unit)
    parameter_units: ClassVar[dict[str, str]] = {}

    def force_function(self):
        """The compiled force function the composer calls for this part: the class's ``force``,
        unless an option of the part selects another one with the same arguments (so an option
        costs nothing per contact in the kernel that does not use it)."""
        function = inspect.getattr_static(type(self), "force")
        return getattr(function, "__func__", function)

    def pair_values(self, pair: PairInput) -> dict[str, float]:
        """Law-specific per-pair values (names in ``properties`` that are not standard)."""
        return {}

    def reach(self, pair: PairInput, largest_radius: float) -> float:
        """Distance beyond contact (m) at which this law still acts for this pair."""
        return 0.0

    def ignores(self) -> tuple[str, ...]:
        """Interaction values (``restitution``, ``friction``, ``rolling_friction``) this part
        does not read with its present parameters although they reach its pair table (a
        parameter of its own takes their place); a value no part reads is refused
        (:mod:`granum.models.contact.usage`)."""
        return ()

    def lever_shortening(self) -> float:
        """λ in the lever arm r - λ δ from each centre to the contact point (δ the overlap),
        which the engine uses for the tangential force's torque and for the spin part of the
        contact velocity. Read from the tangential part: 0 (the arm is the radius, Cundall &
        Strack 1979) unless the law says otherwise (Mindlin's LIGGGHTS convention: 1/2)."""
        return 0.0

    def column_name(self, prop: str) -> str:
        """The pair-table column a property lives in (standard names are shared)."""
        return prop if prop in STANDARD_PROPERTIES else f"{self.kind}.{self.name}.{prop}"

    def values_for(self, pair: PairInput) -> dict[str, float]:
        standard = pair.standard_values()
        own = self.pair_values(pair)
        values = {}
        for prop in self.properties:
            if prop in STANDARD_PROPERTIES:
                values[prop] = standard[prop]
            elif prop in own:
                values[self.column_name(prop)] = float(own[prop])
            else:
                raise RuntimeError(f"law {self.name!r} declares property {prop!r} but its "
                                   "pair_values() does not return it")
        return values

    def to_dict(self) -> dict:
        """The law as a case-file mapping: ``{"type": name, **parameters}``."""
        out = {"type": self.name}
        for f in dataclasses.fields(self):
            out[f.name] = getattr(self, f.name)
        return out


def register(cls):
    """Class decorator: make a law part available by ``(kind, name)``."""
    if cls.kind not in KINDS:
        raise ValueError(f"{cls.__name__}.kind must be one of {KINDS}")
    _REGISTRY[cls.kind][cls.name] = cls
    return cls


def known_laws(kind: str) -> list[str]:
    return sorted(_REGISTRY[kind])


def law_class(kind: str, name: str) -> type:
    try:
        return _REGISTRY[kind][name]
    except KeyError:
        raise UnknownNameError(f"{kind} contact law", name, _REGISTRY[kind]) from None


def make_law(kind: str, spec) -> LawPart | None:
    """A law part from an instance, a registry name or a mapping ``{"type": name, ...}`` (also
    spelt ``{"law": name, ...}``)."""
    if spec is None or isinstance(spec, LawPart):
        if spec is not None and spec.kind != kind:
            raise ConfigurationError(f"contact.{kind}", spec.name,
                                     f"a {kind} law, one of: {', '.join(known_laws(kind))}")
        return spec
    if isinstance(spec, str):
        return law_class(kind, spec)()
    if isinstance(spec, dict):
        params = dict(spec)
        name = pop_kind(params, "law", f"contact.{kind}")
        if name is None:
            raise ConfigurationError(f"contact.{kind}.type", None,
                                     f"one of: {', '.join(known_laws(kind))}")
        return law_class(kind, name)(**params)
    raise ConfigurationError(f"contact.{kind}", spec, "a law instance, name or mapping")


@dataclass(frozen=True, init=False)
class ContactModel:
    """The laws acting on one material pair: normal, tangential, rolling and cohesion parts.

    Each part is a law instance, its registry name, or None (no such part; the normal part is
    required). Example: ``ContactModel(normal="hertz", tangential="mindlin")``.
    """

    normal: LawPart
    tangential: LawPart | None
    rolling: LawPart | None
    cohesion: LawPart | None

    def __init__(self, normal="hertz", tangential="mindlin", rolling=None, cohesion=None):
        normal_part = make_law("normal", normal)
        if normal_part is None:
            raise ConfigurationError("contact.normal", None,
                                     f"one of: {', '.join(known_laws('normal'))}")
        object.__setattr__(self, "normal", normal_part)
        object.__setattr__(self, "tangential", make_law("tangential", tangential))
        object.__setattr__(self, "rolling", make_law("rolling", rolling))
        object.__setattr__(self, "cohesion", make_law("cohesion", cohesion))

    def parts(self) -> list[LawPart]:
        return [p for p in (self.normal, self.tangential, self.rolling, self.cohesion)
                if p is not None]

    def values_for(self, pair: PairInput) -> dict[str, float]:
        values: dict[str, float] = {}
        for part in self.parts():
            values.update(part.values_for(pair))
        return values

    def reach(self, pair: PairInput, largest_radius: float) -> float:
        return max(part.reach(pair, largest_radius) for part in self.parts())

    def lever_shortening(self) -> float:
        return 0.0 if self.tangential is None else self.tangential.lever_shortening()

    def history_size(self) -> int:
        return sum(len(part.history) for part in self.parts())

    def to_dict(self) -> dict:
        return {kind: (None if part is None else part.to_dict())
                for kind, part in zip(KINDS, (self.normal, self.tangential, self.rolling,
                                              self.cohesion), strict=True)}

    def describe(self) -> str:
        return " + ".join(f"{p.kind}:{p.name}" for p in self.parts())


def HertzMindlin(**normal_options) -> ContactModel:
    """Hertz normal force with Mindlin no-slip tangential force (EDEM's default model)."""
    from .hertz import Hertz
    from .mindlin import Mindlin

    return ContactModel(normal=Hertz(**normal_options), tangential=Mindlin())


def LinearSpringDashpot(**normal_options) -> ContactModel:
    """Linear spring–dashpot normal force with a linear Coulomb-capped tangential spring."""
    from .linear import Linear
    from .tangential_linear import LinearTangential

    return ContactModel(normal=Linear(**normal_options), tangential=LinearTangential())
