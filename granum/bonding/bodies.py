"""A bonded body from a mapping — ``{type: stem, length: ..., outer_diameter: ...}`` — the form
a case file and ``Simulation.add_bonded_body`` take: the builder of granum.bonding named by
``type`` called with the other keys as its arguments."""

from __future__ import annotations

import inspect

from ..errors import ConfigurationError, UnknownNameError
from . import generators, packing

#: body type → builder (granum.bonding.generators, granum.bonding.packing)
BUILDERS = {"stem": generators.stem, "sheet": generators.sheet,
            "aggregate": generators.aggregate,
            "aggregate_from_mesh": generators.aggregate_from_mesh,
            "simple_cubic": packing.simple_cubic, "hexagonal_close": packing.hexagonal_close,
            "gapped": packing.gapped, "random_dense": packing.random_dense,
            "inside_mesh": packing.inside_mesh}


def build_body(spec, key: str = "body") -> packing.BondedBody:
    """The BondedBody a mapping describes (module docstring); a BondedBody is returned as is.
    An unknown type or argument is refused naming ``key``."""
    if isinstance(spec, packing.BondedBody):
        return spec
    if not isinstance(spec, dict) or "type" not in spec:
        raise ConfigurationError(key, spec, "a granum.bonding.BondedBody or a mapping with a "
                                 f"type: one of {', '.join(BUILDERS)}")
    arguments = dict(spec)
    kind = arguments.pop("type")
    if kind not in BUILDERS:
        raise UnknownNameError(f"{key}.type", str(kind), BUILDERS)
    builder = BUILDERS[kind]
    accepted = inspect.signature(builder).parameters
    for name in arguments:
        if name not in accepted:
            raise ConfigurationError(f"{key}.{name}", arguments[name],
                                     f"an argument of {kind}: {', '.join(accepted)}")
    return builder(**arguments)
