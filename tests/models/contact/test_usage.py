"""A value set on an interaction that no law reads is refused (issue #16 item 2)."""

import pytest

import granum as gr
from granum.errors import ConfigurationError
from granum.materials import Interaction, Material, PairInput
from granum.models.contact.base import _REGISTRY
from granum.models.contact.usage import values_read

# Each law's equations, read from its module docstring and force function (not from the code
# under test): which interaction values enter them with these parameters.
OPTIONS = {("normal", "linear"): {"stiffness": 1e3}, ("normal", "luding"):
           {"loading_stiffness": 1e3}, ("normal", "kuwabara_kono"): {"dissipative_constant": 1e-5}}
READS = {
    ("normal", "hertz"): {"restitution"},          # damping from e (Tsuji et al. 1992)
    ("normal", "linear"): {"restitution"},         # c from β(e)
    ("normal", "jkr"): {"restitution"},            # β(e) × damping_scale
    ("normal", "eepa"): {"restitution"},           # β(e) × damping_scale
    ("normal", "luding"): set(),                   # unloading_ratio 5 given: k̂2 = 5 k1, no e
    ("normal", "kuwabara_kono"): set(),            # dissipative constant instead of e
    ("normal", "thornton_ning"): set(),            # plastic yield dissipates, no e
    ("tangential", "mindlin"): {"friction", "restitution"},   # Coulomb cap, β(e) damping
    ("tangential", "linear"): {"friction", "restitution"},
    ("rolling", "constant_torque"): {"rolling_friction"},
    ("rolling", "epsd"): {"rolling_friction"},
    ("cohesion", "linear_cohesion"): set(),
    ("cohesion", "liquid_bridge"): set(),
    ("cohesion", "van_der_waals"): set(),
}
MATERIAL = Material("bean", 1200.0, 2.6e7, 0.25)
PAIR = PairInput(MATERIAL, MATERIAL, Interaction(0.6, 0.45, 0.05))


def _model(kind, name, **options):
    part = _REGISTRY[kind][name](**{**OPTIONS.get((kind, name), {}), **options})
    if kind == "normal":
        return gr.ContactModel(normal=part, tangential=None)
    # beside a normal law that reads none of the values
    return gr.ContactModel(**{"normal": "thornton_ning", "tangential": None, kind: part})


@pytest.mark.parametrize("kind, name", sorted(READS))
def test_each_law_reads_the_values_its_equations_use(kind, name):
    assert values_read(_model(kind, name), PAIR) == READS[(kind, name)]


def test_every_registered_law_is_in_the_table():
    assert {(k, n) for k, laws in _REGISTRY.items() for n in laws} == set(READS)


@pytest.mark.parametrize("kind, name, options", [
    ("normal", "linear", {"damping": 0.1}), ("normal", "luding", {"unloading_ratio": None}),
    ("normal", "jkr", {"damping_scale": 0.0}), ("normal", "eepa", {"damping_scale": 0.0})])
def test_a_parameter_switches_the_restitution_on_or_off(kind, name, options):
    reads = values_read(_model(kind, name, **options), PAIR)
    assert ("restitution" in reads) == (READS[(kind, name)] == set())


def _sim(contact, **interaction):
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.05, 0.05, 0.05)), contact=contact)
    bean = sim.add_material(MATERIAL)
    sim.set_interaction(bean, bean, **interaction)
    sim.add_particles([[0.01, 0.01, 0.01], [0.03, 0.03, 0.03]], 3e-3, bean)
    return sim


def test_rolling_friction_without_a_rolling_law_is_refused_before_a_run():
    sim = _sim(gr.ContactModel("hertz", "mindlin"), restitution=0.6, friction=0.45,
               rolling_friction=0.05)
    with pytest.raises(ConfigurationError) as error:
        sim.validate()
    assert error.value.key == "interactions[0].rolling_friction"
    text = str(error.value)
    assert "rolling: epsd" in text and "constant_torque, epsd" in text and "leave" in text


def test_the_same_pair_with_a_rolling_law_or_no_rolling_friction_passes():
    _sim(gr.ContactModel("hertz", "mindlin", rolling="epsd"), rolling_friction=0.05).validate()
    _sim(gr.ContactModel("hertz", "mindlin"), friction=0.3, rolling_friction=0.0).validate()


def test_friction_without_a_tangential_law_and_a_default_nobody_reads_are_refused():
    with pytest.raises(ConfigurationError, match=r"interactions\[0\]\.friction"):
        _sim(gr.ContactModel("hertz", None), friction=0.3).validate()
    sim = _sim(gr.ContactModel("hertz", "mindlin"), friction=0.3)
    sim.set_default_interaction(rolling_friction=0.1)
    with pytest.raises(ConfigurationError, match=r"default_interaction\.rolling_friction"):
        sim.validate()


# law parameters that another parameter's value leaves unread (the force functions show which)
@pytest.mark.parametrize("law, options, key", [
    (gr.EPSDRolling, {"plastic_damping": 1.0}, "contact.rolling.plastic_damping"),
    (gr.EEPA, {"adhesion_stiffness": 10.0, "surface_energy": 0.1},
     "contact.normal.surface_energy"),
    (gr.LiquidBridge, {"min_separation": 1e-6}, "contact.cohesion.min_separation"),
    (gr.LinearTangential, {"stiffness": 1e3, "stiffness_ratio": 0.5},
     "contact.tangential.stiffness_ratio"),
])
def test_a_law_parameter_another_one_leaves_unread_is_refused(law, options, key):
    with pytest.raises(ConfigurationError) as error:
        law(**options)
    assert error.value.key == key
    # each is accepted once the parameter that reads it is there, or alone
    first = dict(list(options.items())[:1])
    fixes = {gr.EPSDRolling: {"damping_ratio": 0.3}, gr.LiquidBridge: {"viscosity": 1e-3}}
    law(**{**options, **fixes.get(law, {})}) if law in fixes else law(**first)


def test_a_lattice_seed_with_nothing_random_is_refused():
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.05, 0.05, 0.05)))
    bean = sim.add_material(MATERIAL)
    with pytest.raises(ConfigurationError, match="lattice.seed"):
        sim.fill_lattice((0.005,) * 3, (0.045,) * 3, 0.008, 3e-3, bean, seed=4)
    assert len(sim.fill_lattice((0.005,) * 3, (0.045,) * 3, 0.008, 3e-3, bean, jitter=0.2,
                                seed=4)) > 0
