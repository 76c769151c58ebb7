"""Bonds in case files: ``fixed``, ``bonds`` and ``bond_damping`` build what the Python calls
build, are refused with the key path when wrong, and are written back by simulation_to_case."""

import re

import numpy as np
import pytest

import granum as gr
from granum.case import CaseError, case_hash, simulation_to_case
from tests.io.test_bond_output import bonded_column

PARALLEL = {"type": "parallel", "normal_stiffness": 2e11, "shear_stiffness": 8e10,
            "tensile_strength": 1e6, "shear_strength": 1e6}
BEAM = {"type": "beam", "youngs_modulus": 1e9, "poisson_ratio": 0.3, "tensile_strength": 1e6,
        "shear_strength": 2e6, "strength_distribution": "normal", "strength_spread": 0.2}
#: what makes bonds: the bond arrays fixed when a bond is made (granum.bonding.BondSet)
MADE = ("pair", "stiffness", "damping", "radius", "strength", "state", "law")


def _assert_same_bonds(a, b):
    assert len(a.bonds) == len(b.bonds) > 0
    for name in MADE:
        assert np.array_equal(getattr(a.bonds, name), getattr(b.bonds, name)), name
    assert a.bonds.laws == b.bonds.laws
    assert a.bonds.mass_damping == b.bonds.mass_damping
    for name in ("inv_mass", "inv_inertia", "velocity", "angular_velocity"):  # held ones
        assert np.array_equal(getattr(a.particles, name), getattr(b.particles, name)), name


def _two_materials(**changes) -> dict:
    """The column of bonded_column with its top two layers of another material ("rind"), a
    law per material pair, the bottom held by ids and the top by a region."""
    case = bonded_column(**changes)
    case["materials"].append({"name": "rind", "density": 1500, "youngs_modulus": 5e7,
                              "poisson_ratio": 0.3})
    case["particles"] = [
        {"type": "lattice", "lower": [0.002, 0.002, 0.0], "upper": [0.010, 0.010, 0.0081],
         "spacing": 0.002, "radius": 1e-3, "material": "clay"},
        {"type": "lattice", "lower": [0.002, 0.002, 0.008], "upper": [0.010, 0.010, 0.0121],
         "spacing": 0.002, "radius": 1e-3, "material": "rind"}]
    case["fixed"] = [{"ids": [0, 1, 2, 3], "velocity": [[0, 0, 0.1]] * 4},
                     {"region": {"type": "cylinder", "base": [0.006, 0.006, 0.0105],
                                 "axis": [0, 0, 1], "radius": 0.01, "height": 0.002},
                      "angular_velocity": [0, 0, 1.0]}]
    case["bonds"] = [
        {"law": PARALLEL, "materials": "clay", "damping_ratio": 0.2},
        {"law": BEAM, "materials": ["rind", "clay"], "tolerance": 0.1, "seed": 9},
        {"law": {**PARALLEL, "radius_multiplier": 0.5},
         "region": {"type": "box", "lower": [0, 0, 0.0095], "upper": [0.012, 0.012, 0.012]}},
        {"law": BEAM, "pairs": [[64, 65]]}]
    return case


def test_a_case_builds_what_the_python_calls_build():
    case = _two_materials()
    sim = gr.Simulation.from_case(case)
    # the same in Python, in the case's order: particles, fixed, bonds
    py = gr.Simulation(domain=gr.Box((0, 0, 0), (0.012, 0.012, 0.02)), gravity=(0, 0, 0),
                       seed=3, threads=1)
    clay = py.add_material(gr.Material("clay", 2000, 5e7, 0.3))
    rind = py.add_material(gr.Material("rind", 1500, 5e7, 0.3))
    py.set_default_interaction(restitution=0.5, friction=0.5)
    py.fill_lattice((0.002, 0.002, 0.0), (0.010, 0.010, 0.0081), 0.002, 1e-3, clay)
    py.fill_lattice((0.002, 0.002, 0.008), (0.010, 0.010, 0.0121), 0.002, 1e-3, rind)
    py.fix_particles([0, 1, 2, 3], velocity=[[0, 0, 0.1]] * 4)
    z = py.particles.position[:, 2]
    top = py.particles.ids[(z >= 0.0105) & (z <= 0.0125)]
    py.fix_particles(top, angular_velocity=(0, 0, 1.0))
    parallel = gr.ParallelBond(2e11, 8e10, 1e6, 1e6)
    beam = gr.BeamBond(1e9, 0.3, 1e6, 2e6, strength_distribution="normal", strength_spread=0.2)
    py.add_bonds(parallel, materials=clay, damping_ratio=0.2)
    py.add_bonds(beam, materials=[rind, clay], tolerance=0.1, seed=9)
    py.add_bonds(gr.ParallelBond(2e11, 8e10, 1e6, 1e6, radius_multiplier=0.5),
                 particles=py.particles.ids[z >= 0.0095])
    py.add_bonds(beam, pairs=[[64, 65]])
    py.bonds.mass_damping = 50.0
    _assert_same_bonds(sim, py)
    assert len(top) == 16 and np.all(sim.particles.inv_mass[np.isin(sim.particles.ids, top)]
                                     == 0.0)
    # four calls, three laws: the two beam entries share theirs (BondSet keeps each law once)
    assert len(sim.bonds.laws) == 3 and np.all(np.bincount(sim.bonds.law) > 0)
    # the Python-built simulation written as a case builds it again
    _assert_same_bonds(gr.Simulation.from_case(simulation_to_case(py)), py)


def test_case_to_simulation_to_case_keeps_the_entries_as_given():
    case = _two_materials()
    sim = gr.Simulation.from_case(case)
    back = simulation_to_case(sim)
    assert back["bonds"][1] == {"law": {k: v for k, v in BEAM.items()},
                                "materials": ["rind", "clay"], "tolerance": 0.1, "seed": 9}
    assert back["fixed"][1]["region"]["type"] == "cylinder"  # the region, not its ids
    assert back["bond_damping"] == {"mass_damping": 50.0}
    again = gr.Simulation.from_case(back)
    _assert_same_bonds(sim, again)
    assert simulation_to_case(again) == back
    assert case_hash(back) == case_hash(case)


def test_bonds_are_physics_in_the_case_hash():
    case = bonded_column()
    softer = bonded_column()
    softer["bonds"][0]["law"]["normal_stiffness"] = 1e11
    undamped = bonded_column(bond_damping={"mass_damping": 0.0})
    unheld = bonded_column(fixed=[])
    hashes = {case_hash(c) for c in (case, softer, undamped, unheld)}
    assert len(hashes) == 4


@pytest.mark.parametrize("change, path, words", [
    ({"bonds": [{"law": {**PARALLEL, "normal_stiffness": -1.0}}]},
     "bonds[0].law.normal_stiffness", "> 0"),
    ({"bonds": [{"law": {**BEAM, "poisson_ratio": 0.5}}]}, "bonds[0].law.poisson_ratio", "0.5"),
    ({"bonds": [{"law": {**PARALLEL, "radius_multiplier": 1.5}}]},
     "bonds[0].law.radius_multiplier", "1"),
    ({"bonds": [{"law": {**PARALLEL, "strength_spread": 0.3}}]},
     "bonds[0].law.strength_spread", "constant"),
    ({"bonds": [{"law": {**PARALLEL, "type": "paralel"}}]}, "bonds[0].law.type",
     "did you mean 'parallel'"),
    ({"bonds": [{"law": {**PARALLEL, "normal_stifness": 1e11}}]},
     "bonds[0].law.normal_stifness", "normal_stiffness"),
    ({"bonds": [{"law": PARALLEL, "tolerance": -0.1}]}, "bonds[0].tolerance", "0"),
    ({"bonds": [{"law": PARALLEL, "damping_ratio": 1.0}]}, "bonds[0].damping_ratio", "1"),
    ({"bonds": [{"law": PARALLEL, "materials": ["clay", "mud"]}]}, "bonds[0].materials[1]",
     "name of a material"),
    ({"bonds": [{"law": PARALLEL, "materials": ["clay", "clay", "clay"]}]},
     "bonds[0].materials", "one material or two"),
    ({"bonds": [{"law": PARALLEL, "particles": [0, 1], "pairs": [[0, 1]]}]},
     "bonds[0].particles", "pairs, particles or region"),
    ({"bonds": [{"law": PARALLEL, "pairs": [[0, 1]], "materials": "clay"}]},
     "bonds[0].materials", "with pairs"),
    ({"bonds": [{"law": PARALLEL, "pairs": [[0, 50]]}]}, "bonds[0].pairs",
     "tolerance"),  # build stage: the API's own check
    ({"bonds": [{"law": PARALLEL, "pairs": [[0, 5000]]}]}, "bonds[0].pairs", "ids of"),
    ({"bonds": [{"law": PARALLEL, "region": {"type": "box", "lower": [0, 0, 0.015],
                                             "upper": [0.012, 0.012, 0.02]}}]},
     "bonds[0].region", "at least two"),
    ({"bonds": [{"law": PARALLEL, "region": {"type": "box", "lower": [0, 0, 0.015],
                                             "upper": [0.012, 0.012, 0.001]}}]},
     "bonds[0].region.upper", "lower"),
    ({"fixed": [{"velocity": [0, 0, 1]}]}, "fixed[0]", "exactly one of ids or region"),
    ({"fixed": [{"ids": [0], "velocity": [[0, 0, 1], [0, 0, 1]]}]}, "fixed[0].velocity",
     "(3,) or (1, 3)"),
    ({"fixed": [{"ids": [-1]}]}, "fixed[0].ids[0]", "0"),
    ({"fixed": [{"region": {"type": "box", "lower": [0, 0, 0.015],
                            "upper": [0.012, 0.012, 0.02]}}]}, "fixed[0].region",
     "no particle centre"),
    ({"bond_damping": {"mass_damping": -1.0}}, "bond_damping.mass_damping", "0"),
    ({"bond_damping": {"mass_damping": 1e8}}, "dt", "mass_damping"),  # γ dt < 2
])
def test_bad_bond_keys_are_refused_naming_the_key(change, path, words):
    with pytest.raises(CaseError) as raised:
        gr.Simulation.from_case(bonded_column(**change))
    assert raised.value.paths[0] == path, str(raised.value)
    assert words in str(raised.value)


def test_python_orders_a_case_cannot_repeat_are_refused():
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.012, 0.012, 0.02)), seed=3, threads=1)
    clay = sim.add_material(gr.Material("clay", 2000, 5e7, 0.3))
    sim.fill_lattice((0.002, 0.002, 0.0), (0.010, 0.010, 0.0041), 0.002, 1e-3, clay)
    sim.add_bonds(gr.ParallelBond(2e11, 8e10, 1e6, 1e6), damping_ratio=0.1)
    sim.fix_particles([0])
    with pytest.raises(CaseError, match="fix_particles after add_bonds with a damping_ratio"):
        simulation_to_case(sim)
    sim.add_particles([[0.006, 0.006, 0.01]], 1e-3, clay)
    with pytest.raises(CaseError, match="add_particles after add_bonds has no case-file form: "
                                        ".*searched among all particles"):
        simulation_to_case(sim)


def test_particles_added_after_bonds_of_given_particles_move_before_them():
    """Bonds of named particles, then a loose particle: the case adds it first and makes the
    same bonds; a fill after bonds is refused (the seeds follow the call order)."""
    def start():
        sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.012, 0.012, 0.02)), seed=3, threads=1)
        clay = sim.add_material(gr.Material("clay", 2000, 5e7, 0.3))
        sim.fill_lattice((0.002, 0.002, 0.0), (0.010, 0.010, 0.0041), 0.002, 1e-3, clay)
        law = gr.ParallelBond(2e11, 8e10, 1e6, 1e6, strength_distribution="weibull",
                              strength_spread=3.0)
        sim.add_bonds(law, particles=np.arange(20), seed=4)
        sim.fix_particles([0, 1])
        return sim, clay

    sim, clay = start()
    sim.add_particles([[0.006, 0.006, 0.01]], 1e-3, clay)
    case = simulation_to_case(sim)
    assert [e["type"] for e in case["particles"]] == ["lattice", "explicit"]
    _assert_same_bonds(gr.Simulation.from_case(case), sim)
    sim, clay = start()
    sim.fill_random((0.002, 0.002, 0.008), (0.010, 0.010, 0.016), 3, 1e-3, clay, seed=1)
    with pytest.raises(CaseError, match="fill_random after add_bonds .* one counter"):
        simulation_to_case(sim)


def _stem_case(**body):
    stem = {"type": "stem", "length": 0.01, "outer_diameter": 0.004, "sphere_radius": 5e-4,
            **body}
    return {"domain": {"lower": [-0.01, -0.01, -0.01], "upper": [0.03, 0.01, 0.01]},
            "gravity": [0, 0, 0],
            "materials": [{"name": "rind", "density": 1000, "youngs_modulus": 1e9,
                           "poisson_ratio": 0.3},
                          {"name": "pith", "density": 1000, "youngs_modulus": 1e7,
                           "poisson_ratio": 0.3}],
            "particles": [{"type": "bonded_body", "body": stem, "material": "rind",
                           "group_materials": ["rind", "pith"], "offset": [0.001, 0, 0]}],
            "bonds": [{"law": {"type": "beam", "youngs_modulus": 1e9, "poisson_ratio": 0.3,
                               "tensile_strength": 1e7, "shear_strength": 1e7},
                       "materials": "rind", "tolerance": 0.1}]}


def test_a_bonded_body_from_a_builder_is_a_particle_source_and_writes_back():
    from granum.bonding import RIND, stem

    sim = gr.Simulation.from_case(_stem_case())
    body = stem(length=0.01, outer_diameter=0.004, sphere_radius=5e-4)
    assert len(sim.particles) == len(body)  # every sphere of the stem, shifted by the offset
    # each group's spheres in one call, rind (label 0) first: ids follow that order
    expected = np.asarray(body.position) + [0.001, 0, 0]
    by_group = np.argsort(np.asarray(body.group), kind="stable")
    order = np.argsort(sim.particles.ids)
    assert np.allclose(sim.particles.position[order], expected[by_group])
    rind = sim.particles.material[order] == 0
    assert np.array_equal(rind, np.asarray(body.group)[by_group] == RIND)
    again = gr.Simulation.from_case(sim.to_case())
    assert np.array_equal(again.particles.position, sim.particles.position)
    assert np.array_equal(again.bonds.pair, sim.bonds.pair)


@pytest.mark.parametrize("body, key", [({"length": -1.0}, "particles[0].body.length"),
                                       ({"type": "stalk"}, "particles[0].body.type"),
                                       ({"lenght": 0.01}, "particles[0].body.lenght")])
def test_a_bonded_body_with_bad_arguments_is_refused_naming_the_key(body, key):
    with pytest.raises(CaseError, match=re.escape(key)):
        gr.Simulation.from_case(_stem_case(**body))
