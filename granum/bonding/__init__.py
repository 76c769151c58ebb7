"""Bonded bodies of the bonded particle model (issue #11): sphere packings, generators of
stems, sheets and soil aggregates, and the pairs of spheres to bond (docs/bonded-bodies.md).

- :mod:`.pairs`: ``bond_pairs`` (the pairs within a relative gap) and ``check_pairs``;
- :mod:`.packing`: ``BondedBody`` and the packings of a box or a closed mesh;
- :mod:`.generators`: ``stem``, ``sheet``, ``aggregate``, ``aggregate_from_mesh``.
"""

from .generators import PITH, RIND, aggregate, aggregate_from_mesh, sheet, stem
from .packing import (
                      PACKINGS,
                      BondedBody,
                      gapped,
                      hexagonal_close,
                      inside_mesh,
                      random_dense,
                      simple_cubic,
)
from .pairs import bond_pairs, check_pairs, pair_gaps

__all__ = ["BondedBody", "PACKINGS", "PITH", "RIND", "aggregate", "aggregate_from_mesh",
           "bond_pairs", "check_pairs", "gapped", "hexagonal_close", "inside_mesh", "pair_gaps",
           "random_dense", "sheet", "simple_cubic", "stem"]
