"""What a run writes of its bonds besides the frames (granum.io.vtk_bonds): series columns,
summary.json entries and the list of breakages, ``bond_breaks.csv``.

A case has bonds when its simulation made any (``simulation.bonds`` knows a law: its bonds
may all have left with their spheres since, the columns stay); a case without them writes
none of this, so the outputs of sphere and clump cases are those they always were.

- series.csv gets ``broken_bonds`` (count, breakages so far) and ``bond_energy`` (J, the strain
  energy of the intact bonds, granum.bonding.BondSet.elastic_energy);
- summary.json gets ``bonds``: ``total`` (bonds in the simulation, intact or broken; a bond one
  of whose spheres an outlet deleted is no longer counted), ``intact`` and ``broken`` by mode
  (``tensile``, ``shear``: every breakage recorded, also of bonds dropped since);
- ``bond_breaks.csv``: one row per breakage in the order they happened, ``time`` (s), ``x``,
  ``y``, ``z`` (m, the bond centre where it broke), ``mode`` (``tensile`` or ``shear``),
  ``first``, ``second`` (the particle ids). The Runner rewrites it atomically from the bond
  set's records whenever it writes an output or a checkpoint and at the end of the run, so a
  resumed run (whose records come from the checkpoint) lists exactly the breakages up to where
  it is. Read it back with ``granum.open_run(folder).bond_breaks``.
"""

from __future__ import annotations

import csv
import io

import numpy as np

from ..models.bond.strength import MODE_NAMES
from . import atomic

FILE_NAME = "bond_breaks.csv"
COLUMNS = ("time", "x", "y", "z", "mode", "first", "second")
#: the failure modes by code (granum.models.bond.strength: 1 tensile, 2 shear)
MODES = {code: name for code, name in enumerate(MODE_NAMES) if code}


def has_bonds(simulation) -> bool:
    """Whether the simulation made bonds (see the module docstring)."""
    bonds = getattr(simulation, "bonds", None)
    return bonds is not None and (len(bonds) > 0 or len(bonds.laws) > 0)


def bond_figures(simulation) -> dict:
    """``broken_bonds`` and ``bond_energy`` for a series row; empty without bonds."""
    if not has_bonds(simulation):
        return {}
    bonds = simulation.bonds
    return {"broken_bonds": int(len(bonds.records["time"])),
            "bond_energy": float(bonds.elastic_energy())}


def summary_entries(simulation) -> dict:
    """``{"bonds": {...}}`` for summary.json (module docstring); empty without bonds."""
    if not has_bonds(simulation):
        return {}
    bonds = simulation.bonds
    mode = np.asarray(bonds.records["mode"])
    return {"bonds": {"total": len(bonds), "intact": int(np.count_nonzero(bonds.broken == 0)),
                      "broken": {name: int(np.count_nonzero(mode == code))
                                 for code, name in MODES.items()}}}


def breaks_text(simulation) -> str:
    """The content of ``bond_breaks.csv`` (floats written with repr: read back to the bit)."""
    records = simulation.bonds.records
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    for time, point, mode, ids in zip(records["time"].tolist(), records["point"].tolist(),
                                      records["mode"].tolist(), records["ids"].tolist(),
                                      strict=True):
        writer.writerow([repr(time), *(repr(x) for x in point), MODES.get(mode, str(mode)),
                         ids[0], ids[1]])
    return buffer.getvalue()


class BreaksFile:
    """``bond_breaks.csv`` of one run folder, rewritten when the records changed."""

    def __init__(self, directory):
        self.path = directory / FILE_NAME
        self.written = None

    def write(self, simulation, force: bool = False) -> None:
        if not has_bonds(simulation):
            return
        count = len(simulation.bonds.records["time"])
        if force or count != self.written or not self.path.exists():
            atomic.write_text(self.path, breaks_text(simulation))
            self.written = count


def read_breaks(path):
    """``bond_breaks.csv`` as a pandas DataFrame (columns as written, floats to the bit)."""
    import pandas

    exact = {} if int(pandas.__version__.split(".")[0]) >= 3 else {
        "float_precision": "round_trip"}
    return pandas.read_csv(path, dtype={"mode": str, "first": np.int64, "second": np.int64},
                           **exact)
