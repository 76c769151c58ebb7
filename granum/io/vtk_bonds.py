"""The bonds of the bonded particle model as VTK lines, one per bond between the centres of its
two spheres, as a .vtu per frame and a .pvd time series (``bonds.pvd`` + ``bonds/*.vtu``).

Cell fields, from the bond set's own arrays (granum.bonding.bond_set.BondSet: the loads the bond
pass stored at the last step, in Potyondy & Cundall's sign convention, docs/bonds.md):

- ``normal_force`` F_n (N, > 0 compression, < 0 tension), ``shear_force`` F_s (3, N),
  ``twisting_moment`` M_t (N·m), ``bending_moment`` M_b (3, N·m): what the bond exerts on the
  ``second`` sphere (the ``first`` feels the opposite);
- ``tensile_stress`` σ_max, ``shear_stress`` τ_max (Pa): the peak stresses at the bond's rim
  that the failure test compares with its strengths;
- ``intact`` 1 or 0 (ParaView: *Threshold* on ``intact`` between 1 and 1 hides the broken
  bonds), ``mode`` 0 intact, 1 broken in tension, 2 in shear;
- ``law``: the index of the bond's law in ``simulation.bonds.laws``;
- ``first``, ``second``: the particle ids; ``radius``: the bond radius R̄ (m).

A broken bond keeps its row (and the loads it held when it broke) until one of its spheres
leaves the simulation. Field data names the indices: ``mode:<name>`` (intact, tensile, shear)
and ``law:<index>_<type>`` per law (``law:0_parallel``), each holding its index.

A frame without bonds holds one ``vertex`` cell on the first point (the domain's lower corner if
there are no particles) with ``first = second = law = mode = -1``, ``intact = 0`` and zero loads,
and no line: meshio cannot read a grid without cells back (as granum.io.vtk_contacts). Count
bonds as the ``line`` cells.
"""

from __future__ import annotations

import numpy as np

from ..models.bond.strength import MODE_NAMES
from .frames import FrameSeriesWriter

#: mode names by the ``mode`` (``broken``) code of granum.models.bond.strength


def bond_cells(simulation) -> dict:
    """The cell fields of every bond (module docstring), in bond order."""
    bonds = simulation.bonds
    ids = simulation.particles.ids.astype(np.int64)
    state, stress = bonds.state, bonds.stress
    return {
        "normal_force": state[:, 0].copy(),
        "shear_force": state[:, 1:4].copy(),
        "twisting_moment": state[:, 4].copy(),
        "bending_moment": state[:, 5:8].copy(),
        "tensile_stress": stress[:, 0].copy(),
        "shear_stress": stress[:, 1].copy(),
        "intact": (bonds.broken == 0).astype(np.int64),
        "mode": bonds.broken.astype(np.int64),
        "law": bonds.law.astype(np.int64),
        "first": ids[bonds.pair[:, 0]],
        "second": ids[bonds.pair[:, 1]],
        "radius": bonds.radius.copy(),
    }


class BondVTK(FrameSeriesWriter):
    """Bonds as VTK lines with their forces, moments, peak stresses and state
    (``bonds.pvd`` + ``bonds/*.vtu``)."""

    type = "bonds_vtk"
    summary = ("the bonds as VTK lines between the sphere centres with their normal and shear "
               "force, twisting and bending moment, peak stresses, intact flag, failure mode, "
               "law, particle ids and radius, as a ParaView time series (bonds.pvd)")
    prefix = "bonds"

    def mesh(self, simulation):
        import meshio

        bonds = simulation.bonds
        points = np.ascontiguousarray(simulation.particles.position)
        field_data = {f"mode:{name}": np.array([k], dtype=np.int64)
                      for k, name in enumerate(MODE_NAMES)}
        field_data.update({f"law:{k}_{law.name}": np.array([k], dtype=np.int64)
                           for k, law in enumerate(bonds.laws)})
        if len(bonds) == 0:  # no bond: a marker cell (see the module docstring)
            if len(points) == 0:
                points = np.asarray(simulation.domain.lower, dtype=np.float64).reshape(1, 3)
            none = np.full(1, -1, dtype=np.int64)
            zero3 = np.zeros((1, 3))
            cells = {"normal_force": np.zeros(1), "shear_force": zero3,
                     "twisting_moment": np.zeros(1), "bending_moment": zero3,
                     "tensile_stress": np.zeros(1), "shear_stress": np.zeros(1),
                     "intact": np.zeros(1, dtype=np.int64), "mode": none, "law": none,
                     "first": none, "second": none, "radius": np.zeros(1)}
            return meshio.Mesh(points, [("vertex", np.zeros((1, 1), dtype=np.int64))],
                               cell_data={k: [v] for k, v in cells.items()},
                               field_data=field_data)
        cells = bond_cells(simulation)
        return meshio.Mesh(points, [("line", np.ascontiguousarray(bonds.pair, dtype=np.int64))],
                           cell_data={k: [v] for k, v in cells.items()}, field_data=field_data)
