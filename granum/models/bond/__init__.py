"""Bond laws of the bonded particle model (issue #11): each module holds one law, a validated
frozen parameter dataclass and a pure scalar Numba update (docs/bonds.md).

- :mod:`.parallel_bond`: Potyondy & Cundall (2004) parallel bond;
- :mod:`.beam_bond`: Timoshenko beam bond;
- :mod:`.strength`: the breakage test and the per-bond strength sampler.
"""

from .beam_bond import BeamBond, beam_bond_update, shear_coefficient
from .parallel_bond import ParallelBond, parallel_bond_update, section
from .strength import INTACT, SHEAR, TENSILE, breaks, sample_strengths

__all__ = ["BeamBond", "INTACT", "ParallelBond", "SHEAR", "TENSILE", "beam_bond_update",
           "breaks", "parallel_bond_update", "sample_strengths", "section", "shear_coefficient"]
