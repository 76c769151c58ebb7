"""Mindlin's two conventions on the scalar force function (the three differences the module
docstring lists: which force the Coulomb cap bounds, the normal force in the cap, the lever arm),
its parameter checks and its case-file form. The engine against LIGGGHTS itself:
tests/validation/test_liggghts_convention.py."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

import granum as gr
from granum import case as gc
from granum.materials import Interaction, Material, PairInput

from ...test_case import base_case

MATERIAL = Material("bead", density=2500.0, youngs_modulus=1e7, poisson_ratio=0.3)
PAIR = PairInput(MATERIAL, MATERIAL, Interaction(restitution=0.5, friction=0.3))
R_EFF, M_EFF, DT = 2.5e-3, 6.5e-4, 1e-6
OVERLAP = 1e-4
N = (0.0, 0.0, 1.0)


def tangential(convention, velocity, normal_force, spring=(0.0, 0.0, 0.0)):
    law = gr.Mindlin(convention=convention)
    values = law.values_for(PAIR)
    props = [values[law.column_name(p)] for p in law.properties]
    out = law.force_function().py_func(*N, *velocity, OVERLAP, normal_force, 0.0, 0.0,
                                       R_EFF, M_EFF, DT, *props, *spring)
    return np.array(out[:3]), np.array(out[3:])


def stiffness():
    return 8.0 * PAIR.shear_eff * math.sqrt(R_EFF * OVERLAP)


def dashpot():
    law = gr.Mindlin()
    scale = law.values_for(PAIR)[law.column_name("damping")]
    return scale * math.sqrt(M_EFF * math.sqrt(R_EFF * OVERLAP))


def test_granum_caps_spring_plus_dashpot_liggghts_the_spring_alone():
    # a sticking spring force at 80 % of μ F_n, plus a tangential velocity (along the spring)
    # whose dashpot force alone is 40 % of μ F_n: granum caps the sum at μ F_n, LIGGGHTS adds the
    # dashpot uncapped to the spring force, which stays below the cap
    fn = 1.0
    limit = PAIR.interaction.friction * fn
    spring = (0.8 * limit / stiffness(), 0.0, 0.0)
    velocity = (0.4 * limit / dashpot(), 0.0, 0.0)
    f_granum, _ = tangential("granum", velocity, fn, spring)
    f_liggghts, s_liggghts = tangential("liggghts", velocity, fn, spring)
    assert np.linalg.norm(f_granum) == pytest.approx(limit, rel=1e-12)
    stored = spring[0] + velocity[0] * DT
    assert stiffness() * stored < limit  # the spring alone sticks ...
    assert f_liggghts[0] == pytest.approx(-stiffness() * stored - dashpot() * velocity[0],
                                          rel=1e-12)
    assert np.linalg.norm(f_liggghts) > 1.15 * limit  # ... and the dashpot comes on top
    assert s_liggghts[0] == pytest.approx(stored, rel=1e-12)


def test_liggghts_drops_the_dashpot_while_sliding():
    fn = 1.0
    limit = PAIR.interaction.friction * fn
    spring = (-2.0 * limit / stiffness(), 0.0, 0.0)  # beyond the cap: slides
    f, s = tangential("liggghts", (0.5, 0.0, 0.0), fn, spring)
    # the spring force scaled onto the cap, pointing along the spring (no dashpot part), and the
    # spring reset to hold it
    assert f[0] == pytest.approx(limit, rel=1e-12) and f[1] == f[2] == 0.0
    assert s[0] == pytest.approx(-limit / stiffness(), rel=1e-12)


def test_cap_uses_max_fn_0_in_granum_and_abs_fn_in_liggghts():
    # net tension (the normal dashpot pulling at the end of an impact): no friction in granum,
    # μ |F_n| in LIGGGHTS (tangential_model_history.h: xmu * fabs(Fn))
    fn = -0.2
    spring = (-1e-3, 0.0, 0.0)
    f_granum, s_granum = tangential("granum", (0.0, 0.0, 0.0), fn, spring)
    f_liggghts, _ = tangential("liggghts", (0.0, 0.0, 0.0), fn, spring)
    assert np.all(f_granum == 0.0) and np.all(s_granum == 0.0)
    assert np.linalg.norm(f_liggghts) == pytest.approx(PAIR.interaction.friction * 0.2,
                                                        rel=1e-12)


def test_lever_arm_shortening_is_half_the_overlap_in_liggghts_only():
    assert gr.Mindlin().lever_shortening() == 0.0
    assert gr.Mindlin(convention="liggghts").lever_shortening() == 0.5
    model = gr.ContactModel(normal="hertz", tangential=gr.Mindlin(convention="liggghts"))
    assert model.lever_shortening() == 0.5
    assert gr.ContactModel(normal="hertz", tangential=None).lever_shortening() == 0.0


def test_unknown_convention_names_the_key_and_the_choices():
    with pytest.raises(gr.ConfigurationError,
                       match=r"contact\.tangential\.convention = 'edem'.*granum, liggghts"):
        gr.Mindlin(convention="edem")


def test_case_file_selects_the_convention_and_rejects_others():
    case = copy.deepcopy(base_case())
    case["contact"] = {"normal": "hertz", "tangential": {"type": "mindlin",
                                                         "convention": "liggghts"}}
    sim = gc.build_simulation(case)
    assert sim.contact.tangential == gr.Mindlin(convention="liggghts")
    assert sim.contact.to_dict()["tangential"] == {"type": "mindlin", "convention": "liggghts"}
    case["contact"]["tangential"]["convention"] = "edem"
    with pytest.raises(gc.CaseError) as caught:
        gc.validate_case(case)
    issues = {issue.path: issue.message for issue in caught.value.issues}
    assert "contact.tangential.convention" in issues
    assert "liggghts" in issues["contact.tangential.convention"]
