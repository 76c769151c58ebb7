"""Parallel bond (Potyondy & Cundall 2004): each stiffness mode against its closed form, the
peak stresses, and the rotation of the stored vectors with the contact plane (objectivity)."""

import math

import numpy as np
import pytest

from granum.models.bond import ParallelBond, parallel_bond_update, section

NORMAL_STIFFNESS = 1.0e11  # k̄_n, Pa/m
SHEAR_STIFFNESS = 4.0e10  # k̄_s, Pa/m
BOND_RADIUS = 1.0e-3  # R̄, m
DT = 1.0e-6  # s
STEPS = 100
AREA, INERTIA, POLAR = section(BOND_RADIUS)
X = (1.0, 0.0, 0.0)
ZERO = (0.0, 0.0, 0.0)
# a sum of STEPS equal increments: each addition rounds by ≤ one ulp, so the total is within
# STEPS × 2.2e-16 ≈ 2e-14 of the closed form; 1e-12 leaves room and still catches any factor
ROUND_OFF = 1e-12


def fresh_state(normal=X):
    return (0.0,) * 8 + tuple(normal)


def step(state, normal, velocity, angular_velocity, normal_spin=0.0, dt=DT):
    out = parallel_bond_update(*normal, *velocity, *angular_velocity, normal_spin, dt,
                               NORMAL_STIFFNESS, SHEAR_STIFFNESS, BOND_RADIUS, *state)
    return out[:11], out[11], out[12]


def drive(velocity=ZERO, angular_velocity=ZERO, steps=STEPS):
    """Apply a constant relative motion for ``steps`` steps with the normal along x."""
    state = fresh_state()
    for _ in range(steps):
        state, sigma, tau = step(state, X, velocity, angular_velocity)
    return state, sigma, tau


def test_axial_stretch_gives_tension_k_n_a_delta():
    stretch = 1.0e-6  # m, B moves away from A along n
    state, sigma, tau = drive(velocity=(stretch / (STEPS * DT), 0.0, 0.0))
    # tension is F_n < 0 (PC 2004's sign: F_n > 0 compresses); σ_max > 0 is tensile
    assert state[0] == pytest.approx(-NORMAL_STIFFNESS * AREA * stretch, rel=ROUND_OFF)
    assert sigma == pytest.approx(NORMAL_STIFFNESS * stretch, rel=ROUND_OFF)
    assert tau == 0.0


def test_axial_approach_gives_compression_and_negative_sigma():
    approach = 2.0e-7
    state, sigma, _ = drive(velocity=(-approach / (STEPS * DT), 0.0, 0.0))
    assert state[0] == pytest.approx(NORMAL_STIFFNESS * AREA * approach, rel=ROUND_OFF)
    assert sigma == pytest.approx(-NORMAL_STIFFNESS * approach, rel=ROUND_OFF)


def test_pure_shear_gives_k_s_a_u_opposing_the_motion():
    shear = 5.0e-7  # m, B slides along y relative to A
    state, sigma, tau = drive(velocity=(0.0, shear / (STEPS * DT), 0.0))
    # the force on B opposes B's relative motion
    assert state[2] == pytest.approx(-SHEAR_STIFFNESS * AREA * shear, rel=ROUND_OFF)
    assert state[1] == 0.0 and state[3] == 0.0 and state[0] == 0.0
    assert tau == pytest.approx(SHEAR_STIFFNESS * shear, rel=ROUND_OFF)
    assert sigma == 0.0


def test_twist_gives_k_s_j_theta():
    twist = 1.0e-3  # rad about n
    state, sigma, tau = drive(angular_velocity=(twist / (STEPS * DT), 0.0, 0.0))
    assert state[4] == pytest.approx(-SHEAR_STIFFNESS * POLAR * twist, rel=ROUND_OFF)
    assert tau == pytest.approx(SHEAR_STIFFNESS * BOND_RADIUS * twist, rel=ROUND_OFF)
    assert state[5:8] == (0.0, 0.0, 0.0)


def test_bending_gives_k_n_i_theta():
    bend = 2.0e-3  # rad about z, normal to n
    state, sigma, tau = drive(angular_velocity=(0.0, 0.0, bend / (STEPS * DT)))
    assert state[7] == pytest.approx(-NORMAL_STIFFNESS * INERTIA * bend, rel=ROUND_OFF)
    assert state[5] == 0.0 and state[6] == 0.0 and state[4] == 0.0
    # |M_b| R̄ / I = k̄_n R̄ θ: the rim fibre is stretched by R̄ θ
    assert sigma == pytest.approx(NORMAL_STIFFNESS * BOND_RADIUS * bend, rel=ROUND_OFF)
    assert tau == 0.0


def test_peak_stresses_at_a_given_load():
    # tension 100 N, |F_s| = 50 N, M_t = 0.2 N m, |M_b| = 0.5 N m, no motion this step
    state = (-100.0, 0.0, 30.0, 40.0, 0.2, 0.0, 0.3, 0.4) + X
    new_state, sigma, tau = step(state, X, ZERO, ZERO)
    assert new_state == state
    # PC 2004 Eq. 14; one division and one multiply-add each: a few ulps
    assert sigma == pytest.approx(100.0 / AREA + 0.5 * BOND_RADIUS / INERTIA, rel=1e-14)
    assert tau == pytest.approx(50.0 / AREA + 0.2 * BOND_RADIUS / POLAR, rel=1e-14)
    # the same bond in compression: the normal force lowers the tensile peak
    _, sigma_c, _ = step((100.0,) + state[1:], X, ZERO, ZERO)
    assert sigma_c == pytest.approx(-100.0 / AREA + 0.5 * BOND_RADIUS / INERTIA, rel=1e-14)


def rotation_matrix(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]],
                  [-axis[1], axis[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def rigid_quarter_turn(axis, steps=1000):
    """Turn a loaded bond with its pair as a rigid body by 90° about ``axis`` (through the bond
    centre) in ``steps`` steps. Rigid motion: no relative velocity at the bond centre, ω_B = ω_A,
    so only the rotation of the stored vectors acts. Returns initial and final states and R."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    rate = 50.0  # rad/s
    dt = (0.5 * math.pi / rate) / steps
    normal0 = np.array(X)
    state0 = (-5.0, 0.0, 3.0, 4.0, 0.7, 0.0, -1.0, 2.0) + X
    state = state0
    for k in range(1, steps + 1):
        normal = rotation_matrix(axis, rate * dt * k) @ normal0
        spin = rate * float(axis @ normal)  # ½ (ω_A + ω_B) · n with ω_A = ω_B = rate × axis
        state, _, _ = step(state, tuple(normal), ZERO, ZERO, normal_spin=spin, dt=dt)
    return state0, state, rotation_matrix(axis, 0.5 * math.pi)


@pytest.mark.parametrize("axis", [(0.0, 0.0, 1.0), (0.0, 1.0, 1.0), (1.0, 1.0, 1.0)])
def test_rigid_rotation_keeps_shear_force_and_bending_moment(axis):
    state0, state, rotation = rigid_quarter_turn(axis)
    # both stored vectors are carried by exact rotations: lengths stay to round-off
    # (1000 rotations, each within a few ulps: 1e-12 relative)
    assert math.hypot(*state[1:4]) == pytest.approx(5.0, rel=1e-12)
    assert math.hypot(*state[5:8]) == pytest.approx(math.sqrt(5.0), rel=1e-12)
    assert state[0] == -5.0 and state[4] == 0.7  # scalars along n are untouched
    normal = np.array(state[8:11])
    assert abs(np.dot(normal, state[1:4])) < 1e-12 * 5.0  # F_s stays in the contact plane
    # and they turn with the pair: F_s ≈ R F_s0. Exact (round-off) when the axis is normal to
    # n, where only the tilt acts. For the oblique axis the split of each step's rotation into
    # tilt then spin leaves an error that falls as N⁻² (measured 1.2e-5 at N = 100, 1.2e-7 at
    # N = 1000: test_rotation_with_the_plane_converges_at_second_order); 1e-6 bounds it
    tolerance = 1e-6 if axis == (1.0, 1.0, 1.0) else 1e-13
    expected_shear = rotation @ np.array(state0[1:4])
    expected_bending = rotation @ np.array(state0[5:8])
    assert np.linalg.norm(np.array(state[1:4]) - expected_shear) < tolerance * 5.0
    assert np.linalg.norm(np.array(state[5:8]) - expected_bending) < tolerance * math.sqrt(5)


def test_bond_radius_uses_the_smaller_sphere():
    law = ParallelBond(normal_stiffness=1e11, shear_stiffness=4e10, tensile_strength=1e6,
                       shear_strength=2e6, radius_multiplier=0.5)
    assert law.bond_radius(2e-3, 3e-3) == pytest.approx(1e-3, rel=1e-15)


def test_rotation_with_the_plane_converges_at_second_order():
    def error(steps):
        state0, state, rotation = rigid_quarter_turn((1.0, 1.0, 1.0), steps)
        return np.linalg.norm(np.array(state[1:4]) - rotation @ np.array(state0[1:4]))

    # ten times the steps: a second-order scheme gives 100× less error (measured 100.0);
    # 50 would still fail a first-order one (10×)
    assert error(100) / error(1000) > 50.0


def test_elastic_path_reversed_returns_to_zero():
    # fixed normal: the bond is linear elastic, so undoing every increment undoes the load
    rng = np.random.default_rng(11)
    velocities = rng.normal(0.0, 1e-2, (50, 3))
    spins = rng.normal(0.0, 1.0, (50, 3))
    state = fresh_state()
    peak = 0.0
    for v, w in zip(velocities, spins, strict=True):
        state, _, _ = step(state, X, tuple(v), tuple(w))
        peak = max(peak, max(abs(x) for x in state[:8]))
    for v, w in zip(velocities[::-1], spins[::-1], strict=True):
        state, _, _ = step(state, X, tuple(-v), tuple(-w))
    # 100 additions of terms no larger than the peak: within 100 ulps of it
    assert max(abs(x) for x in state[:8]) < 1e-13 * peak


def test_beam_bond_with_the_same_stiffnesses_is_the_parallel_bond():
    from granum.models.bond import beam_bond_update

    stiffnesses = (NORMAL_STIFFNESS * AREA, SHEAR_STIFFNESS * AREA, SHEAR_STIFFNESS * POLAR,
                   NORMAL_STIFFNESS * INERTIA)
    rng = np.random.default_rng(5)
    parallel = beam = fresh_state()
    for k in range(1, 200):
        normal = tuple(rotation_matrix((0.3, 1.0, 0.2), 1e-3 * k) @ np.array(X))
        v, w = tuple(rng.normal(0.0, 1e-2, 3)), tuple(rng.normal(0.0, 1.0, 3))
        spin = float(rng.normal())
        parallel, sigma_p, tau_p = step(parallel, normal, v, w, spin)
        out = beam_bond_update(*normal, *v, *w, spin, DT, *stiffnesses, BOND_RADIUS, *beam)
        beam = out[:11]
    # the two laws differ only in where the section multiplies the stiffness: a few ulps per
    # step, 200 steps
    assert np.allclose(beam, parallel, rtol=1e-12, atol=1e-12 * max(map(abs, parallel[:8])))
    assert out[11] == pytest.approx(sigma_p, rel=1e-12)
    assert out[12] == pytest.approx(tau_p, rel=1e-12)
