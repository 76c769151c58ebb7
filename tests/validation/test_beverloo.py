"""Beverloo's law for a flat-bottomed hopper (Beverloo, Leniger & van de Velde 1961, Chem. Eng.
Sci. 15:260): W = C ρ_b √g (D₀ - k d)^{5/2} with C ≈ 0.55–0.65 and k ≈ 1.3–2.9.

The full sweep (four orifices of 6–18 bead diameters, examples/beverloo.py, ~20 min) is slow:
``make validate``. The default run only checks that the case builds and steps.
"""

import sys
from pathlib import Path

import pytest

from tests.mesh_kernel import needs_mesh_kernel

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
sys.path.insert(0, str(EXAMPLES))

import _common  # noqa: E402
import beverloo  # noqa: E402


@needs_mesh_kernel
def test_hopper_case_steps(tmp_path):
    args = _common.arguments("", ["--steps", "3", "--out", str(tmp_path)])
    out = beverloo.hopper_discharge.discharge(beverloo.ORIFICES[0], args)
    assert out["particles"] > 1000
    assert out["bulk_density"] > 0


@needs_mesh_kernel
@pytest.mark.slow
def test_beverloo_sweep(tmp_path):
    args = _common.arguments("", ["--out", str(tmp_path)])
    report, results, fit = beverloo.validate(args)
    print(report)
    for r in results:  # steady discharge: cumulative mass linear in time
        assert r["r_squared"] > 0.995
    assert 0.55 <= report["C"] <= 0.65
    assert 1.3 <= report["k"] <= 2.9
    assert 2.2 <= report["exponent"] <= 2.8
