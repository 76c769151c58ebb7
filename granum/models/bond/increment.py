"""The incremental update every bond law shares: the stored shear force and bending moment
carried into the contact plane's new position, the four stiffness increments from the relative
motion over a step, and the peak stresses at the rim of the bond's circular section
(granum.models.bond.parallel_bond explains each, after Potyondy & Cundall 2004, Eqs. 11-14).

A law gives its four stiffnesses — axial and shear (N/m), twisting and bending (N m/rad) — and
this does the rest. Pure scalar functions inlined into each law by Numba (``inline="always"``),
so a law still compiles to one function for the CPU and as a CUDA device function
(tests/models/bond/test_cuda_source.py)."""

import math

from numba import njit


@njit(cache=True, inline="always")
def carry_to_new_plane(vx, vy, vz, old_nx, old_ny, old_nz, nx, ny, nz, cos_spin, sin_spin):
    """A vector of the old contact plane rotated into the new one: tilt (old normal onto the new
    one, Rodrigues) then spin about the new normal by the angle whose cosine and sine are given
    (module docstring). The shear force and the bending moment take the same rotation, so the
    caller computes the spin's cosine and sine once, and the tilt's terms, the same
    expressions in both calls, are computed once by the compiler."""
    # tilt: k = n_old × n_new (|k| = sin of the tilt), c = cos of the tilt
    kx = old_ny * nz - old_nz * ny
    ky = old_nz * nx - old_nx * nz
    kz = old_nx * ny - old_ny * nx
    c = old_nx * nx + old_ny * ny + old_nz * nz
    k_dot_v = (kx * vx + ky * vy + kz * vz) / (1.0 + c)
    tx = c * vx + (ky * vz - kz * vy) + kx * k_dot_v
    ty = c * vy + (kz * vx - kx * vz) + ky * k_dot_v
    tz = c * vz + (kx * vy - ky * vx) + kz * k_dot_v
    # spin about n: v cos α + (n × v) sin α (v lies in the plane, so n (n · v) is zero)
    rx = cos_spin * tx + sin_spin * (ny * tz - nz * ty)
    ry = cos_spin * ty + sin_spin * (nz * tx - nx * tz)
    rz = cos_spin * tz + sin_spin * (nx * ty - ny * tx)
    return rx, ry, rz


@njit(cache=True, inline="always")
def bond_increment(nx, ny, nz, vx, vy, vz, wx, wy, wz, normal_spin, dt, axial_stiffness,
                   shear_stiffness, twisting_stiffness, bending_stiffness, bond_radius,
                   normal_force, shear_force_x, shear_force_y, shear_force_z, twisting_moment,
                   bending_moment_x, bending_moment_y, bending_moment_z, old_nx, old_ny, old_nz):
    """One step of a bond with stiffnesses K_n, K_s (N/m), K_t, K_b (N m/rad); arguments and
    results as :func:`granum.models.bond.parallel_bond.parallel_bond_update`."""
    spin_angle = normal_spin * dt
    cos_spin = math.cos(spin_angle)
    sin_spin = math.sin(spin_angle)
    fsx, fsy, fsz = carry_to_new_plane(shear_force_x, shear_force_y, shear_force_z,
                                       old_nx, old_ny, old_nz, nx, ny, nz, cos_spin, sin_spin)
    mbx, mby, mbz = carry_to_new_plane(bending_moment_x, bending_moment_y, bending_moment_z,
                                       old_nx, old_ny, old_nz, nx, ny, nz, cos_spin, sin_spin)

    # relative motion split into normal and in-plane parts, PC 2004 Eq. 12:
    # Δu_n = -(v · n) dt (approach > 0), Δu_s, Δθ_n = (w · n) dt, Δθ_s
    v_normal = vx * nx + vy * ny + vz * nz
    w_normal = wx * nx + wy * ny + wz * nz
    normal_force = normal_force - axial_stiffness * v_normal * dt
    fsx -= shear_stiffness * (vx - v_normal * nx) * dt
    fsy -= shear_stiffness * (vy - v_normal * ny) * dt
    fsz -= shear_stiffness * (vz - v_normal * nz) * dt
    twisting_moment = twisting_moment - twisting_stiffness * w_normal * dt
    mbx -= bending_stiffness * (wx - w_normal * nx) * dt
    mby -= bending_stiffness * (wy - w_normal * ny) * dt
    mbz -= bending_stiffness * (wz - w_normal * nz) * dt

    # peak stresses at the rim, PC 2004 Eq. 14 (σ > 0 tensile): with A = π R̄², I = π R̄⁴/4 and
    # J = 2 I, R̄/I = 4/(A R̄) and R̄/J = 2/(A R̄) (two divisions, not four)
    shear_magnitude = math.sqrt(fsx * fsx + fsy * fsy + fsz * fsz)
    bending_magnitude = math.sqrt(mbx * mbx + mby * mby + mbz * mbz)
    inverse_area = 1.0 / (math.pi * bond_radius * bond_radius)
    rim = 2.0 * inverse_area / bond_radius
    sigma_max = -normal_force * inverse_area + 2.0 * rim * bending_magnitude
    tau_max = shear_magnitude * inverse_area + rim * abs(twisting_moment)
    return (normal_force, fsx, fsy, fsz, twisting_moment, mbx, mby, mbz, nx, ny, nz,
            sigma_max, tau_max)
