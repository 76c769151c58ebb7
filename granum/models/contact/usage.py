"""Which interaction values a contact model reads: a value no law reads is refused, not ignored.

An interaction carries three values for its pair: ``restitution``, ``friction`` and
``rolling_friction``. Whether a law reads one depends on the law and on its parameters: Hertz
takes its damping from the restitution, Thornton–Ning dissipates by plastic yield and reads no
restitution, no law but a rolling law reads the rolling friction, and a linear spring given its
own ``damping`` no longer needs the restitution. A value set on an interaction that no law of
its contact model reads changes nothing, so a user who set it would believe a physics that is
not there (``rolling_friction: 0.05`` beside ``hertz + mindlin``, issue #16 item 2).

Such a value is refused (:func:`unused_values`, called by ``Simulation`` before a run and by the
case loader) rather than made to switch a law on: choosing a rolling law from the presence of a
value would change the physics of cases validated without it.

What a law reads is found by changing each value and seeing whether anything the engine takes
from the law for the pair changes (its pair-table values and its reach), so a new law needs no
declaration; :meth:`granum.models.contact.base.LawPart.ignores` lets a law say that a parameter
of its own switches a value off even though the value still reaches its table.
"""

from __future__ import annotations

import dataclasses
import math

from ...materials import Interaction, PairInput

INTERACTION_VALUES = ("restitution", "friction", "rolling_friction")

# where each value is read, for the message telling how to make it count
_READERS = {"restitution": "normal", "friction": "tangential", "rolling_friction": "rolling"}

# a largest radius for the reach (only whether it changes matters, not its size)
_PROBE_RADIUS = 1e-3


def _changed(value: float, name: str) -> float:
    """Another valid value of ``name``, different from ``value``."""
    if name == "restitution":
        return 0.3 if value != 0.3 else 0.7
    return value + 0.37


def _same(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(
        x == y or (isinstance(x, float) and isinstance(y, float) and math.isnan(x)
                   and math.isnan(y)) for x, y in ((a[k], b[k]) for k in a))


def _part_reads(part, pair: PairInput) -> set[str]:
    def seen(p):
        try:
            return {**part.values_for(p), "reach": part.reach(p, _PROBE_RADIUS)}
        except Exception:  # noqa: BLE001 - a value the law refuses: it reads it
            return None

    base = seen(pair)
    out = set()
    for name in INTERACTION_VALUES:
        other = dataclasses.replace(pair.interaction, **{
            name: _changed(getattr(pair.interaction, name), name)})
        moved = seen(PairInput(pair.first, pair.second, other))
        if base is None or moved is None or not _same(base, moved):
            out.add(name)
    return out - set(part.ignores())


def values_read(model, pair: PairInput) -> set[str]:
    """The interaction values (of :data:`INTERACTION_VALUES`) some law of ``model`` reads for
    ``pair``."""
    out: set[str] = set()
    for part in model.parts():
        out |= _part_reads(part, pair)
    return out


# values that ask for nothing: a friction or rolling friction of 0 says what a model without a
# tangential or rolling law does, so it is not refused there (a case written back from a
# simulation states it)
_NEUTRAL = {"friction": 0.0, "rolling_friction": 0.0}


def unused_values(model, pair: PairInput, given) -> list[str]:
    """The names in ``given`` (values set explicitly) that no law of ``model`` reads, less
    those set to a value that asks for nothing (friction or rolling friction 0)."""
    reads = values_read(model, pair)
    return [name for name in INTERACTION_VALUES if name in given and name not in reads
            and getattr(pair.interaction, name) != _NEUTRAL.get(name)]


_HOW = {
    "restitution": "a normal law that takes its damping from the restitution (hertz, jkr, eepa; "
                   "linear without its own damping; luding with unloading_ratio: null)",
    "friction": "a tangential law (contact: {tangential: mindlin}; one of {tangential})",
    "rolling_friction": "a rolling law (contact: {rolling: epsd}; one of {rolling})",
}


def how_to_use(name: str, model) -> str:
    """What to change so that ``name`` counts: a law that reads it, or leave it out."""
    from .base import known_laws

    law = _HOW[name].replace("{tangential}", ", ".join(known_laws("tangential"))).replace(
        "{rolling}", ", ".join(known_laws("rolling")))
    return (f"no law of the pair's contact model ({model.describe()}) reads {name}, so it would "
            f"have no effect: name {law}, or leave {name} out")


def unused_settings(materials, default: Interaction, interactions, contact):
    """``(key, value, allowed)`` of each interaction value set explicitly that no law reads.

    ``materials``: the :class:`granum.Material` list; ``default``: the default interaction;
    ``interactions``: ``(first index, second index, Interaction)`` in the order they were set
    (``interactions[i]`` of a case); ``contact``: the model of pairs whose interaction names
    none. Which values were set is each interaction's ``given``. A value of the default
    interaction counts as read when a pair taking it (an unlisted pair, or a listed pair that
    left the value out) reads it.
    """
    out = []
    listed = {}
    for index, (a, b, interaction) in enumerate(interactions):
        a, b = sorted((a, b))
        listed[(a, b)] = interaction
        model = interaction.contact or contact
        pair = PairInput(materials[a], materials[b], interaction)
        for name in unused_values(model, pair, interaction.given):
            out.append((f"interactions[{index}].{name}", getattr(interaction, name),
                        how_to_use(name, model)
                        + f" (the {materials[a].name}–{materials[b].name} pair)"))
    pending = {name for name in INTERACTION_VALUES if name in default.given
               and getattr(default, name) != _NEUTRAL.get(name)}
    n = len(materials)
    for a in range(n):
        for b in range(a, n):
            if not pending:
                return out
            interaction = listed.get((a, b), default)
            takes = pending - set(interaction.given) if (a, b) in listed else set(pending)
            if takes:
                model = interaction.contact or contact
                pending -= values_read(model, PairInput(materials[a], materials[b],
                                                        interaction)) & takes
    for name in INTERACTION_VALUES:
        if name in pending:
            out.append((f"default_interaction.{name}", getattr(default, name),
                        how_to_use(name, contact) + " (pairs not listed under interactions, "
                        "and listed pairs that leave it out, take it)"))
    return out
