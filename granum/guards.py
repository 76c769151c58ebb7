"""What stops a run, and what is counted instead of lost (issue #17: nothing lost, nothing
silently wrong).

Policy
------
Stop (:class:`granum.errors.SimulationError`, naming particle ids, step, time and the likely
cause), detected in the compiled step (:mod:`granum.kernels.stepper`: ``chunk_bad`` columns,
and ``_first_too_fast`` when the lists are about to be rebuilt):

- a non-finite position, velocity or force (``STATUS_NAN``);
- a particle that drifts more than ``MAX_STEP_FRACTION`` (½) of its radius in one step
  (``STATUS_TOO_FAST``): contacts can then open and close between two steps unseen and walls
  be crossed; the cause is a dt too large for the particle's speed (a dt far above the Rayleigh
  step makes contacts explode, a particle started or thrown at hundreds of m/s outruns it).
  Such a drift always triggers a neighbour-list rebuild while the skin is below half the
  smallest radius (the default is 0.2 of it), and the check runs there, costing nothing per
  step; with a larger skin it comes at the rebuild that the particle forces within a few steps;
- a particle whose mesh contacts do not fit its contact list (``STATUS_MESH_FULL``,
  ``granum.walls.tables.MESH_CONTACT_CAPACITY``): their forces were applied, their history
  would be lost.

Count and warn, or stop (``Simulation(escape=...)``): a particle whose centre is outside the
domain and that no outlet takes (:func:`escaped`). With ``escape="remove"`` (default) it is
removed, counted in ``Simulation.statistics`` (``escaped``, ``escaped_ids``) and in
``summary.json``, and a :class:`EscapeWarning` names the ids and the wall each likely crossed;
with ``escape="stop"`` the run stops with the same message. The check runs on the host at every
neighbour-list rebuild and at the end of every compiled chunk: a particle flying away makes the
lists rebuild (it moves more than half the skin), so it is caught within a few steps.

Kinetic energy is not watched on its own: an energy blow-up raises particle speeds until the
step-displacement check (or the finiteness check) fires, and a threshold on energy jumps would
stop legitimate runs (a bed released from rest, a factory pouring in).

At start (``Simulation._prepare``): overlaps between particles and with walls (analytic and
mesh) beyond ``overlap_tolerance`` × radius are a :class:`granum.errors.GeometryError`
(:func:`start_wall_overlap_error`).
"""

from __future__ import annotations

import warnings

import numpy as np

from .errors import GeometryError, SimulationError
from .kernels import codes
from .kernels.stepper import BAD_MESH_FULL, MAX_STEP_FRACTION

ESCAPE_POLICIES = ("remove", "stop")
_KIND_NAMES = {codes.WALL_PLANE: "plane", codes.WALL_CYLINDER: "cylinder",
               codes.WALL_MESH: "mesh"}


class EscapeWarning(RuntimeWarning):
    """Particles left the domain and were removed (``Simulation(escape="remove")``)."""


def wall_name(simulation, w: int) -> str:
    """``walls[i] (kind 'label')``, as errors name a wall: its case-file entry
    (:meth:`granum.walls.base.Wall.key`) and kind."""
    wall = simulation.walls[w]
    kind = _KIND_NAMES.get(int(wall.kind), type(wall).__name__)
    label = getattr(wall, "label", None) or getattr(wall, "name", "")
    return f"{wall.key(w)} ({kind}{' ' + repr(label) if label and label != kind else ''})"


def _ids(simulation, indices, most: int = 10) -> str:
    ids = [int(simulation.particles.ids[i]) for i in indices[:most]]
    more = f" and {len(indices) - most} more" if len(indices) > most else ""
    return ", ".join(map(str, ids)) + more


def stop_error(simulation, status: int, i: int) -> SimulationError:
    """The error that stops a run on ``status`` (STATUS_TOO_FAST, STATUS_MESH_FULL) flagged
    for particle slot ``i``."""
    s = simulation.particles
    dt = simulation._dt
    where = f"at step {simulation.step} (t = {simulation.time:.6g} s)"
    if status == codes.STATUS_MESH_FULL:
        capacity = simulation._walls.contact_tri.shape[1]
        return SimulationError(
            f"particle id {int(s.ids[i])} {where} at {s.position[i].tolist()} touches "
            f"{_mesh_contact_count(simulation, i)} mesh features, and its contact list holds "
            f"{capacity} (granum.walls.tables.MESH_CONTACT_CAPACITY = {capacity}): the "
            f"tangential history of the others would be lost; raise "
            f"granum.walls.tables.MESH_CONTACT_CAPACITY (≤ 62) before preparing the "
            f"simulation, or coarsen the mesh there")
    speed = np.linalg.norm(s.velocity, axis=1)
    fast = np.flatnonzero(speed * dt > MAX_STEP_FRACTION * s.radius)
    if i not in fast:
        fast = np.concatenate([[i], fast])
    v = float(speed[i])
    r = float(s.radius[i])
    over = dt / simulation.rayleigh_time_step()
    ratio = f" ({over:.3g} × the Rayleigh time step)"
    rayleigh = ", a dt within the Rayleigh time step" if over > 1.0 else ""
    return SimulationError(
        f"{len(fast)} particle(s) move more than {MAX_STEP_FRACTION} × their radius in one step "
        f"{where}, ids {_ids(simulation, fast)}: id {int(s.ids[i])} at "
        f"{s.position[i].tolist()} moves at {v:.4g} m/s, |v| dt = {v * dt:.3g} m against "
        f"{MAX_STEP_FRACTION} × r = {MAX_STEP_FRACTION * r:.3g} m; dt = {dt:.3g} s{ratio} is "
        f"too large for this speed (contacts can be missed and walls crossed): use dt ≤ "
        f"{MAX_STEP_FRACTION * r / max(v, 1e-300):.3g} s for this speed{rayleigh}, or find "
        f"what accelerated the particle")


def _mesh_contact_count(simulation, i: int) -> int:
    """Mesh contacts particle slot i keeps now (the kernel's own gather and selection, on
    scratch of its own: nothing of the simulation changes)."""
    from .kernels.mesh import CANDIDATE_WIDTH, mesh_contacts

    t = simulation._walls
    s = simulation.particles
    room = max(int(t.list_start[i + 1] - t.list_start[i]), 1)
    kept, _ = mesh_contacts(
        s.position[i, 0], s.position[i, 1], s.position[i, 2], s.radius[i], s.material[i], i,
        simulation._pair_table, t.material, t.tri, t.tri_plane, t.tri_wall, t.list_start,
        t.list_tris, t.contact_tri, t.contact_normal, t.contact_history,
        np.zeros((room, CANDIDATE_WIDTH)), np.zeros((room, 4), dtype=np.int64),
        np.zeros((room, t.slots)))
    return int(kept)


def check_start_forces(simulation) -> None:
    """Raise if the force evaluation at start flagged a full mesh contact list."""
    flagged = simulation._chunk_bad[:, BAD_MESH_FULL]
    first = np.flatnonzero(flagged >= 0)
    if first.size:
        raise stop_error(simulation, codes.STATUS_MESH_FULL, int(flagged[first[0]]))


def escaped(simulation) -> np.ndarray:
    """Slots of the particles whose centre is outside the domain and that no outlet takes
    (an outlet's region may lie outside the domain: it deletes them at its next check)."""
    s = simulation.particles
    if len(s) == 0:
        return np.zeros(0, dtype=np.int64)
    outside = ~simulation.domain.contains(s.position)
    if not outside.any():
        return np.zeros(0, dtype=np.int64)
    for outlet in simulation._outlets:
        outside &= ~outlet.select(s.position)
    return np.flatnonzero(outside)


def _crossed(simulation, i: int) -> str:
    """The wall particle i most likely crossed: an analytic wall it is wholly behind (a plane)
    or outside (the inner surface of a cylinder); else a mesh wall or an open side."""
    s = simulation.particles
    x = s.position[i]
    r = float(s.radius[i])
    kind = simulation._wall_kind
    geometry = simulation._wall_geometry
    meshes = []
    for w in range(len(simulation.walls)):
        g = geometry[w]
        if kind[w] == codes.WALL_PLANE and (x - g[0:3]) @ g[3:6] <= -r:
            return f"through {wall_name(simulation, w)}"
        if kind[w] == codes.WALL_CYLINDER and g[9] > 0:
            along = (x - g[0:3]) @ g[3:6]
            rho = float(np.linalg.norm(x - g[0:3] - along * g[3:6]))
            if g[7] <= along <= g[8] and rho >= g[6] + r:
                return f"through {wall_name(simulation, w)}"
        if kind[w] == codes.WALL_MESH:
            meshes.append(w)
    if meshes:
        return ("through a mesh wall (" + ", ".join(wall_name(simulation, w) for w in meshes)
                + ") or a side of the domain no wall closes")
    return "through a side of the domain no wall closes"


def escape_message(simulation, indices) -> str:
    s = simulation.particles
    causes: dict[str, list[int]] = {}
    for i in indices:
        causes.setdefault(_crossed(simulation, int(i)), []).append(int(i))
    parts = [f"ids {_ids(simulation, np.asarray(v))} {k}" for k, v in causes.items()]
    fastest = max(float(np.linalg.norm(s.velocity[i])) for i in indices)
    return (f"{len(indices)} particle(s) left the domain {list(simulation.domain.lower)}–"
            f"{list(simulation.domain.upper)} by step {simulation.step} (t = "
            f"{simulation.time:.6g} s), no outlet takes them: {'; '.join(parts)} (fastest "
            f"{fastest:.4g} m/s)")


def handle_escapes(simulation) -> bool:
    """Remove (and count, and warn about) or stop on escaped particles; whether any were
    removed (the lists were then rebuilt by ``remove_particles``)."""
    indices = escaped(simulation)
    if indices.size == 0:
        return False
    message = escape_message(simulation, indices)
    if simulation.escape == "stop":
        raise SimulationError(message + "; escape='stop' (escape='remove' removes and counts "
                                        "them)")
    mask = np.zeros(len(simulation.particles), dtype=bool)
    mask[indices] = True
    removed = simulation.remove_particles(mask)
    stats = simulation._stats
    stats["escaped"] = stats.get("escaped", 0) + int(removed.size)
    stats["escaped_ids"] = list(stats.get("escaped_ids", [])) + [int(v) for v in removed]
    warnings.warn(message + "; removed and counted in statistics['escaped']", EscapeWarning,
                  stacklevel=4)
    return True


def start_wall_overlap_error(simulation, slot: int, wall: int, overlap: float,
                             count: int) -> GeometryError:
    s = simulation.particles
    r = float(s.radius[slot])
    return GeometryError(
        f"{count} particle(s) overlap a wall at start by more than overlap_tolerance = "
        f"{simulation.overlap_tolerance} of their radius, e.g. particle id {int(s.ids[slot])} "
        f"at {s.position[slot].tolist()} (radius {r:.4g} m) overlaps {wall_name(simulation, wall)}"
        f" by {overlap:.4g} m = {overlap / r:.3g} × its radius against "
        f"{simulation.overlap_tolerance * r:.4g} m allowed; move it off the wall or raise "
        f"overlap_tolerance (a sphere started deep in a wall is thrown out by the stored "
        f"elastic energy)")
