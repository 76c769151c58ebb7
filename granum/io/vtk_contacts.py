"""The contact network as VTK lines: one line per particle pair in contact, between the two
centres, with the normal force, as a .vtu per frame and a .pvd time series.

A frame of a moment without contacts holds one ``vertex`` cell on the first point (the domain's
lower corner if there are no particles) with ``first = second = -1`` and zero force and
overlap, and no line: meshio cannot read a grid without cells back (its VTU reader indexes the
first cell's type), and ParaView shows the marker as nothing more than a point. Count contacts
as the ``line`` cells.

The brief asks for .vtp (PolyData); meshio writes no PolyData, so the lines are ``line`` cells
of an unstructured grid (.vtu), which ParaView shows the same way (colour by ``normal_force``,
*Tube* filter for thickness). Cell fields: ``normal_force`` (N, the normal law's force: elastic +
damping), ``overlap`` (m), ``first`` and ``second`` (particle ids).

Pairs come from the simulation's own neighbour list, so they are exactly the contacts the kernel
computed. The normal force is recomputed here, in Python, by calling each pair's normal law on
its overlap, overlap rate, effective radius and mass and pair-table values (about a microsecond
per contact); a normal law with history (hysteresis) is given the history the step left, so its
force is that of one further evaluation — close, not bit-exact.
"""

from __future__ import annotations

import numpy as np

from .frames import FrameSeriesWriter


def contact_pairs(simulation):
    """``(i, j, overlap, k)`` slots of particle pairs in contact, ``k`` their neighbour-list
    positions (half list: each pair once)."""
    simulation.prepare()
    row_start, neighbors = simulation._nlist[0], simulation._nlist[1]
    s = simulation.particles
    first = np.repeat(np.arange(len(s), dtype=np.int64), np.diff(row_start))
    second = np.asarray(neighbors, dtype=np.int64)
    distance = np.linalg.norm(s.position[second] - s.position[first], axis=1)
    overlap = s.radius[first] + s.radius[second] - distance
    hit = np.flatnonzero((overlap > 0.0) & (distance > 0.0))
    return first[hit], second[hit], overlap[hit], hit


def normal_forces(simulation, first, second, overlap, slots) -> np.ndarray:
    """Normal force (N) of each contact from its pair's normal law."""
    s = simulation.particles
    history = simulation._nlist[2]
    table = simulation._pair_table
    columns = simulation._layout.columns
    n = s.position[second] - s.position[first]
    n /= np.linalg.norm(n, axis=1)[:, None]
    rate = np.einsum("ij,ij->i", s.velocity[first] - s.velocity[second], n)
    r_eff = s.radius[first] * s.radius[second] / (s.radius[first] + s.radius[second])
    m_eff = s.mass[first] * s.mass[second] / (s.mass[first] + s.mass[second])
    out = np.zeros(len(first))
    mat_i = s.material[first]
    mat_j = s.material[second]
    for a, b in {(int(x), int(y)) for x, y in zip(mat_i, mat_j, strict=True)}:
        law = (simulation.interaction(a, b).contact or simulation.contact).normal
        props = [float(table[a, b, columns[law.column_name(p)]]) for p in law.properties]
        nh = len(law.history)
        force = law.force
        for c in np.flatnonzero((mat_i == a) & (mat_j == b)):
            result = force(float(overlap[c]), float(rate[c]), float(r_eff[c]), float(m_eff[c]),
                           *props, *[float(h) for h in history[slots[c], :nh]])
            out[c] = result[0]
    return out


class ContactVTK(FrameSeriesWriter):
    """Contact network lines with normal force (``contacts.pvd`` + ``contacts/*.vtu``)."""

    type = "contacts_vtk"
    summary = ("the particle contact network as VTK lines with the normal force, as a ParaView "
               "time series (contacts.pvd)")
    prefix = "contacts"

    def mesh(self, simulation):
        import meshio

        first, second, overlap, slots = contact_pairs(simulation)
        force = normal_forces(simulation, first, second, overlap, slots)
        s = simulation.particles
        points = np.ascontiguousarray(s.position)
        if first.size == 0:  # no contact: a marker cell (see the module docstring)
            if len(points) == 0:
                points = np.asarray(simulation.domain.lower, dtype=np.float64).reshape(1, 3)
            none = np.full(1, -1, dtype=s.ids.dtype)
            return meshio.Mesh(points, [("vertex", np.zeros((1, 1), dtype=np.int64))],
                               cell_data={"normal_force": [np.zeros(1)],
                                          "overlap": [np.zeros(1)], "first": [none],
                                          "second": [none.copy()]})
        return meshio.Mesh(points, [("line", np.stack([first, second], axis=1))],
                           cell_data={"normal_force": [force], "overlap": [overlap],
                                      "first": [s.ids[first]], "second": [s.ids[second]]})
