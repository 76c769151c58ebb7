"""Bonds in case files: the ``fixed``, ``bonds`` and ``bond_damping`` keys.

========================  ==================================================================
case key                  Python
========================  ==================================================================
``fixed[]``               ``sim.fix_particles(ids, velocity=, angular_velocity=)``, the ids
                          those of ``ids`` or of the particles whose centres lie in
                          ``region`` (``granum.insertion.make_region``) when it is built
``bonds[]``               ``sim.add_bonds(law, pairs=, particles=, materials=, tolerance=,
                          damping_ratio=, seed=)``, ``law`` ``{type: parallel|beam, ...}``
                          (``granum.ParallelBond``, ``granum.BeamBond``); ``region`` selects
                          the ``particles`` by their centres, as ``fixed`` does
``bond_damping``          ``sim.bonds.mass_damping = mass_damping``
``particles[]`` of type   ``sim.add_bonded_body(body, material, offset=, group_materials=)``,
``bonded_body``           ``body`` a builder of granum.bonding and its arguments
========================  ==================================================================

A case is built in the order materials, walls, shapes, particles, fixed, bonds: the particle
sources first (bonded bodies made by a generator belong with them), then the particles held to
a prescribed motion, then the bonds between the particles there are — so a bond to a held
particle sees it held (its damping uses the free particle's mass) and a region selects from
every particle of the case. Each ``bonds`` entry is one ``add_bonds`` call: its strengths are
drawn with its ``seed`` (null: from the case's seed and the number of fills and bond calls
before it, as in Python).

:func:`bonds_to_case` writes these keys back from the calls a simulation recorded
(``Simulation.particle_sources``): an entry a case made as it was given, a call from Python with
the ids it was given, moved after every particle source. A script whose order a case cannot
repeat that way (a fill after bonds, a particle added after bonds searched among all particles,
a particle held after bonds with viscous damping were made) is refused with the reason.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from .errors import ConfigurationError, GranumError

_STRICT = ConfigDict(extra="forbid")
_Finite = Annotated[float, Field(allow_inf_nan=False)]
_Vector3 = tuple[_Finite, _Finite, _Finite]
_Id = Annotated[int, Field(ge=0)]

#: the methods whose records these keys write back
METHODS = ("fix_particles", "add_bonds")

# descriptions of the bond laws' parameters (granum.models.bond; the laws check the ranges)
_LAW_FIELDS = {
    "normal_stiffness": "normal stiffness per area of the cement disc k̄_n (Pa/m), > 0",
    "shear_stiffness": "shear stiffness per area of the cement disc k̄_s (Pa/m), > 0",
    "youngs_modulus": "Young's modulus E of the bond material (Pa), > 0",
    "poisson_ratio": "Poisson's ratio ν of the bond material (dimensionless), in [0, 0.5)",
    "tensile_strength": "mean tensile strength σ̄_c (Pa), > 0",
    "shear_strength": "mean shear strength τ̄_c (Pa), > 0",
    "radius_multiplier": "λ̄ (dimensionless), in (0, 1]: the bond radius R̄ = λ̄ min(R_A, R_B)",
    "strength_distribution": "how per-bond strengths are drawn: constant (the mean), normal "
                             "(truncated at > 0) or weibull",
    "strength_spread": "the strengths' spread (dimensionless): coefficient of variation "
                       "(normal) or Weibull modulus (weibull), > 0; 0 with constant",
}


def _law_models():
    import dataclasses

    from pydantic import create_model

    from .models.bond import BeamBond, ParallelBond
    from .models.bond.strength import DISTRIBUTIONS

    models = []
    for cls in (ParallelBond, BeamBond):
        summary = " ".join((cls.__doc__ or cls.name).strip().split("\n\n")[0].split())
        summary = summary.replace("module docstring", cls.__module__)
        fields = {"type": (Literal[cls.name], Field(description=summary))}
        for f in dataclasses.fields(cls):
            default = ... if f.default is dataclasses.MISSING else f.default
            kind = (Literal[tuple(DISTRIBUTIONS)] if f.name == "strength_distribution"
                    else _Finite)
            fields[f.name] = (kind, Field(default, description=_LAW_FIELDS[f.name]))
        model = create_model(f"BondLaw{cls.__name__}", __config__=_STRICT, __doc__=summary,
                             **fields)
        model.__granum_class__ = cls
        models.append(model)
    return models


LAW_MODELS = _law_models()
BondLawSpec = Annotated[LAW_MODELS[0] | LAW_MODELS[1], Field(discriminator="type")]


def _region_type():
    from .case import RegionType

    return RegionType


_REGION = "{type: box, lower, upper} or {type: cylinder, base, axis, radius, height}"


class FixedSpec(BaseModel):
    """Particles held to a prescribed motion (sim.fix_particles): their inverse mass and
    inertia become 0, so no load changes their velocity — a clamp, a support, a plate or grip
    moving at a set speed. Contacts and bonds still see their real mass. Give ids or a region."""

    model_config = _STRICT
    ids: list[_Id] | None = Field(None, description="particle ids (dimensionless, from 0 in "
                                                    "the order the particles entries make "
                                                    "them); or region", min_length=1)
    region: _region_type() | None = Field(
        None, description=f"the particles whose centres lie in this region when the case is "
                          f"built, after every particles entry: {_REGION}; or ids")
    velocity: _Vector3 | list[_Vector3] | None = Field(
        None, description="their velocity (m/s), one for all or one per particle; null: at rest")
    angular_velocity: _Vector3 | list[_Vector3] | None = Field(
        None, description="their angular velocity (rad/s), one for all or one per particle; "
                          "null: none")


class BondSpec(BaseModel):
    """Bonds with one law (sim.add_bonds): between the particle pairs ``pairs``, or else between
    every two of the selected particles (``particles`` or ``region``; default all) whose
    surfaces are at most ``tolerance`` × the smaller radius apart, touching and overlapping
    spheres included; ``materials`` keeps the pairs of one material, or of two (one sphere of
    each), so that a material pair takes a law of its own."""

    model_config = _STRICT
    law: BondLawSpec = Field(description="the bond law: {type: parallel, ...} "
                                         "(granum.ParallelBond) or {type: beam, ...} "
                                         "(granum.BeamBond)")
    pairs: list[tuple[_Id, _Id]] | None = Field(
        None, description="particle id pairs to bond (dimensionless), [[a, b], ...]; null: "
                          "search the pairs within tolerance", min_length=1)
    particles: list[_Id] | None = Field(None, description="ids of the particles to search for "
                                                          "pairs among (dimensionless); null: "
                                                          "all (or region)",
                                        min_length=1)
    region: _region_type() | None = Field(
        None, description=f"search among the particles whose centres lie in this region when "
                          f"the case is built: {_REGION}; null: all (or particles)")
    materials: str | list[str] | None = Field(
        None, description="one material (both spheres of it) or two (one sphere of each, "
                          "either way round); null: any")
    tolerance: float = Field(0.05, description="largest gap between bonded surfaces "
                                               "(dimensionless), a fraction of the smaller "
                                               "radius", ge=0.0, allow_inf_nan=False)
    damping_ratio: float = Field(0.0, description="viscous damping of each bond mode "
                                                  "(dimensionless), a fraction of its critical "
                                                  "damping, in [0, 1)", ge=0.0, lt=1.0)
    seed: int | None = Field(None, description="seed of the strengths drawn (dimensionless); "
                                               "null: derived from the case seed", ge=0)


class BondedBodySpec(BaseModel):
    """The spheres of a bonded body made by a builder of granum.bonding — a stem (straw,
    stalk), a sheet (leaf), a soil aggregate, a packing of a box or a closed mesh —
    shifted by ``offset`` (sim.add_bonded_body); bond them with a ``bonds`` entry."""

    model_config = _STRICT
    type: Literal["bonded_body"]
    body: dict = Field(description="the builder and its arguments: {type: stem | sheet | "
                                   "aggregate | aggregate_from_mesh | simple_cubic | "
                                   "hexagonal_close | gapped | random_dense | inside_mesh, "
                                   "...} (granum.bonding; lengths in m)")
    material: str = Field(description="name of the spheres' material (with group_materials: "
                                      "unused, give the first)")
    group_materials: list[str] | None = Field(
        None, description="one material per group label of the body, in label order (a "
                          "stem: [rind, pith]); null: every sphere of material")
    offset: _Vector3 = Field((0.0, 0.0, 0.0), description="shift of the body's positions (m)")


def body_of(path: str, entry, issues: list, Issue):
    """The BondedBody of a ``bonded_body`` entry, or None with an issue naming its key."""
    from .bonding.bodies import build_body

    try:
        return build_body(entry.body, f"{path}.body")
    except GranumError as error:
        key = getattr(error, "key", None) or getattr(error, "kind", f"{path}.body")
        if not str(key).startswith(path):
            key = f"{path}.body.{key}"
        issues.append(Issue(str(key), str(error)))
    except TypeError as error:  # a builder called with arguments it does not take
        issues.append(Issue(f"{path}.body", str(error)))
    return None


class BondDampingSpec(BaseModel):
    """Mass-proportional damping of every bonded particle (sim.bonds.mass_damping): -γ m v and
    -γ I ω, so that a quasi-static test settles (a mode of angular frequency ω gets a damping
    ratio γ/(2ω)); explicit, stable for γ dt < 2."""

    model_config = _STRICT
    mass_damping: float = Field(0.0, description="γ (1/s), ≥ 0; 0: none", ge=0.0,
                                allow_inf_nan=False)


def root_fields() -> dict:
    """The top-level keys of the case schema (granum.case._Schema)."""
    return {
        "fixed": (list[FixedSpec], Field([], description="particles held to a prescribed "
                                                         "motion (sim.fix_particles), after "
                                                         "the particles")),
        "bonds": (list[BondSpec], Field([], description="bonds (sim.add_bonds), after the "
                                                        "particles and fixed")),
        "bond_damping": (BondDampingSpec | None, Field(None, description="mass damping of the "
                                                                         "bonded particles "
                                                                         "(sim.bonds."
                                                                         "mass_damping)")),
    }


# -- stage 2: cross-checks -------------------------------------------------------------------
def cross_check(spec, issues: list, material_ref) -> None:
    """The checks that need no simulation: the laws' parameters (as the law classes check
    them), material names, one selection per entry, the regions."""
    from .case import Issue, _engine_issue, _region_checked

    for index, entry in enumerate(spec.fixed):
        path = f"fixed[{index}]"
        if (entry.ids is None) == (entry.region is None):
            issues.append(Issue(path, "exactly one of ids or region is required"))
        if entry.region is not None:
            _region_checked(f"{path}.region", entry.region, issues)
    for index, entry in enumerate(spec.bonds):
        path = f"bonds[{index}]"
        params = entry.law.model_dump()
        cls = type(entry.law).__granum_class__
        params.pop("type")
        try:
            cls(**params)
        except ConfigurationError as error:
            issues.append(_engine_issue(f"{path}.law", error, params))
        given = [key for key in ("pairs", "particles", "region")
                 if getattr(entry, key) is not None]
        if len(given) > 1:
            issues.append(Issue(f"{path}.{given[1]}", f"is not allowed with {given[0]}: give "
                                                      "pairs, particles or region (or none: "
                                                      "all particles)"))
        if entry.pairs is not None and entry.materials is not None:
            issues.append(Issue(f"{path}.materials", "is not allowed with pairs: pairs name "
                                                     "the particles themselves"))
        if entry.region is not None:
            _region_checked(f"{path}.region", entry.region, issues)
        named = entry.materials
        if isinstance(named, list):
            if not 1 <= len(named) <= 2:
                issues.append(Issue(f"{path}.materials", f"{len(named)} names are not "
                                                         "allowed: one material or two"))
            for k, name in enumerate(named):
                material_ref(f"{path}.materials[{k}]", name)
        elif named is not None:
            material_ref(f"{path}.materials", named)


# -- stage 3: building -----------------------------------------------------------------------
def _in_region(simulation, region) -> np.ndarray:
    from .insertion import make_region

    s = simulation.particles
    return s.ids[make_region(region.model_dump()).contains(s.position)].astype(np.int64)


def _failing(path: str, entry, error, origin):
    """A CaseError at the key of ``entry`` an engine error names (``bond.pairs`` →
    ``bonds[0].pairs`` when the entry gives pairs), else at the entry."""
    from .case import CaseError, Issue

    if isinstance(error, ConfigurationError):
        field = str(error.key).rsplit(".", 1)[-1].split("[")[0]
        if getattr(entry, field, None) is not None:
            path = f"{path}.{field}"
    return CaseError([Issue(path, str(error))], origin)


def build(simulation, spec, materials: dict, origin) -> None:
    """Hold the ``fixed`` particles, make the ``bonds`` and set ``bond_damping`` (in that order;
    after every particle source, see the module docstring). Each call's record remembers the
    entry it came from, so :func:`bonds_to_case` writes the entry back as it was given."""
    from .case import CaseError, Issue

    entries = simulation.__dict__.setdefault("case_entries", {})

    def call(path, entry, action):
        try:
            action()
        except GranumError as error:
            raise _failing(path, entry, error, origin) from None
        entries[len(simulation.particle_sources) - 1] = entry.model_dump(
            exclude_defaults=True, mode="json")

    for index, entry in enumerate(spec.fixed):
        path = f"fixed[{index}]"
        ids = entry.ids if entry.ids is not None else _in_region(simulation, entry.region)
        if len(ids) == 0:
            raise CaseError([Issue(f"{path}.region", "holds no particle centre when the case "
                                                     "is built: a region around the particles "
                                                     "to hold")], origin)
        call(path, entry, lambda e=entry, ids=ids: simulation.fix_particles(
            np.asarray(ids, dtype=np.int64), velocity=e.velocity,
            angular_velocity=e.angular_velocity))
    for index, entry in enumerate(spec.bonds):
        path = f"bonds[{index}]"
        params = entry.law.model_dump()
        cls = type(entry.law).__granum_class__
        params.pop("type")
        particles = entry.particles
        if entry.region is not None:
            particles = _in_region(simulation, entry.region)
            if len(particles) < 2:
                raise CaseError([Issue(f"{path}.region", f"holds {len(particles)} particle "
                                                         "centres when the case is built: at "
                                                         "least two to bond")], origin)
        materials_given = entry.materials
        if isinstance(materials_given, list):
            materials_given = [materials[name] for name in materials_given]
        elif materials_given is not None:
            materials_given = materials[materials_given]
        call(path, entry, lambda e=entry, p=particles, m=materials_given, params=params,
             cls=cls: simulation.add_bonds(
                 cls(**params), pairs=None if e.pairs is None else np.asarray(
                     e.pairs, dtype=np.int64), particles=None if p is None else np.asarray(
                     p, dtype=np.int64), materials=m, tolerance=e.tolerance,
                 damping_ratio=e.damping_ratio, seed=e.seed))
    if spec.bond_damping is not None:
        try:
            simulation.bonds.mass_damping = spec.bond_damping.mass_damping
        except GranumError as error:
            raise CaseError([Issue("bond_damping.mass_damping", str(error))], origin) from None


# -- writing back ----------------------------------------------------------------------------
def law_to_case(law) -> dict:
    """A bond law as ``{type: parallel|beam, ...}``, parameters at their defaults left out."""
    import dataclasses

    out = {"type": law.name}
    for f in dataclasses.fields(law):
        value = getattr(law, f.name)
        if f.default is dataclasses.MISSING or value != f.default:
            out[f.name] = value
    return out


def _vectors(value):
    if value is None:
        return None
    value = np.asarray(value, dtype=float)
    return value.reshape(3) if value.size == 3 else value.reshape(-1, 3)


#: particle sources that draw a seed from the simulation's counter, as add_bonds does
_SEEDED = ("fill_random", "fill_lattice", "fill_clumps")


def _check_order(sources) -> None:
    """Refuse particles added after bonds where a case, which adds every particle first, would
    make other bonds: a fill after ``add_bonds`` (both draw their seeds from one counter, in
    call order), or any particle after bonds searched among all particles (the search would
    see it)."""
    from .case import CaseError, Issue

    bonded = searched_all = False
    for method, a in sources:
        if method == "add_bonds":
            bonded = True
            searched_all |= a["pairs"] is None and a["particles"] is None
        elif method not in METHODS and bonded:
            if method in _SEEDED or searched_all:
                why = ("its seed and the bonds' come from one counter in call order"
                       if method in _SEEDED else "the bonds were searched among all particles")
                raise CaseError([Issue("particles", f"{method} after add_bonds has no "
                                                    f"case-file form: a case adds every "
                                                    f"particle before it bonds any, and {why}; "
                                                    "add the particles first, or give "
                                                    "add_bonds its particles or pairs")])


def bonds_to_case(simulation, material_name) -> dict:
    """The ``fixed``, ``bonds`` and ``bond_damping`` keys of ``simulation`` (those it needs):
    from its recorded calls (module docstring). Raises :class:`granum.case.CaseError` for an
    order of calls a case cannot repeat."""
    from .case import CaseError, Issue

    sources = getattr(simulation, "particle_sources", [])
    entries = getattr(simulation, "case_entries", {})
    out: dict = {"fixed": [], "bonds": []}
    _check_order(sources)
    damped = False
    for index, (method, a) in enumerate(sources):
        if method not in METHODS:
            continue
        key = "fixed" if method == "fix_particles" else "bonds"
        if key == "fixed" and damped:
            raise CaseError([Issue("fixed", "fix_particles after add_bonds with a "
                                            "damping_ratio has no case-file form: a case holds "
                                            "particles before it bonds them, and the bonds' "
                                            "damping depends on it")])
        if index in entries:
            out[key].append(entries[index])
        elif key == "fixed":
            entry = {"ids": np.asarray(a["ids"], dtype=np.int64).reshape(-1)}
            for name in ("velocity", "angular_velocity"):
                if a[name] is not None:
                    entry[name] = _vectors(a[name])
            out[key].append(entry)
        else:
            entry = {"law": law_to_case(a["law"])}
            if a["pairs"] is not None:
                entry["pairs"] = np.asarray(a["pairs"], dtype=np.int64).reshape(-1, 2)
            if a["particles"] is not None:
                entry["particles"] = np.asarray(a["particles"], dtype=np.int64).reshape(-1)
            if a["materials"] is not None:
                named = a["materials"]
                entry["materials"] = ([material_name(m) for m in named]
                                      if isinstance(named, (list, tuple))
                                      else material_name(named))
            for name, default in (("tolerance", 0.05), ("damping_ratio", 0.0), ("seed", None)):
                if a[name] != default:
                    entry[name] = a[name]
            out[key].append(entry)
        if key == "bonds" and (entries.get(index, a).get("damping_ratio") or 0.0) > 0.0:
            damped = True
    out = {k: v for k, v in out.items() if v}
    if simulation.bonds.mass_damping != 0.0:
        out["bond_damping"] = {"mass_damping": simulation.bonds.mass_damping}
    return out
