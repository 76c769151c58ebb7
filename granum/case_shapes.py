"""Clumps in case files: the ``shapes`` list, ``particles[]`` entries of ``type: clumps`` and
factories with ``shape:``.

========================  ==================================================================
case key                  Python
========================  ==================================================================
``shapes[]`` library      ``granum.bodies.library.template(template or name).scaled(scale)``
``shapes[]`` spheres      ``granum.bodies.ClumpTemplate(centres, radii, name, source)``
``shapes[]`` mesh         ``granum.bodies.fit_mesh(file, spheres=, resolution=, scale=,
                          seed=).template``
``particles[]`` clumps    ``sim.fill_clumps(lower, upper, count, shape, material, seed=,
                          velocity=, angular_velocity=)``
``factories[].shape``     ``granum.Factory(region, material, shape=template, ...)``
========================  ==================================================================

A shape is named once and referred to by its name (``shape: maize``), as materials are. Size
rule (:mod:`granum.insertion.clump_fill`): a clump's bounding diameter must be below the
smallest edge of the domain and of the region it is placed in; its member spheres set the
neighbour cells and the Rayleigh time step like spheres of their radii.
"""

from __future__ import annotations

import functools
import weakref
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

from .bodies.template import MAX_SPHERES
from .errors import GranumError

_STRICT = ConfigDict(extra="forbid")
_Finite = Annotated[float, Field(allow_inf_nan=False)]
_Vector3 = tuple[_Finite, _Finite, _Finite]
_Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
_NAME = "name the fills and factories refer to (shape: <name>); unique among the shapes"


class LibraryShapeSpec(BaseModel):
    """A published seed shape of granum.bodies.library, optionally scaled."""

    model_config = _STRICT
    name: str = Field(description=_NAME, min_length=1)
    type: Literal["library"]
    template: str | None = Field(None, description="the library's template name (maize, rice, "
                                                   "soybean, wheat, ...); null: the shape's name")
    scale: float = Field(1.0, description="size factor on the published shape (dimensionless)",
                         gt=0.0, allow_inf_nan=False)


class SpheresShapeSpec(BaseModel):
    """Spheres given in the shape's own frame."""

    model_config = _STRICT
    name: str = Field(description=_NAME, min_length=1)
    type: Literal["spheres"]
    centres: list[_Vector3] = Field(description="sphere centres (m), one [x, y, z] each",
                                    min_length=1, max_length=MAX_SPHERES)
    radii: list[_Positive] = Field(description="sphere radii (m), one per centre",
                                   min_length=1, max_length=MAX_SPHERES)
    source: str = Field("", description="where the shape comes from (for the record)")


class MeshShapeSpec(BaseModel):
    """Spheres fitted to a closed STL/OBJ mesh; the fit's volume and surface-distance errors
    are in granum.bodies.fit_mesh's FitResult."""

    model_config = _STRICT
    name: str = Field(description=_NAME, min_length=1)
    type: Literal["mesh"]
    file: str = Field(description="STL or OBJ file, relative to the case file's folder")
    spheres: int = Field(10, description=f"number of spheres N (count, 1 to {MAX_SPHERES})",
                         ge=1, le=MAX_SPHERES)
    scale: float = Field(1.0, description="factor converting the file's units to m "
                                          "(dimensionless; 0.001 for millimetres)",
                         gt=0.0, allow_inf_nan=False)
    resolution: int = Field(48, description="voxels along the mesh's longest side (count)",
                            ge=16, le=256)
    seed: int = Field(0, description="seed of the fit's surface samples (dimensionless)", ge=0)


SHAPE_MODELS = (LibraryShapeSpec, SpheresShapeSpec, MeshShapeSpec)
ShapeSpec = Annotated[LibraryShapeSpec | SpheresShapeSpec | MeshShapeSpec,
                      Field(discriminator="type")]


class ClumpFillSpec(BaseModel):
    """Rigid clumps of a named shape at random in a box region, centres of mass uniform and
    orientations uniform on SO(3), no member overlapping another clump or the particles
    already there (sim.fill_clumps)."""

    model_config = _STRICT
    type: Literal["clumps"]
    shape: str = Field(description="name of one of the shapes")
    lower: _Vector3 = Field(description="lower corner of the fill region (m), inside the domain")
    upper: _Vector3 = Field(description="upper corner of the fill region (m), inside the domain")
    count: int = Field(description="number of clumps (count)", ge=0)
    material: str = Field(description="name of the clumps' material; its density applies to "
                                      "the union of the shape's spheres")
    seed: int | None = Field(None, description="seed of this fill (dimensionless); null: "
                                               "derived from the case seed", ge=0)
    velocity: _Vector3 | None = Field(None, description="initial velocity of every clump's "
                                                        "centre of mass (m/s)")
    angular_velocity: _Vector3 | None = Field(None, description="initial angular velocity of "
                                                                "every clump (rad/s)")


class ExplicitClumpsSpec(BaseModel):
    """Rigid clumps of a named shape with their centres of mass at given points
    (sim.add_clumps): the form a Python-built case with placed clumps is written back in."""

    model_config = _STRICT
    type: Literal["explicit_clumps"]
    shape: str = Field(description="name of one of the shapes")
    position: list[_Vector3] = Field(description="centre of mass of each clump (m)",
                                     min_length=1)
    material: str = Field(description="name of the clumps' material; its density applies to "
                                      "the union of the shape's spheres")
    orientation: list[tuple[_Finite, _Finite, _Finite, _Finite]] | None = Field(
        None, description="quaternion (w, x, y, z) of each clump turning the shape's own frame "
                          "into space (dimensionless); null: unturned")
    velocity: _Vector3 | list[_Vector3] | None = Field(
        None, description="velocity of the centres of mass (m/s), one for all or one per clump")
    angular_velocity: _Vector3 | list[_Vector3] | None = Field(
        None, description="angular velocity (rad/s), one for all or one per clump")


@functools.lru_cache(maxsize=16)
def _fitted(path: str, mtime: float, spheres: int, resolution: int, scale: float, seed: int,
            name: str):
    from .bodies.fit import fit_mesh

    return fit_mesh(path, spheres=spheres, resolution=resolution, scale=scale, seed=seed,
                    name=name).template


def template_from(shape, folder: Path):
    """The ClumpTemplate of a validated shape entry (mesh files relative to ``folder``)."""
    from .bodies import library
    from .bodies.template import ClumpTemplate

    if shape.type == "library":
        template = library.template(shape.template or shape.name)
        return template if shape.scale == 1.0 else template.scaled(shape.scale)
    if shape.type == "spheres":
        return ClumpTemplate(shape.centres, shape.radii, name=shape.name, source=shape.source)
    path = Path(shape.file)
    path = path if path.is_absolute() else folder / path
    if not path.is_file():
        from .errors import ConfigurationError

        raise ConfigurationError("file", shape.file, f"an existing STL or OBJ file (looked for "
                                                     f"{path})")
    return _fitted(str(path.resolve()), path.stat().st_mtime, shape.spheres, shape.resolution,
                   shape.scale, shape.seed, shape.name)


def shape_templates(spec, folder: Path, issues: list, issue) -> dict:
    """Stage 2 for ``shapes``: each entry built (an issue at its path where the engine refuses
    it: an unknown library name lists the known ones), names unique, every clump narrower than
    the domain. Returns name → template (None where refused)."""
    import numpy as np

    from .bodies import library

    templates: dict = {}
    edge = float(np.min(np.asarray(spec.domain.upper) - np.asarray(spec.domain.lower)))
    for index, shape in enumerate(spec.shapes):
        path = f"shapes[{index}]"
        if shape.name in templates:
            issues.append(issue(f"{path}.name", f"{shape.name!r} is not allowed: a name not used "
                                                "by another shape"))
            continue
        if shape.type == "library" and (shape.template or shape.name) not in library.names():
            key = "template" if shape.template else "name"
            issues.append(issue(f"{path}.{key}", f"{shape.template or shape.name!r} is not "
                                                 "allowed: a template of granum.bodies.library "
                                                 f"({', '.join(library.names())})"))
            templates[shape.name] = None
            continue
        if shape.type == "spheres" and len(shape.radii) != len(shape.centres):
            issues.append(issue(f"{path}.radii", f"{len(shape.radii)} values are not allowed: "
                                                 f"one per centre ({len(shape.centres)})"))
            templates[shape.name] = None
            continue
        try:
            template = template_from(shape, folder)
        except GranumError as error:
            where = f"{path}.{error.key}" if getattr(error, "key", None) in (
                "file", "radii", "centres") else path
            issues.append(issue(where, str(error)))
            templates[shape.name] = None
            continue
        diameter = 2.0 * template.bounding_radius
        if not diameter < edge:
            issues.append(issue(path, f"a clump of bounding diameter {diameter:.4g} m is not "
                                      "allowed: below the smallest domain edge "
                                      f"{edge:.4g} m (2 × bounding radius < the smallest edge)"))
        templates[shape.name] = template
    return templates


def shape_reference(path: str, name, templates: dict, issues: list, issue, suggest):
    """The template a ``shape:`` names (None, with an issue, when no shape has that name)."""
    if name not in templates:
        known = ", ".join(templates) or "none defined: add a shapes list"
        issues.append(issue(path, f"{name!r} is not allowed: the name of one of the shapes "
                                  f"({known}){suggest(name, list(templates))}"))
        return None
    return templates[name]


def fits_region(path: str, template, low, high, what: str, issues: list, issue) -> None:
    """An issue when the clump's bounding diameter is not below the region's smallest edge."""
    import numpy as np

    edge = float(np.min(np.asarray(high) - np.asarray(low)))
    diameter = 2.0 * template.bounding_radius
    if not diameter < edge:
        issues.append(issue(path, f"a clump of bounding diameter {diameter:.4g} m is not "
                                  f"allowed in {what} of smallest edge {edge:.4g} m (2 × "
                                  "bounding radius < the smallest edge)"))


def member_count(spec, name) -> int:
    """Member spheres of the shape ``name`` without building it (memory estimates)."""
    for shape in spec.shapes:
        if shape.name == name:
            if shape.type == "spheres":
                return len(shape.radii)
            if shape.type == "mesh":
                return shape.spheres
            try:
                from .bodies import library

                return len(library.template(shape.template or shape.name))
            except GranumError:
                return 1
    return 1


#: the particles entries that make clumps
CLUMP_TYPES = ("clumps", "explicit_clumps")


def uses_clumps(spec) -> bool:
    return any(p.type in CLUMP_TYPES for p in spec.particles) or any(
        getattr(f, "shape", None) is not None for f in spec.factories)


_ENTRIES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def remember_entry(template, entry: dict) -> None:
    """Keep the case entry a template was built from, so that it is written back as given (a
    library name stays a library name)."""
    _ENTRIES[template] = dict(entry)


def shapes_to_case(templates) -> tuple[list[dict], dict]:
    """``shapes`` entries for the templates a simulation used — the case entry a template was
    built from, else ``type: spheres`` (exact) — and template id → the name each is written
    under."""
    out, names = [], {}
    for template in templates:
        if id(template) in names:
            continue
        if template in _ENTRIES:
            entry = _ENTRIES[template]
            names[id(template)] = entry["name"]
            out.append(entry)
            continue
        base = template.name or "shape"
        name, k = base, 1
        while name in names.values():
            k += 1
            name = f"{base}_{k}"
        names[id(template)] = name
        entry = {"name": name, "type": "spheres", "centres": template.centres.tolist(),
                 "radii": template.radii.tolist()}
        if template.source:
            entry["source"] = template.source
        out.append(entry)
    return out, names
