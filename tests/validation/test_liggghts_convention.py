"""Mindlin's ``convention="liggghts"`` against LIGGGHTS-PUBLIC 3.8 on oblique impacts.

The reference, tests/validation/data/liggghts_oblique_impact.csv, holds the rebound velocity and
spin LIGGGHTS computed (``model hertz tangential history``, restitution damping, no gravity) for
a soft sphere (R = 5 mm, E = 10 MPa, ν = 0.3) hitting a stiff plane, and for two such spheres
hitting each other, at v_n = 1 m/s and v_t from 0.2 to 4 m/s; the input script and the script
that regenerates the file are in tests/validation/liggghts/. These tests read the stored file,
so they run without LIGGGHTS; ``test_reference_is_what_liggghts_computes`` reruns LIGGGHTS when
it is installed.

The same time step (1 µs, ~900 steps per contact), the same start (gap_steps of free flight)
and the same integrator (velocity Verlet, forces from the half-step velocities) are used in
both codes, so their time-discretisation errors are the same; what is left is round-off
(granum runs the set-up turned by a generic rotation, impact.FRAME, and sums in another
order). Tolerance: 1e-9 of the impact speed for velocities and of v/R for spins (measured:
≤ 1.5e-14, round-off), far below the 0.6–13 % by which granum's own convention differs and
below the effect of the lever arm alone (δ/2R ≈ 3 % at the deepest overlap;
test_each_convention_difference_is_needed).
"""

from __future__ import annotations

import math
import shutil

import numpy as np
import pytest

import granum as gr

from .impact import pair_impact, wall_impact
from .liggghts.make_reference import CASES, case_inputs, read_reference, run_case

TOL = 1e-9  # of the impact speed (velocities) and of speed / R (spins); see the docstring


def reference():
    return read_reference()


def case_id(row):
    return f"{'pair' if row['pair'] else 'plane'}-e{row['restitution']}-vt{row['vt']}"


def granum_impact(row, convention):
    """Atom 1's rebound velocity and spin in granum for one row of the reference."""
    material = gr.Material("bead", density=row["density"], youngs_modulus=row["youngs"],
                           poisson_ratio=row["poisson"])
    model = gr.ContactModel(normal=gr.Hertz(), tangential=gr.Mindlin(convention=convention))
    dt, radius, vt, vn = row["dt"], row["radius"], row["vt"], row["vn"]
    duration = (row["steps"] - row["gap_steps"]) * dt
    if not row["pair"]:
        v, w, _, _ = wall_impact(material, radius, [vt, 0.0, -vn],
                                 restitution=row["restitution"], friction=row["friction"],
                                 dt=dt, duration=duration, contact=model,
                                 gap_steps=row["gap_steps"])
        return v, w
    # as oblique_impact.in: the spheres start gap/2 from touching each, gap = vn dt (steps + 1/2)
    z0 = radius + 0.5 * vn * dt * (row["gap_steps"] + 0.5)
    v, w, _, _, _ = pair_impact([material, material], [radius, radius],
                                [[0.0, 0.0, z0], [0.0, 0.0, -z0]],
                                [[vt / 2, 0.0, -vn / 2], [-vt / 2, 0.0, vn / 2]],
                                restitution=row["restitution"], friction=row["friction"],
                                dt=dt, duration=row["steps"] * dt, contact=model)
    # symmetric collision: the lower sphere mirrors the upper one, both spin alike
    assert np.allclose(v[1], -v[0], rtol=0.0, atol=1e-12) and np.allclose(w[1], w[0], atol=1e-9)
    return v[0], w[0]


def liggghts_result(row):
    return (np.array([row["vx"], row["vy"], row["vz"]]),
            np.array([row["wx"], row["wy"], row["wz"]]))


@pytest.fixture(scope="module")
def runs():
    """{case id: (LIGGGHTS (v, ω), granum liggghts (v, ω), granum default (v, ω))}."""
    return {case_id(row): (liggghts_result(row), granum_impact(row, "liggghts"),
                           granum_impact(row, "granum"))
            for row in reference()}


def test_reference_covers_the_cases_of_the_script():
    rows = reference()
    assert [(r["pair"], r["restitution"], r["friction"], r["vt"], r["vn"]) for r in rows] \
        == [tuple(c) for c in CASES]


@pytest.mark.parametrize("row", reference(), ids=case_id)
def test_liggghts_convention_reproduces_liggghts(runs, row):
    (v_ref, w_ref), (v, w), _ = runs[case_id(row)]
    speed = math.hypot(row["vt"], row["vn"])
    assert np.abs(v - v_ref).max() <= TOL * speed
    assert np.abs(w - w_ref).max() <= TOL * speed / row["radius"]


def test_granum_convention_differs_from_liggghts_as_documented(runs):
    """granum's default differs in the cap, the normal force in it and the lever arm (the
    Mindlin module docstring, which quotes these figures): over these impacts the rebound spin
    moves by 1.8–13.4 % and the tangential velocity by 0.6–4.4 % (measured); on the plane the
    normal rebound is the same (the conventions differ only in the tangential force and its
    torque, and the plane's normal does not turn)."""
    for key, ((v_ref, w_ref), _, (v, w)) in runs.items():
        spin = abs(w[1] - w_ref[1]) / abs(w_ref[1])
        slip = abs(v[0] - v_ref[0]) / abs(v_ref[0])
        assert 0.015 < spin < 0.14, (key, spin)
        assert 0.005 < slip < 0.045, (key, slip)
        if key.startswith("plane"):
            assert v[2] == pytest.approx(v_ref[2], rel=1e-9), key


# slow: without the lever column the composer builds a kernel of its own (~50 s to compile on
# the 2-core development machine), only to show that the reference discriminates
@pytest.mark.slow
def test_each_convention_difference_is_needed(monkeypatch):
    """Without the lever arm r − δ/2 (the pair-table value the stepper reads) the LIGGGHTS
    convention no longer matches LIGGGHTS: the lever arm alone moves the rebound spin by
    0.7–2.4 % on these impacts (measured), 10⁷ times the tolerance. (The cap and |F_n| are checked
    on the force function in tests/models/contact/test_mindlin.py.)"""
    monkeypatch.setattr(gr.Mindlin, "lever_shortening", lambda self: 0.0)
    for row in reference():
        _, w_ref = liggghts_result(row)
        _, w = granum_impact(row, "liggghts")
        assert abs(w[1] - w_ref[1]) > 0.005 * abs(w_ref[1]), case_id(row)


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="LIGGGHTS is not installed")
def test_reference_is_what_liggghts_computes():
    """Rerun LIGGGHTS on two cases (one plane, one pair) and compare with the stored file
    (the same binary gives the same digits; another build may round differently: 1e-9)."""
    rows = {case_id(r): r for r in reference()}
    for case in (CASES[2], CASES[7]):
        inputs = case_inputs(case)
        row = rows[case_id(inputs)]
        result = run_case(inputs, shutil.which("liggghts"))
        for key in ("vx", "vy", "vz"):
            assert result[key] == pytest.approx(row[key], abs=1e-9 * inputs["vt"])
        for key in ("wx", "wy", "wz"):
            assert result[key] == pytest.approx(row[key],
                                                abs=1e-9 * inputs["vt"] / inputs["radius"])
