"""Bond breakage and per-bond strengths.

:func:`breaks` is the failure test of PC 2004 section 2.2 (Potyondy & Cundall 2004, Int. J. Rock
Mech. Min. Sci. 41:1329): a bond fails in tension when σ_max ≥ σ̄_c, in shear when τ_max ≥ τ̄_c.

When both are exceeded in the same step, the mode whose strength is exceeded by the larger
ratio (σ_max/σ̄_c against τ_max/τ̄_c) wins: under a load that grows steadily over the step that
stress crossed its strength first, so it is the mode the bond failed in. A tie goes to tension,
the order in which PC 2004 (and PFC) test the two.

:func:`sample_strengths` draws per-bond strengths on the host (numpy), from a
:class:`numpy.random.Generator` or a seed, so a case is reproducible:

- ``"constant"``: every bond gets the mean;
- ``"normal"``: mean μ, standard deviation (coefficient of variation × μ), truncated at > 0 by
  redrawing the non-positive draws (PC 2004 give their bond strengths as mean ± std); μ and
  the std are those of the untruncated law: the truncation raises the mean by less than 0.1 %
  for a coefficient of variation up to 0.3 (3.3 σ), more for wider spreads;
- ``"weibull"``: modulus m and scale λ = μ / Γ(1 + 1/m), so the mean is μ (Weibull 1951);
  the standard deviation is λ √(Γ(1 + 2/m) − Γ(1 + 1/m)²).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ...errors import ConfigurationError, require_positive, require_range

INTACT, TENSILE, SHEAR = 0, 1, 2
#: the name of each state code (outputs: bond_breaks.csv, the VTK ``mode`` field data)
MODE_NAMES = ("intact", "tensile", "shear")
DISTRIBUTIONS = ("constant", "normal", "weibull")


@njit(cache=True)
def breaks(sigma_max, tau_max, tensile_strength, shear_strength):
    """0 intact, 1 broken in tension, 2 broken in shear (module docstring for the tie rule)."""
    tensile_ratio = sigma_max / tensile_strength
    shear_ratio = tau_max / shear_strength
    if tensile_ratio >= 1.0 and tensile_ratio >= shear_ratio:
        return 1
    if shear_ratio >= 1.0:
        return 2
    return 0


def check_spread(key: str, distribution: str, spread) -> float:
    """The spread as float, checked against its distribution (module docstring)."""
    if distribution == "constant":
        if spread not in (0, 0.0, None):
            raise ConfigurationError(key, spread, "0 (no spread) with the constant distribution",
                                     "choose strength_distribution 'normal' or 'weibull'")
        return 0.0
    unit = "(std/mean)" if distribution == "normal" else "(Weibull modulus m)"
    return require_positive(key, spread, unit)


def weibull_scale(mean: float, modulus: float) -> float:
    """λ of the Weibull law with modulus m whose mean is ``mean``: μ / Γ(1 + 1/m)."""
    return mean / math.gamma(1.0 + 1.0 / modulus)


def weibull_std(mean: float, modulus: float) -> float:
    """Standard deviation of the Weibull law of mean μ and modulus m."""
    scale = weibull_scale(mean, modulus)
    return scale * math.sqrt(math.gamma(1.0 + 2.0 / modulus)
                             - math.gamma(1.0 + 1.0 / modulus) ** 2)


def sample_strengths(mean: float, count: int, distribution: str = "constant",
                     spread: float = 0.0, rng=None) -> np.ndarray:
    """``count`` per-bond strengths (Pa) of mean ``mean`` (module docstring).

    ``rng`` is a :class:`numpy.random.Generator` or a seed (int); the same seed gives the same
    array. ``spread`` is the coefficient of variation (normal) or the Weibull modulus.
    """
    mean = require_positive("bond.strength", mean, "Pa")
    if distribution not in DISTRIBUTIONS:
        raise ConfigurationError("bond.strength_distribution", distribution,
                                 f"one of: {', '.join(DISTRIBUTIONS)}")
    spread = check_spread("bond.strength_spread", distribution, spread)
    if int(count) != count or count < 0:
        raise ConfigurationError("count", count, "a whole number >= 0")
    count = int(count)
    if distribution == "constant":
        return np.full(count, mean)
    generator = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    if distribution == "weibull":
        return weibull_scale(mean, spread) * generator.weibull(spread, count)
    values = generator.normal(mean, spread * mean, count)
    # truncation at > 0: redraw the non-positive ones until none is left
    bad = values <= 0.0
    while bad.any():
        values[bad] = generator.normal(mean, spread * mean, int(bad.sum()))
        bad = values <= 0.0
    return values


class BondStrengthParameters:
    """What every bond law's parameters share (a mixin of their frozen dataclasses): the mean
    tensile and shear strengths (Pa, > 0), the radius multiplier λ̄ in (0, 1] with
    R̄ = λ̄ min(R_A, R_B), and the strength distribution with its spread (module docstring)."""

    def _check_shared(self) -> None:
        """Validate the shared fields (called from the law's ``__post_init__``)."""
        where = self.where
        for key in ("tensile_strength", "shear_strength"):
            object.__setattr__(self, key, require_positive(f"{where}.{key}",
                                                           getattr(self, key), "Pa"))
        object.__setattr__(self, "radius_multiplier",
                           require_range(f"{where}.radius_multiplier", self.radius_multiplier,
                                         0.0, 1.0, low_open=True))
        if self.strength_distribution not in DISTRIBUTIONS:
            raise ConfigurationError(f"{where}.strength_distribution",
                                     self.strength_distribution,
                                     f"one of: {', '.join(DISTRIBUTIONS)}")
        object.__setattr__(self, "strength_spread",
                           check_spread(f"{where}.strength_spread", self.strength_distribution,
                                        self.strength_spread))

    def bond_radius(self, radius_a: float, radius_b: float) -> float:
        """R̄ = λ̄ min(R_A, R_B) (m)."""
        return self.radius_multiplier * min(radius_a, radius_b)
