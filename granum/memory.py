"""The memory a run will hold, estimated before anything is allocated, and the machine's.

A case asking for 10⁹ particles (or a lattice fill of a 100 m cube) used to end in a bare
``MemoryError`` from numpy after minutes of work, or push the machine into swap. Fills, factories
and ``granum info`` now estimate first (:func:`run_bytes`) and refuse a count whose run would
not fit in the memory available now (:func:`available_bytes`), naming both figures.

The estimate counts the arrays a run keeps (``granum.state.ParticleState``, the per-thread force
buffers, the half neighbour list with its contact history, the particle–wall lists) for a dense
bed: about 7 neighbours per particle in the half list (a random close packing has a coordination
number near 6–7 counting both halves, plus the skin's candidates), each wall near a third of
the particles.
"""

from __future__ import annotations

import os

from .errors import ConfigurationError

#: per particle: position, velocity, angular velocity, force, torque (5 × 3 float64), radius,
#: mass, inverse mass, inertia, inverse inertia (5), material and id (2 × int64), and the
#: position at the last neighbour-list build (3)
PARTICLE_BYTES = (5 * 3 + 5 + 2 + 3) * 8
NEIGHBORS_PER_PARTICLE = 7.0


def run_bytes(particles: int, threads: int = 1, history_slots: int = 1, walls: int = 0,
              neighbors_per_particle: float = NEIGHBORS_PER_PARTICLE) -> dict:
    """Bytes a run of ``particles`` spheres holds, by part, and their ``total``."""
    n = float(particles)
    slots = max(1, int(history_slots))
    state = n * PARTICLE_BYTES
    buffers = 2.0 * threads * n * 3 * 8  # force and torque per thread chunk
    pairs = n * neighbors_per_particle
    neighbor_list = (n + 1) * 8 + pairs * (8 + slots * 8 + 1)  # index, history, touching flag
    wall_contacts = n * max(walls, 0) / 3.0 * (8 + slots * 8)
    total = state + buffers + neighbor_list + wall_contacts
    return {"particles": state, "thread_buffers": buffers, "neighbor_list": neighbor_list,
            "wall_contacts": wall_contacts, "total": total}


def available_bytes() -> int | None:
    """Memory available for a new run now: ``MemAvailable`` of /proc/meminfo (Linux: free
    memory plus the page cache the kernel can reclaim), else free physical pages × page size
    (``os.sysconf``); None where neither is known."""
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def size_text(count: float) -> str:
    """``count`` bytes as ``1.23 GB`` (decimal units)."""
    for unit in ("B", "kB", "MB", "GB", "TB", "PB"):
        if count < 1000 or unit == "PB":
            return f"{count:.3g} {unit}"
        count /= 1000.0
    return f"{count:.3g} PB"  # pragma: no cover


def refusal(particles: int, estimate: dict, limit: int) -> str:
    """What a key that asks for too many particles is allowed (the ``allowed`` text)."""
    per_particle = estimate["total"] / max(particles, 1)
    return (f"a particle count whose run fits in memory: {particles:.4g} particles need about "
            f"{size_text(estimate['total'])} (estimate, {size_text(per_particle)} per particle) "
            f"but {size_text(limit)} are available, room for about "
            f"{int(limit // max(per_particle, 1.0)):.3g}")


def require_fits(key: str, particles: int, threads: int = 1, history_slots: int = 1,
                 walls: int = 0, available: int | None = None, value=None) -> dict:
    """The estimate of :func:`run_bytes`; raises :class:`ConfigurationError` naming ``key``
    (and its ``value``, default the count), the estimate and the memory available when it
    exceeds what is available."""
    estimate = run_bytes(particles, threads, history_slots, walls)
    limit = available_bytes() if available is None else available
    if limit is not None and estimate["total"] > limit:
        raise ConfigurationError(key, particles if value is None else value,
                                 refusal(particles, estimate, limit))
    return estimate
