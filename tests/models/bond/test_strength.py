"""Breakage test and per-bond strength sampler."""

import math

import numpy as np
import pytest

from granum.models.bond import INTACT, SHEAR, TENSILE, breaks, parallel_bond_update, section
from granum.models.bond.strength import sample_strengths, weibull_std

TENSILE_STRENGTH = 2.0e6  # Pa
SHEAR_STRENGTH = 3.0e6  # Pa
BOND_RADIUS = 1.0e-3


def test_breakage_modes():
    assert breaks(1.0e6, 1.0e6, TENSILE_STRENGTH, SHEAR_STRENGTH) == INTACT
    assert breaks(2.5e6, 1.0e6, TENSILE_STRENGTH, SHEAR_STRENGTH) == TENSILE
    assert breaks(1.0e6, 3.5e6, TENSILE_STRENGTH, SHEAR_STRENGTH) == SHEAR
    # both exceeded: the larger ratio wins (it crossed first under a steady load)
    assert breaks(2.2e6, 4.5e6, TENSILE_STRENGTH, SHEAR_STRENGTH) == SHEAR  # 1.1 < 1.5
    assert breaks(3.0e6, 3.3e6, TENSILE_STRENGTH, SHEAR_STRENGTH) == TENSILE  # 1.5 > 1.1
    # a tie goes to tension (PC 2004's order)
    assert breaks(3.0e6, 4.5e6, TENSILE_STRENGTH, SHEAR_STRENGTH) == TENSILE
    # a compressive σ never breaks the bond in tension
    assert breaks(-1.0e9, 0.0, TENSILE_STRENGTH, SHEAR_STRENGTH) == INTACT


def peak_stresses(state):
    out = parallel_bond_update(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e-6, 1e11,
                               4e10, BOND_RADIUS, *state, 1.0, 0.0, 0.0)
    return out[11], out[12]


def test_break_loads_in_tension_and_bending_are_strength_times_section():
    area, inertia, polar = section(BOND_RADIUS)
    # the bond holds just below σ̄_c A in pure tension and breaks at it, to round-off
    # (one division: σ is within an ulp or two of σ̄_c; the 1e-12 step clears that)
    for factor, mode in ((1.0 - 1e-12, INTACT), (1.0, TENSILE)):
        sigma, tau = peak_stresses((-TENSILE_STRENGTH * area * factor,) + (0.0,) * 7)
        assert breaks(sigma, tau, TENSILE_STRENGTH, SHEAR_STRENGTH) == mode
    # pure bending: the break moment is σ̄_c I / R̄
    for factor, mode in ((1.0 - 1e-12, INTACT), (1.0 + 1e-12, TENSILE)):
        moment = TENSILE_STRENGTH * inertia / BOND_RADIUS * factor
        sigma, tau = peak_stresses((0.0,) * 5 + (0.0, moment, 0.0))
        assert breaks(sigma, tau, TENSILE_STRENGTH, SHEAR_STRENGTH) == mode
    # pure shear force and pure twist: τ̄_c A and τ̄_c J / R̄
    for state in (((0.0, 0.0, SHEAR_STRENGTH * area * (1 + 1e-12), 0.0) + (0.0,) * 4),
                  ((0.0,) * 4 + (SHEAR_STRENGTH * polar / BOND_RADIUS * (1 + 1e-12),)
                   + (0.0,) * 3)):
        sigma, tau = peak_stresses(state)
        assert breaks(sigma, tau, TENSILE_STRENGTH, SHEAR_STRENGTH) == SHEAR


def test_constant_strengths():
    values = sample_strengths(1.5e6, 10)
    assert values.shape == (10,) and (values == 1.5e6).all()


SAMPLES = 200_000
SEED = 20261217


def test_weibull_mean_and_spread_match_theory():
    mean, modulus = 2.0e6, 5.0
    values = sample_strengths(mean, SAMPLES, "weibull", modulus, rng=SEED)
    std = weibull_std(mean, modulus)  # 0.229 × mean for m = 5
    assert std / mean == pytest.approx(0.2291, abs=1e-4)
    # mean: five standard errors σ/√n (a false failure once in ~1.7 million seeds)
    assert abs(values.mean() - mean) < 5.0 * std / math.sqrt(SAMPLES)
    # spread: the standard error of a sample std is σ √((β₂ − 1)/(4n)), β₂ the kurtosis
    # (2.8 for m = 5; bounded by 4 here); five of them
    assert abs(values.std(ddof=1) - std) < 5.0 * std * math.sqrt(3.0 / (4.0 * SAMPLES))
    assert (values > 0.0).all()


def test_normal_strengths_truncated_above_zero():
    mean, variation = 1.0e6, 0.1
    values = sample_strengths(mean, SAMPLES, "normal", variation, rng=SEED)
    # at 10 % spread the truncation (10 σ below the mean) changes nothing measurable:
    # mean and std within five standard errors (normal kurtosis β₂ = 3)
    assert abs(values.mean() - mean) < 5.0 * variation * mean / math.sqrt(SAMPLES)
    assert abs(values.std(ddof=1) - variation * mean) < 5.0 * variation * mean / math.sqrt(
        2.0 * SAMPLES)
    # at 80 % spread, 11 % of the plain draws would be ≤ 0: all are redrawn
    wide = sample_strengths(mean, 10_000, "normal", 0.8, rng=SEED)
    assert (wide > 0.0).all()


def test_sampler_is_reproducible():
    first = sample_strengths(1e6, 1000, "weibull", 3.0, rng=7)
    again = sample_strengths(1e6, 1000, "weibull", 3.0, rng=np.random.default_rng(7))
    other = sample_strengths(1e6, 1000, "weibull", 3.0, rng=8)
    assert np.array_equal(first, again)
    assert not np.array_equal(first, other)
    normal = sample_strengths(1e6, 1000, "normal", 0.8, rng=7)
    assert np.array_equal(normal, sample_strengths(1e6, 1000, "normal", 0.8, rng=7))
