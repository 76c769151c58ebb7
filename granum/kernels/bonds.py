"""The bond force pass of the bonded particle model (issue #11): every intact bond's loads on its
two spheres, each step, before the pair loop.

Every bond law reduces to four stiffnesses fixed when the bond is made — axial K_n, shear K_s
(N/m), twisting K_t and bending K_b (N m/rad): k̄ A, k̄ I, ... for the parallel bond of Potyondy &
Cundall (2004), E A/L, 12 E I/(L³ (1 + Φ)), ... for the Timoshenko beam bond
(granum.models.bond). So the pass is law-independent: it runs the shared incremental update
(:func:`granum.models.bond.increment.bond_increment`, PC 2004 Eqs. 12-14) with each bond's own
stiffnesses, and compiles once for every law and every mix of laws.

Two parallel loops, no atomics and a fixed order of sums (same thread count or not, the same
numbers):

1. over bonds: the relative motion at the bond centre, the update of the stored forces and
   moments (``update``; without it, at the start of a run, the stored ones are applied as they
   are), the failure test (granum.models.bond.strength.breaks), and the bond's loads on its
   two spheres into its row of ``bonds.load``;
2. over particles: each sphere's bond loads summed in the order of its bond list (CSR
   ``particle_start``/``particle_bonds``) and written, with the host's external load, into the
   pass slot that every path finishing a particle adds once (granum.passes,
   granum.kernels.integrate).

The bond centre. It lies on the centre line, in the middle of the gap (or overlap) between the
two surfaces: at l_A = R_A + g/2 from A's centre and l_B = R_B + g/2 from B's, g = d - R_A - R_B
(PC 2004 put the bond at the contact point). The relative velocity there is
v = (v_B + ω_B × (-l_B n)) - (v_A + ω_A × (l_A n)); the bond's force F on B acts there, so the
torque on B about its centre is M + (-l_B n) × F, on A -M + (l_A n) × (-F).

The normal force. A linear spring started unstressed at the length L₀ the bond was made at
holds F_n = K_n (L₀ - d), which is what PC 2004's increments ΔF_n = -K_n v_n dt add up to when
the pair does not turn; the pass takes it from the length itself. Summed increments would not
follow a turning pair: over a step the half-step velocity is the chord of the centres' paths,
and its part along the end-of-step normal reads a rigid turn of θ per step as a stretch of
d θ²/2, so that a spinning bonded pair shrank at a strain rate of ω² dt/2
(tests/bonding/test_bond_checks.py). The shear force and the moments stay incremental (they
need the history of the contact plane).

Damping. Mass-proportional damping of every bonded particle, -γ m v and -γ I ω
(``bonds.mass_damping`` γ in 1/s, zero by default): the part of Rayleigh damping that acts on
the slow, global modes of a bonded body (a bent straw, a loaded clod), so a quasi-static test
settles in a few of its periods (a mode of angular frequency ω gets a damping ratio γ/(2ω)).
It is explicit, on the velocity of the step before, and stable for γ dt < 2.
And an optional viscous part per bond, proportional to the relative velocity at the bond centre
(c_n, c_s in N s/m, c_t, c_b in N m s/rad, from a damping ratio on the host:
granum.bonding.bond_set; an empty array when no bond is damped), is added to the applied loads
but not to the stored elastic ones, so breakage sees the elastic stresses only; zero by default
(PC 2004 damp the particles instead).

Cost. About 60-70 ns per intact bond and step on one core of the 2-core development machine
(benchmarks/bonds.py), some 250 floating-point operations, four square roots, a sine and a
cosine: arithmetic-bound (a full fast-math build gained only 15 %; fused multiply-adds, the
``contract`` flag the pair loop also uses, 10 %, kept).
"""

import math

from numba import njit, prange

from granum.models.bond.increment import bond_increment
from granum.models.bond.strength import breaks

# Columns of ``bonds.state``: F_n (N, > 0 compression), F_s (3), M_t (N m), M_b (3) and the
# unit normal of the last update (A to B), which the stored vectors are carried from.
STATE_WIDTH = 11
# Columns of ``bonds.load``: the force on B (3), the torque on A (3), the torque on B (3).
LOAD_WIDTH = 9


# Not cached on its own: Numba keys a function's cache on its own file only, and this one
# inlines the shared increment of granum/models/bond/increment.py, so an edit there would leave
# a stale cached pass. The stepping kernel that calls it (granum.models.contact.compose, named
# by a hash of these files and the bond laws') keeps its machine code in its own cache.
@njit(parallel=True, error_model="numpy", fastmath={"contract"})
def bond_loads(update, step, dt, particles, bonds, extra_force, extra_torque):
    """The bond pass of one step (module docstring); a bond that fails records ``step`` (the
    index of the step in the host's chunk) and where it was, and carries nothing from then on.
    Writes every particle's row of ``extra_force``/``extra_torque``: its bond loads plus
    ``bonds.base_force``/``base_torque`` (the host's external loads, or none)."""
    position = particles.position
    velocity = particles.velocity
    angular_velocity = particles.angular_velocity
    radius = particles.radius
    pair = bonds.pair
    stiffness = bonds.stiffness
    damping = bonds.damping
    bond_radius = bonds.radius
    rest_length = bonds.length
    strength = bonds.strength
    state = bonds.state
    stress = bonds.stress
    broken = bonds.broken
    break_step = bonds.break_step
    break_point = bonds.break_point
    load = bonds.load
    particle_start = bonds.particle_start
    particle_bonds = bonds.particle_bonds
    base_force = bonds.base_force
    base_torque = bonds.base_torque
    mass = particles.mass
    inv_inertia = particles.inv_inertia
    gamma = bonds.mass_damping[0]
    # no bond damped: an empty array (measured: the damping terms cost ~20 % of the pass)
    damped = damping.shape[0] > 0
    for b in prange(pair.shape[0]):
        if broken[b] != 0:
            for a in range(LOAD_WIDTH):
                load[b, a] = 0.0
            continue
        i = pair[b, 0]
        j = pair[b, 1]
        dx = position[j, 0] - position[i, 0]
        dy = position[j, 1] - position[i, 1]
        dz = position[j, 2] - position[i, 2]
        distance = math.sqrt(dx * dx + dy * dy + dz * dz)
        inverse_distance = 1.0 / distance
        nx = dx * inverse_distance
        ny = dy * inverse_distance
        nz = dz * inverse_distance
        half_gap = 0.5 * (distance - radius[i] - radius[j])
        lever_a = radius[i] + half_gap
        lever_b = radius[j] + half_gap
        wax = angular_velocity[i, 0]
        way = angular_velocity[i, 1]
        waz = angular_velocity[i, 2]
        wbx = angular_velocity[j, 0]
        wby = angular_velocity[j, 1]
        wbz = angular_velocity[j, 2]
        # velocities of A's and B's material points at the bond centre: v + ω × (c - x)
        vx = (velocity[j, 0] - lever_b * (wby * nz - wbz * ny)
              - velocity[i, 0] - lever_a * (way * nz - waz * ny))
        vy = (velocity[j, 1] - lever_b * (wbz * nx - wbx * nz)
              - velocity[i, 1] - lever_a * (waz * nx - wax * nz))
        vz = (velocity[j, 2] - lever_b * (wbx * ny - wby * nx)
              - velocity[i, 2] - lever_a * (wax * ny - way * nx))
        wx = wbx - wax
        wy = wby - way
        wz = wbz - waz
        if update:
            spin = 0.5 * ((wax + wbx) * nx + (way + wby) * ny + (waz + wbz) * nz)
            (stepped, fsx, fsy, fsz, mt, mbx, mby, mbz, _, _, _, sigma_max,
             tau_max) = bond_increment(
                nx, ny, nz, vx, vy, vz, wx, wy, wz, spin, dt, stiffness[b, 0], stiffness[b, 1],
                stiffness[b, 2], stiffness[b, 3], bond_radius[b], state[b, 0], state[b, 1],
                state[b, 2], state[b, 3], state[b, 4], state[b, 5], state[b, 6], state[b, 7],
                state[b, 8], state[b, 9], state[b, 10])
            # the normal force from the length itself (module docstring, "The normal force")
            fn = stiffness[b, 0] * (rest_length[b] - distance)
            sigma_max += (stepped - fn) / (math.pi * bond_radius[b] * bond_radius[b])
            stress[b, 0] = sigma_max
            stress[b, 1] = tau_max
            mode = breaks(sigma_max, tau_max, strength[b, 0], strength[b, 1])
            if mode != 0:
                broken[b] = mode
                break_step[b] = step
                break_point[b, 0] = position[i, 0] + lever_a * nx
                break_point[b, 1] = position[i, 1] + lever_a * ny
                break_point[b, 2] = position[i, 2] + lever_a * nz
                for a in range(STATE_WIDTH):
                    state[b, a] = 0.0
                for a in range(LOAD_WIDTH):
                    load[b, a] = 0.0
                continue
            state[b, 0] = fn
            state[b, 1] = fsx
            state[b, 2] = fsy
            state[b, 3] = fsz
            state[b, 4] = mt
            state[b, 5] = mbx
            state[b, 6] = mby
            state[b, 7] = mbz
            state[b, 8] = nx
            state[b, 9] = ny
            state[b, 10] = nz
        else:
            fn = state[b, 0]
            fsx = state[b, 1]
            fsy = state[b, 2]
            fsz = state[b, 3]
            mt = state[b, 4]
            mbx = state[b, 5]
            mby = state[b, 6]
            mbz = state[b, 7]
        if damped:  # viscous part on the applied loads only (module docstring)
            v_normal = vx * nx + vy * ny + vz * nz
            w_normal = wx * nx + wy * ny + wz * nz
            fn -= damping[b, 0] * v_normal  # F_n > 0 pushes B away
            fsx -= damping[b, 1] * (vx - v_normal * nx)
            fsy -= damping[b, 1] * (vy - v_normal * ny)
            fsz -= damping[b, 1] * (vz - v_normal * nz)
            mt -= damping[b, 2] * w_normal
            mbx -= damping[b, 3] * (wx - w_normal * nx)
            mby -= damping[b, 3] * (wy - w_normal * ny)
            mbz -= damping[b, 3] * (wz - w_normal * nz)
        # the force and moment on B at the bond centre
        fx = fn * nx + fsx
        fy = fn * ny + fsy
        fz = fn * nz + fsz
        mx = mt * nx + mbx
        my = mt * ny + mby
        mz = mt * nz + mbz
        # n × F: the lever arm's direction crossed with the force on B
        cx = ny * fz - nz * fy
        cy = nz * fx - nx * fz
        cz = nx * fy - ny * fx
        load[b, 0] = fx
        load[b, 1] = fy
        load[b, 2] = fz
        load[b, 3] = -mx - lever_a * cx  # on A: -M + (l_A n) × (-F)
        load[b, 4] = -my - lever_a * cy
        load[b, 5] = -mz - lever_a * cz
        load[b, 6] = mx - lever_b * cx  # on B: M + (-l_B n) × F
        load[b, 7] = my - lever_b * cy
        load[b, 8] = mz - lever_b * cz
    has_base = base_force.shape[0] > 0
    for i in prange(extra_force.shape[0]):
        fx = 0.0
        fy = 0.0
        fz = 0.0
        tx = 0.0
        ty = 0.0
        tz = 0.0
        if has_base:
            fx = base_force[i, 0]
            fy = base_force[i, 1]
            fz = base_force[i, 2]
            tx = base_torque[i, 0]
            ty = base_torque[i, 1]
            tz = base_torque[i, 2]
        first = particle_start[i]
        last = particle_start[i + 1]
        if gamma > 0.0 and last > first:
            fx -= gamma * mass[i] * velocity[i, 0]
            fy -= gamma * mass[i] * velocity[i, 1]
            fz -= gamma * mass[i] * velocity[i, 2]
            if inv_inertia[i] > 0.0:
                spin = gamma / inv_inertia[i]
                tx -= spin * angular_velocity[i, 0]
                ty -= spin * angular_velocity[i, 1]
                tz -= spin * angular_velocity[i, 2]
        for q in range(first, last):
            code = particle_bonds[q]
            b = code >> 1
            if code & 1:  # i is the bond's B
                fx += load[b, 0]
                fy += load[b, 1]
                fz += load[b, 2]
                tx += load[b, 6]
                ty += load[b, 7]
                tz += load[b, 8]
            else:
                fx -= load[b, 0]
                fy -= load[b, 1]
                fz -= load[b, 2]
                tx += load[b, 3]
                ty += load[b, 4]
                tz += load[b, 5]
        extra_force[i, 0] = fx
        extra_force[i, 1] = fy
        extra_force[i, 2] = fz
        extra_torque[i, 0] = tx
        extra_torque[i, 1] = ty
        extra_torque[i, 2] = tz
