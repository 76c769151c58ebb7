"""The same battery for every registered law part (the habit of MercuryDPM's contact-law tests,
shared/DESIGN.md): Newton's third law, objectivity under a rotation of the whole contact, zero
force at opening for laws that act only in contact, and continuity at opening (δ = 0) for laws
that act apart, while the contact holds.

Each law is driven through a load–unload path (approach from apart for laws that act apart) the
way the composed kernel calls it (``models/contact/compose.py``): parts that do not act apart
are called only for δ > 0 and their history is zeroed otherwise. The pure-Python version of each
force function is called, so no kernel is compiled here. A law registered later needs an entry in
EXAMPLES only if it cannot be built with its defaults.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from granum.materials import Interaction, Material, PairInput
from granum.models.contact.base import KINDS, known_laws, law_class

# parameters for laws that cannot be built with their defaults, or whose defaults would not show
# their adhesive or plastic branches on the test path
EXAMPLES = {
    ("normal", "linear"): {"stiffness": 2e4},
    ("normal", "kuwabara_kono"): {"dissipative_constant": 1e-5},
    ("normal", "jkr"): {"work_of_adhesion": 0.2},
    ("normal", "thornton_ning"): {"yield_pressure": 2e5, "work_of_adhesion": 0.2},
    ("normal", "luding"): {"loading_stiffness": 2e4, "adhesion_ratio": 0.5,
                           "plasticity_depth": 0.002, "viscous_damping_ratio": 0.2},
    ("normal", "eepa"): {"pull_off_force": 1e-4, "surface_energy": 0.5},
    ("rolling", "epsd"): {"damping_ratio": 0.3},
    ("cohesion", "linear_cohesion"): {"energy_density": 1e5},
    ("cohesion", "liquid_bridge"): {"bridge_volume": 1e-12, "contact_angle": 10.0,
                                    "viscosity": 1e-3},
    ("cohesion", "van_der_waals"): {"hamaker": 1e-19},
}
# the force at δ → 0⁺ of a contact law whose model has a jump at opening (default 0)
OPENING_FORCE = {("normal", "eepa"): -1e-4}

MATERIAL = Material("battery", density=2500.0, youngs_modulus=1e7, poisson_ratio=0.3)
PAIR = PairInput(MATERIAL, MATERIAL, Interaction(restitution=0.5, friction=0.4,
                                                 rolling_friction=0.1))
RADIUS = 2e-3                      # both spheres: R* = 1 mm
R_EFF = 0.5 * RADIUS
M_EFF = 0.5 * MATERIAL.density * 4.0 / 3.0 * math.pi * RADIUS ** 3
DT = 1e-6
PEAK = 2e-5                        # largest overlap on the path (m)
E_EFF = PAIR.youngs_eff


def all_laws():
    return [(kind, name) for kind in KINDS for name in known_laws(kind)]


def build(kind, name):
    cls = law_class(kind, name)
    try:
        return cls(**EXAMPLES.get((kind, name), {}))
    except Exception as error:  # a law added by someone else without an example
        pytest.skip(f"{kind} law {name!r} needs parameters: add it to EXAMPLES ({error})")


def properties(part):
    values = part.values_for(PAIR)
    return [values[part.column_name(p)] for p in part.properties]


def normal_inputs(overlap):
    """Normal force, stiffness, damping offered to tangential and rolling laws (Hertz)."""
    if overlap <= 0.0:
        return 0.0, 0.0, 0.0
    stiffness = 2.0 * E_EFF * math.sqrt(R_EFF * overlap)
    return 2.0 / 3.0 * stiffness * overlap, stiffness, 0.1 * math.sqrt(stiffness * M_EFF)


class Driver:
    """Calls one part like the kernel does and returns the force (N) and torque (N·m) on i."""

    def __init__(self, part):
        self.part = part
        self.function = part.force_function().py_func
        self.props = properties(part)
        self.history = [0.0] * len(part.history)

    def copy(self):
        other = Driver.__new__(Driver)
        other.part, other.function, other.props = self.part, self.function, self.props
        other.history = list(self.history)
        return other

    def __call__(self, overlap, rate, n, v, w):
        part = self.part
        if not part.acts_apart and overlap <= 0.0:
            self.history = [0.0] * len(part.history)
            return np.zeros(3), np.zeros(3)
        kind = part.kind
        if kind == "normal":
            out = self.function(overlap, rate, R_EFF, M_EFF, *self.props, *self.history)
            force, torque, rest = -out[0] * n, np.zeros(3), out[3:]
        elif kind == "cohesion":
            out = self.function(overlap, rate, R_EFF, M_EFF, DT, *self.props, *self.history)
            out = out if isinstance(out, tuple) else (out,)     # no history: a bare float
            force, torque, rest = -out[0] * n, np.zeros(3), out[1:]
        elif kind == "tangential":
            fn, kn, cn = normal_inputs(overlap)
            vt = v - (v @ n) * n
            out = self.function(*n, *vt, overlap, fn, kn, cn, R_EFF, M_EFF, DT, *self.props,
                                *self.history)
            force, torque, rest = np.array(out[:3]), np.zeros(3), out[3:]
        else:
            fn, kn, _ = normal_inputs(overlap)
            out = self.function(*n, *w, overlap, fn, kn, R_EFF, M_EFF, DT, *self.props,
                                *self.history)
            force, torque, rest = np.zeros(3), np.array(out[:3]), out[3:]
        self.history = [float(h) for h in rest]
        return force, torque


def path(part):
    """Overlaps of a load–unload cycle, with approach from apart for laws that act apart."""
    apart = 0.5 * part.reach(PAIR, RADIUS) if part.acts_apart else 0.2 * PEAK
    apart = max(apart, 0.05 * PEAK) if part.acts_apart else apart
    up = np.linspace(-apart, PEAK, 40)
    down = np.linspace(PEAK, -2.0 * apart, 60)[1:]
    return np.concatenate([up, down])


N0 = np.array([1.0, 2.0, 2.0]) / 3.0
V0 = np.array([0.02, -0.03, 0.04])       # relative velocity at the contact (any direction)
W0 = np.array([3.0, 1.0, -2.0])          # ω_i - ω_j
IDENTITY = np.eye(3)


def drive(part, n=N0, v=V0, w=W0, sign=1.0, rotation=IDENTITY):
    """Forces and torques along the path; ``sign`` = -1 evaluates the pair seen from j."""
    driver = Driver(part)
    overlaps = path(part)
    out = []
    for k, overlap in enumerate(overlaps):
        rate = (overlaps[k] - overlaps[k - 1]) / DT if k else 0.0
        nn, vv, ww = (rotation @ (sign * n), rotation @ (sign * v), rotation @ (sign * w))
        vv = vv - (vv @ nn) * nn + rate * nn
        out.append(driver(overlap, rate, nn, vv, ww))
    return np.array([f for f, _ in out]), np.array([t for _, t in out])


@pytest.mark.parametrize("kind,name", all_laws())
def test_newtons_third_law(kind, name):
    part = build(kind, name)
    force_i, torque_i = drive(part)
    force_j, torque_j = drive(part, sign=-1.0)     # the same contact evaluated from j
    scale = max(np.abs(force_i).max(), 1e-30)
    assert np.allclose(force_j, -force_i, rtol=1e-12, atol=1e-12 * scale)
    tscale = max(np.abs(torque_i).max(), 1e-30)
    assert np.allclose(torque_j, -torque_i, rtol=1e-12, atol=1e-12 * tscale)
    assert np.abs(force_i).max() > 0.0 or np.abs(torque_i).max() > 0.0


def rotation_matrix(seed=3):
    q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    return q if np.linalg.det(q) > 0 else -q


@pytest.mark.parametrize("kind,name", all_laws())
def test_objectivity_forces_rotate_with_the_contact(kind, name):
    part = build(kind, name)
    q = rotation_matrix()
    force, torque = drive(part)
    force_r, torque_r = drive(part, rotation=q)
    scale = max(np.abs(force).max(), 1e-30)
    assert np.allclose(force_r, force @ q.T, rtol=1e-9, atol=1e-9 * scale)
    tscale = max(np.abs(torque).max(), 1e-30)
    assert np.allclose(torque_r, torque @ q.T, rtol=1e-9, atol=1e-9 * tscale)


def opening_force(part, history_from_path):
    """Force along n at δ = 0⁺ (and 0⁻ for laws that act apart) with the history the path left
    at its largest overlap; no relative motion."""
    driver = Driver(part)
    overlaps = path(part)
    if history_from_path:
        for k, overlap in enumerate(overlaps[:40]):
            rate = (overlaps[k] - overlaps[k - 1]) / DT if k else 0.0
            driver(overlap, rate, N0, V0 - (V0 @ N0) * N0 + rate * N0, W0)
    eps = 1e-9 * PEAK
    zero = np.zeros(3)
    plus = driver.copy()(eps, 0.0, N0, zero, zero)
    minus = driver.copy()(-eps, 0.0, N0, zero, zero)
    return plus, minus


@pytest.mark.parametrize("kind,name", all_laws())
def test_opening(kind, name):
    part = build(kind, name)
    reference = np.abs(drive(part)[0]).max() + np.abs(drive(part)[1]).max() * 1e3
    for loaded in (False, True):
        (f_plus, t_plus), (f_minus, t_minus) = opening_force(part, loaded)
        if not part.acts_apart:
            # a contact law: no force apart, and none (or the jump its model states) at 0⁺
            expected = -OPENING_FORCE.get((kind, name), 0.0) * N0
            assert np.allclose(f_plus, expected, atol=1e-6 * reference)
            assert np.allclose(t_plus, 0.0, atol=1e-6 * reference)
            assert np.all(f_minus == 0.0) and np.all(t_minus == 0.0)
        elif loaded:
            # a law acting apart, with its contact holding: continuous through δ = 0
            assert np.allclose(f_plus, f_minus, atol=1e-6 * reference)
            assert np.allclose(t_plus, t_minus, atol=1e-6 * reference)
