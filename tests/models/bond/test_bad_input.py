"""Bad bond parameters raise ConfigurationError naming the key and the allowed range."""

import pytest

from granum.errors import ConfigurationError
from granum.models.bond import BeamBond, ParallelBond, sample_strengths

PARALLEL = dict(normal_stiffness=1e11, shear_stiffness=4e10, tensile_strength=1e6,
                shear_strength=2e6)
BEAM = dict(youngs_modulus=1e8, poisson_ratio=0.3, tensile_strength=1e6, shear_strength=2e6)


@pytest.mark.parametrize("key, value, allowed", [
    ("normal_stiffness", 0.0, "> 0 in Pa/m"),
    ("shear_stiffness", -1.0, "> 0 in Pa/m"),
    ("normal_stiffness", True, "not a truth value"),
    ("tensile_strength", 0.0, "> 0 in Pa"),
    ("shear_strength", float("inf"), "> 0 in Pa"),
    ("radius_multiplier", 0.0, "(0.0, 1.0]"),
    ("radius_multiplier", 1.5, "(0.0, 1.0]"),
    ("strength_distribution", "gamma", "constant, normal, weibull"),
])
def test_parallel_bond_refuses(key, value, allowed):
    with pytest.raises(ConfigurationError) as caught:
        ParallelBond(**{**PARALLEL, key: value})
    assert caught.value.key == f"bond.{key}"
    assert allowed in caught.value.allowed


@pytest.mark.parametrize("key, value, allowed", [
    ("youngs_modulus", 0.0, "> 0 in Pa"),
    ("poisson_ratio", 0.5, "[0.0, 0.5)"),
    ("poisson_ratio", -0.1, "[0.0, 0.5)"),
    ("radius_multiplier", -0.2, "(0.0, 1.0]"),
    ("shear_strength", -3.0, "> 0 in Pa"),
])
def test_beam_bond_refuses(key, value, allowed):
    with pytest.raises(ConfigurationError) as caught:
        BeamBond(**{**BEAM, key: value})
    assert caught.value.key == f"bond.{key}"
    assert allowed in caught.value.allowed


def test_spread_must_fit_its_distribution():
    with pytest.raises(ConfigurationError) as caught:
        ParallelBond(**PARALLEL, strength_distribution="weibull", strength_spread=0.0)
    assert caught.value.key == "bond.strength_spread" and "Weibull modulus" in str(caught.value)
    with pytest.raises(ConfigurationError) as caught:
        BeamBond(**BEAM, strength_spread=0.2)  # a spread with the constant distribution
    assert caught.value.key == "bond.strength_spread"
    law = ParallelBond(**PARALLEL, strength_distribution="normal", strength_spread=0.2)
    assert law.strength_spread == 0.2


def test_sampler_refuses():
    with pytest.raises(ConfigurationError, match="bond.strength"):
        sample_strengths(0.0, 10)
    with pytest.raises(ConfigurationError, match="count"):
        sample_strengths(1e6, 2.5)
    with pytest.raises(ConfigurationError, match="constant, normal, weibull"):
        sample_strengths(1e6, 10, "lognormal", 0.1)


def test_beam_geometry_refused():
    law = BeamBond(**BEAM)
    with pytest.raises(ConfigurationError) as caught:
        law.stiffnesses(1e-3, 0.0)
    assert caught.value.key == "bond.length"
