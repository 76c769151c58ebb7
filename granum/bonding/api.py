"""Making bonds from the Python API (``Simulation.add_bonds``): the checks a user's request
gets, then the bond set (granum.bonding.bond_set).

Particles are named by their stable ids (what ``add_particles`` returns), not by slot: slots
change whenever the engine sorts the particles.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConfigurationError, is_boolean, require_range
from ..models.bond.beam_bond import BeamBond
from ..models.bond.parallel_bond import ParallelBond
from .pairs import pair_gaps

BOND_LAWS = (ParallelBond, BeamBond)
#: default largest gap between bonded surfaces, as a fraction of the smaller radius
DEFAULT_TOLERANCE = 0.05


def add_bonds(sim, law, pairs=None, particles=None, materials=None,
              tolerance: float = DEFAULT_TOLERANCE, damping_ratio: float = 0.0,
              seed: int | None = None) -> np.ndarray:
    """Bonds with ``law`` between the particle ids ``pairs`` (P, 2), or, without pairs,
    between every two of the ids ``particles`` (default: all) whose surfaces are at most
    ``tolerance`` × the smaller radius apart (touching or overlapping spheres included).
    ``materials``: one material (both spheres of it) or two (one sphere of each, either way
    round), so that bonds across materials — a stalk's rind and pith — take a law of their
    own. Returns the new bonds' rows of ``sim.bonds``."""
    if not isinstance(law, BOND_LAWS):
        raise ConfigurationError("bond.law", type(law).__name__,
                                 "a bond law: granum.ParallelBond or granum.BeamBond")
    tolerance = require_range("bond.tolerance", tolerance, 0.0, np.inf, high_open=True,
                              unit="(a fraction of the smaller radius)")
    damping_ratio = require_range("bond.damping_ratio", damping_ratio, 0.0, 1.0,
                                  high_open=True, unit="(of critical damping)")
    state = sim.particles
    if pairs is None:
        from .pairs import bond_pairs

        slots = np.arange(len(state)) if particles is None else particle_slots(
            state, particles, "bond.particles")
        found = bond_pairs(state.position[slots], state.radius[slots], tolerance)
        slot_pairs = slots[np.asarray(found, dtype=np.int64).reshape(-1, 2)]
    else:
        if particles is not None or materials is not None:
            raise ConfigurationError("bond.pairs", "given with particles or materials",
                                     "pairs, or particles and materials to search, not both")
        slot_pairs = particle_slots(state, pairs, "bond.pairs").reshape(-1, 2)
        _check_pairs(state, slot_pairs, tolerance)
    if materials is not None:
        slot_pairs = slot_pairs[_of_materials(sim, slot_pairs, materials)]
    if slot_pairs.size == 0:
        raise ConfigurationError("bond.pairs", 0, "at least one pair of particles within "
                                 f"tolerance = {tolerance} of the smaller radius")
    clumped = np.flatnonzero((state.body[slot_pairs] >= 0).any(axis=1))
    if clumped.size:
        ids = state.ids[slot_pairs[clumped[0]]].tolist()
        raise ConfigurationError("bond.pairs", ids, "spheres that are their own body: a bond "
                                 "to a clump member is not supported")
    slot_pairs = np.sort(slot_pairs, axis=1)
    existing = {tuple(p) for p in state.ids[sim.bonds.pair].tolist()}
    again = [k for k, p in enumerate(state.ids[slot_pairs].tolist()) if tuple(p) in existing]
    if again:
        raise ConfigurationError("bond.pairs", state.ids[slot_pairs[again[0]]].tolist(),
                                 "pairs not bonded already")
    rng = np.random.default_rng(sim._next_seed(seed))
    rows = sim.bonds.add(law, slot_pairs, rng, damping_ratio)
    sim._prepared = False
    return rows


def _of_materials(sim, pairs: np.ndarray, materials) -> np.ndarray:
    """Which pairs join the material(s) named (module docstring of add_bonds)."""
    named = [materials] if isinstance(materials, str) or not isinstance(
        materials, (list, tuple)) else list(materials)
    if not 1 <= len(named) <= 2:
        raise ConfigurationError("bond.materials", materials, "one material or two")
    first, second = (sim._material_index(m) for m in (named * 2)[:2])
    kind = sim.particles.material[pairs]
    return (((kind[:, 0] == first) & (kind[:, 1] == second))
            | ((kind[:, 0] == second) & (kind[:, 1] == first)))


def particle_slots(state, ids, key: str) -> np.ndarray:
    """Slots of the particle ids ``ids`` (any shape), refusing unknown ids."""
    ids = np.asarray(ids)
    if ids.size and (ids.dtype.kind not in "iu" or is_boolean(ids.flat[0])):
        raise ConfigurationError(key, ids.tolist(), "whole-number particle ids")
    ids = ids.astype(np.int64)
    order = np.argsort(state.ids, kind="stable")
    where = np.searchsorted(state.ids[order], ids)
    where = np.minimum(where, max(len(order) - 1, 0))
    known = len(order) > 0 and state.ids[order][where] == ids
    if not np.all(known):
        missing = ids[~np.asarray(known, dtype=bool)] if len(order) else ids
        raise ConfigurationError(key, int(missing.flat[0]), "ids of particles in the simulation")
    return order[where]


def _check_pairs(state, pairs: np.ndarray, tolerance: float) -> None:
    """Refuse a pair of one particle twice over, or of spheres farther apart than the
    tolerance allows (granum.bonding.pairs.check_pairs does the same for a body's sphere
    indices; here the error names particle ids)."""
    same = np.flatnonzero(pairs[:, 0] == pairs[:, 1])
    if same.size:
        raise ConfigurationError(f"bond.pairs[{same[0]}]", state.ids[pairs[same[0]]].tolist(),
                                 "two different particles")
    ordered = np.sort(pairs, axis=1)
    if np.unique(ordered, axis=0).shape[0] != ordered.shape[0]:
        raise ConfigurationError("bond.pairs", "a pair listed twice", "each pair once")
    gap = pair_gaps(state.position, state.radius, pairs)
    allowed = tolerance * np.minimum(state.radius[pairs[:, 0]], state.radius[pairs[:, 1]])
    far = np.flatnonzero(gap > allowed)
    if far.size:
        k = int(far[0])
        raise ConfigurationError(
            f"bond.pairs[{k}]", state.ids[pairs[k]].tolist(),
            f"spheres at most tolerance = {tolerance} × the smaller radius apart "
            f"({allowed[k]:.4g} m); their surfaces are {gap[k]:.4g} m apart",
            "raise bond.tolerance or bond spheres that touch")
