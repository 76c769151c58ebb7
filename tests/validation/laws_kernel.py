"""One compiled kernel for every engine test of the rolling, adhesion and cohesion laws.

Each distinct combination of contact models compiles a kernel (loaded from the disk cache
afterwards). Cold, a one-model kernel takes about 30 s here; this seven-model one took 5–9 min
(2026-12: 5.3 min inside a suite run, 9.5 min alone) while the laws were copied into the pair
loop's IR at each of their three call sites, and is still the longest single item of a cold
`make test` (tests/conftest.py starts it first). The kernel's source depends on the
*structure* of the models (which laws, in which order), not on their parameters, which live in
the pair table. So these tests build their simulations through :func:`simulation`: a fixed list of
materials ("slots"), each with a model of a fixed structure whose parameters the test chooses,
and share a single kernel of seven models instead of compiling seven.

Slot ``s`` uses its model for the pairs (s, s) and (s, FLOOR); every other pair uses the
``type_a`` model (the simulation's default). Particles go in ``materials[slot]``; walls must
use :data:`FLOOR`.
"""

from __future__ import annotations

import granum as gr

FLOOR = gr.Material("floor", 7800.0, float("inf"), 0.3)

SLOTS = {
    "type_a": lambda: gr.ContactModel(normal="hertz", tangential="mindlin",
                                      rolling="constant_torque"),
    "epsd": lambda: gr.ContactModel(normal="hertz", tangential="mindlin",
                                    rolling=gr.EPSDRolling()),
    "thornton_ning": lambda: gr.ContactModel(normal=gr.ThorntonNing(), tangential="mindlin"),
    "soil": lambda: gr.HystereticCohesiveSoil(energy_density=0.0, loading_stiffness=1e3,
                                              unloading_ratio=2.0),
    "jkr": lambda: gr.ContactModel(normal=gr.JKR(), tangential="mindlin"),
    "bridge": lambda: gr.ContactModel(normal="hertz", tangential="mindlin",
                                      cohesion=gr.LiquidBridge(bridge_volume=1e-18)),
    "vdw": lambda: gr.ContactModel(normal="hertz", tangential="mindlin",
                                   cohesion=gr.VanDerWaals()),
}


def structure(model: gr.ContactModel) -> str:
    return model.describe()


def simulation(domain: gr.Box, *, models=None, materials=None, interactions=None,
               gravity=(0.0, 0.0, 0.0), **options):
    """(Simulation, {slot: Material}). ``models``/``materials``/``interactions`` override a
    slot's ContactModel (same laws, other parameters), its particle material and its
    interaction values (restitution, friction, rolling_friction)."""
    models = dict(models or {})
    chosen = {}
    for slot, factory in SLOTS.items():
        default = factory()
        model = models.pop(slot, default)
        if structure(model) != structure(default):
            raise ValueError(f"slot {slot!r} takes {structure(default)}, not {structure(model)}")
        chosen[slot] = model
    if models:
        raise ValueError(f"unknown slots {sorted(models)}; known: {sorted(SLOTS)}")
    options.setdefault("threads", 1)
    sim = gr.Simulation(domain=domain, gravity=gravity, contact=chosen["type_a"], **options)
    sim.add_material(FLOOR)
    mats = {}
    for slot in SLOTS:
        given = (materials or {}).get(slot)
        mats[slot] = sim.add_material(given if given is not None else
                                      gr.Material(slot, 2500.0, 1e7, 0.3))
    for slot in SLOTS:
        values = (interactions or {}).get(slot, {})
        sim.set_interaction(mats[slot], mats[slot], contact=chosen[slot], **values)
        sim.set_interaction(mats[slot], FLOOR, contact=chosen[slot], **values)
    return sim, mats
