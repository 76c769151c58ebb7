"""The contact network as VTK lines, one per contact, as a .vtu per frame and a .pvd time series:
particle pairs (a line between the two centres) and particle–wall contacts (a line from the
particle's centre to the contact point on the plane, cylinder or mesh triangle).

Cell fields (forces in N act on the ``first`` particle; the other particle or the wall feels the
opposite):

- ``normal_force``: the normal law's force plus any cohesion law's (> 0 pushes apart);
- ``tangential_force``: the tangential law's force vector (friction);
- ``force``: the total contact force vector, ``tangential_force - normal_force · normal``;
- ``normal``: unit vector from the first particle's centre towards the other one (the wall);
- ``overlap`` (m); ``first`` and ``second`` (particle ids; ``second = -1`` on a wall);
- ``wall``: the wall's index in ``simulation.walls`` (``-1`` for a particle pair);
- ``material_first``, ``material_second``: material indices (the wall's for a wall contact).

Field data names the indices, so ParaView and meshio show them: one array ``material:<name>``
per material holding its index, and one ``wall:<name>`` per wall holding its ``wall`` index
(``<name>`` its label, as in series.csv). meshio writes no string arrays to a .vtu, hence names
carried as array names.

A frame of a moment without contacts holds one ``vertex`` cell on the first point (the domain's
lower corner if there are no particles) with ``first = second = wall = -1`` and zero force and
overlap, and no line: meshio cannot read a grid without cells back (its VTU reader indexes the
first cell's type), and ParaView shows the marker as nothing more than a point. Count contacts
as the ``line`` cells.

The brief asks for .vtp (PolyData); meshio writes no PolyData, so the lines are ``line`` cells
of an unstructured grid (.vtu), which ParaView shows the same way (colour by ``normal_force``,
*Tube* filter for thickness).

Where the numbers come from. Contacts are the simulation's own lists — the neighbour list (half
list: each pair once), the particle–wall candidate list and each particle's kept mesh contacts
(granum.kernels.mesh) — so they are exactly the contacts the kernel computed, at the geometry
of the current positions and wall poses. Forces are recomputed here in Python by calling each
contact's laws, as the kernel's composed ``contact_force`` does (granum.models.contact.compose):
the normal law on the overlap, overlap rate, effective radius and mass and pair-table values
with its history, then the tangential law's function (``LawPart.force_function``: the one the
kernel was built with) on the tangential history the step left and a time step of 0, so the
stored spring is not advanced again: ``F_t = -k ξ - c v_t``, capped at μ F_n as in the kernel.
At rest this is the force the kernel applied; in motion it differs from it by the change of
velocity and overlap over one step (close, not bit-exact), as does the normal force of a law
with history (hysteresis), which is given the history the step left. About a few microseconds
per contact (a Python call per law and contact).
"""

from __future__ import annotations

import numpy as np

from ..kernels import codes
from ..kernels import mesh as mesh_kernels
from ..kernels.walls import wall_contact
from .figures import wall_label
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


def wall_contacts(simulation):
    """Particle–wall contacts in touch: ``(i, wall, overlap, normal (C, 3), point (C, 3),
    history (C, slots))`` — analytic walls from the particle–wall list, mesh walls from each
    particle's kept contacts (one per touching feature) at the triangles' current pose."""
    simulation.prepare()
    s = simulation.particles
    rows = []
    if simulation._wall_list is not None and len(simulation.walls):
        start, index, history = simulation._wall_list[0], simulation._wall_list[1], \
            simulation._wall_list[2]
        owner = np.repeat(np.arange(len(s), dtype=np.int64), np.diff(start))
        kind, geometry = simulation._wall_kind, simulation._wall_geometry
        for k in range(len(index)):  # a few per particle near a wall: a compiled call each
            i, w = int(owner[k]), int(index[k])
            x = s.position[i]
            overlap, nx, ny, nz, px, py, pz = wall_contact(kind, geometry, w, x[0], x[1], x[2],
                                                           s.radius[i])
            if overlap > 0.0:
                rows.append((i, w, overlap, (nx, ny, nz), (px, py, pz), history[k]))
    tables = simulation._walls
    if tables.has_mesh:
        tri, tri_wall = tables.tri, tables.tri_wall
        held = np.argwhere(tables.contact_tri >= 0)
        for i, q in held:
            t = int(tables.contact_tri[i, q])
            x = s.position[i]
            px, py, pz, _ = mesh_kernels._closest_on(tri, t, x[0], x[1], x[2])
            offset = np.array([px, py, pz]) - x
            distance = float(np.linalg.norm(offset))
            overlap = float(s.radius[i]) - distance
            if overlap > 0.0 and distance > 0.0:
                rows.append((int(i), int(tri_wall[t]), overlap, offset / distance,
                             (px, py, pz), tables.contact_history[i, q]))
    if not rows:
        slots = simulation._layout.history_slots
        return (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0), np.zeros((0, 3)),
                np.zeros((0, 3)), np.zeros((0, slots)))
    i, w, overlap, normal, point, history = zip(*rows, strict=True)
    return (np.array(i, dtype=np.int64), np.array(w, dtype=np.int64), np.array(overlap),
            np.array(normal, dtype=float), np.array(point, dtype=float), np.array(history))


def _laws_of(simulation, a: int, b: int):
    """The contact model of material pair (a, b) and its parts' history slots (normal,
    tangential, cohesion), in the order the composer gives them (normal, tangential, rolling,
    cohesion)."""
    model = simulation.interaction(a, b).contact or simulation.contact
    slots, slot = {}, 0
    for kind in ("normal", "tangential", "rolling", "cohesion"):
        part = getattr(model, kind)
        if part is None:
            continue
        slots[kind] = slice(slot, slot + len(part.history))
        slot += len(part.history)
    return model, slots


def _properties(simulation, part, a: int, b: int) -> list[float]:
    table, columns = simulation._pair_table, simulation._layout.columns
    return [float(table[a, b, columns[part.column_name(p)]]) for p in part.properties]


def contact_forces(simulation, mat_a, mat_b, overlap, normal, velocity, radius_eff, mass_eff,
                   history):
    """Normal force (C,) and tangential force (C, 3) of each contact from its laws (see the
    module docstring). ``normal`` points from the first body to the second, ``velocity`` is the
    first's velocity relative to the second at the contact point."""
    rate = np.einsum("ij,ij->i", velocity, normal)
    tangential_velocity = velocity - rate[:, None] * normal
    fn = np.zeros(len(overlap))
    ft = np.zeros((len(overlap), 3))
    for a, b in {(int(x), int(y)) for x, y in zip(mat_a, mat_b, strict=True)}:
        model, slots = _laws_of(simulation, a, b)
        normal_law, tangential, cohesion = model.normal, model.tangential, model.cohesion
        normal_props = _properties(simulation, normal_law, a, b)
        force_n = normal_law.force_function()
        if tangential is not None:
            tangential_props = _properties(simulation, tangential, a, b)
            force_t = tangential.force_function()
        if cohesion is not None:
            cohesion_props = _properties(simulation, cohesion, a, b)
            force_c = cohesion.force_function()
        rows = np.flatnonzero((mat_a == a) & (mat_b == b))
        # Python floats for the compiled law calls (numpy scalars cost a conversion each)
        hn = history[rows][:, slots["normal"]].tolist()
        ht = history[rows][:, slots["tangential"]].tolist() if tangential is not None else None
        hc = history[rows][:, slots["cohesion"]].tolist() if cohesion is not None else None
        columns = zip(overlap[rows].tolist(), rate[rows].tolist(), radius_eff[rows].tolist(),
                      mass_eff[rows].tolist(), normal[rows].tolist(),
                      tangential_velocity[rows].tolist(), strict=True)
        normal_out = []
        tangential_out = []
        for q, (d, v_n, r, m, n, v) in enumerate(columns):
            f, k, damping = force_n(d, v_n, r, m, *normal_props, *hn[q])[:3]
            if tangential is not None:
                # dt = 0: the spring the step left is not advanced again
                tangential_out.append(force_t(n[0], n[1], n[2], v[0], v[1], v[2], d, f, k,
                                              damping, r, m, 0.0, *tangential_props,
                                              *ht[q])[:3])
            if cohesion is not None:
                f += force_c(d, v_n, r, m, 0.0, *cohesion_props, *hc[q])[0]
            normal_out.append(f)
        fn[rows] = normal_out
        if tangential is not None and rows.size:
            ft[rows] = tangential_out
    return fn, ft


def _levers(simulation, radius, overlap, mat_a, mat_b):
    """Lever arms r - λ δ from a centre to the contact point (λ the pair's lever shortening,
    codes.PAIR_LEVER_COLUMN, as the kernel uses them)."""
    return radius - simulation._pair_table[mat_a, mat_b, codes.PAIR_LEVER_COLUMN] * overlap


def normal_forces(simulation, first, second, overlap, slots) -> np.ndarray:
    """Normal force (N) of each particle-pair contact from its pair's normal law (and cohesion
    law)."""
    return _pair_loads(simulation, first, second, overlap, slots)[0]


def _pair_loads(simulation, first, second, overlap, slots):
    """(normal_force, tangential_force, normal) of particle-pair contacts."""
    s = simulation.particles
    history = simulation._nlist[2][slots]
    n = s.position[second] - s.position[first]
    n /= np.linalg.norm(n, axis=1)[:, None]
    mat_i, mat_j = s.material[first], s.material[second]
    li = _levers(simulation, s.radius[first], overlap, mat_i, mat_j)
    lj = _levers(simulation, s.radius[second], overlap, mat_i, mat_j)
    spin = li[:, None] * s.angular_velocity[first] + lj[:, None] * s.angular_velocity[second]
    velocity = s.velocity[first] - s.velocity[second] + np.cross(spin, n)
    ri, rj = s.radius[first], s.radius[second]
    mi, mj = s.mass[first], s.mass[second]
    fn, ft = contact_forces(simulation, mat_i, mat_j, overlap, n, velocity, ri * rj / (ri + rj),
                            mi * mj / (mi + mj), history)
    return fn, ft, n


def _wall_loads(simulation, i, w, overlap, n, point, history):
    """(normal_force, tangential_force) of particle–wall contacts: the wall's velocity at the
    contact point is v_w + ω_w × (p - centre), and a wall has infinite mass and radius
    (m* = m_i, R* = r_i), as in the kernel."""
    s = simulation.particles
    motion = simulation._walls.motion
    mat_i = s.material[i]
    mat_w = simulation._wall_material[w]
    li = _levers(simulation, s.radius[i], overlap, mat_i, mat_w)
    wall_velocity = motion[w, 0:3] + np.cross(motion[w, 3:6], point - motion[w, 6:9])
    velocity = s.velocity[i] + np.cross(li[:, None] * s.angular_velocity[i], n) - wall_velocity
    return contact_forces(simulation, mat_i, mat_w, overlap, n, velocity, s.radius[i],
                          s.mass[i], history)


class ContactVTK(FrameSeriesWriter):
    """Contact network lines with normal, tangential and total force, particle pairs and
    particle–wall contacts (``contacts.pvd`` + ``contacts/*.vtu``)."""

    type = "contacts_vtk"
    summary = ("the contact network as VTK lines (particle pairs and particle–wall contacts) "
               "with the normal, tangential and total force vectors, wall and material names, "
               "as a ParaView time series (contacts.pvd)")
    prefix = "contacts"

    def mesh(self, simulation):
        import meshio

        first, second, overlap, slots = contact_pairs(simulation)
        fn, ft, normal = _pair_loads(simulation, first, second, overlap, slots)
        wi, ww, w_overlap, w_normal, w_point, w_history = wall_contacts(simulation)
        w_fn, w_ft = _wall_loads(simulation, wi, ww, w_overlap, w_normal, w_point, w_history)
        s = simulation.particles
        points = np.ascontiguousarray(s.position)
        field_data = {f"material:{m.name}": np.array([k], dtype=np.int64)
                      for k, m in enumerate(simulation.materials)}
        field_data.update({f"wall:{wall_label(k, wall)}": np.array([k], dtype=np.int64)
                           for k, wall in enumerate(simulation.walls)})
        count = first.size + wi.size
        if count == 0:  # no contact: a marker cell (see the module docstring)
            if len(points) == 0:
                points = np.asarray(simulation.domain.lower, dtype=np.float64).reshape(1, 3)
            none = np.full(1, -1, dtype=np.int64)
            zero3 = np.zeros((1, 3))
            cells = {"normal_force": np.zeros(1), "tangential_force": zero3, "force": zero3,
                     "normal": zero3, "overlap": np.zeros(1), "first": none,
                     "second": none, "wall": none, "material_first": none,
                     "material_second": none}
            return meshio.Mesh(points, [("vertex", np.zeros((1, 1), dtype=np.int64))],
                               cell_data={k: [v] for k, v in cells.items()},
                               field_data=field_data)
        points = np.vstack([points, w_point]) if wi.size else points
        lines = np.vstack([np.stack([first, second], axis=1),
                           np.stack([wi, len(s) + np.arange(wi.size)], axis=1)])
        normal_force = np.concatenate([fn, w_fn])
        directions = np.vstack([normal, w_normal])
        tangential = np.vstack([ft, w_ft])
        ids = s.ids.astype(np.int64)
        cells = {
            "normal_force": normal_force,
            "tangential_force": tangential,
            "force": tangential - normal_force[:, None] * directions,
            "normal": directions,
            "overlap": np.concatenate([overlap, w_overlap]),
            "first": np.concatenate([ids[first], ids[wi]]),
            "second": np.concatenate([ids[second], np.full(wi.size, -1, dtype=np.int64)]),
            "wall": np.concatenate([np.full(first.size, -1, dtype=np.int64), ww]),
            "material_first": np.concatenate([s.material[first], s.material[wi]]).astype(
                np.int64),
            "material_second": np.concatenate(
                [s.material[second], simulation._wall_material[ww]]).astype(np.int64),
        }
        return meshio.Mesh(points, [("line", lines)],
                           cell_data={k: [v] for k, v in cells.items()}, field_data=field_data)
