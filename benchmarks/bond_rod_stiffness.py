"""Bending stiffness of a 3-D bonded rod against resolution (issue #11, "Checks").

A square rod of n × n spheres in simple cubic packing (radius R, centres 2.02 R apart: a 0.02 R
gap, so the contact law never acts), bonds between the six nearest neighbours (Timoshenko beam
bonds of E_bond, ν, R̄ = R), clamped at x = 0 (the first plane of spheres held with
fix_particles), length L = aspect × n × s from the clamped plane to the loaded one. The free end
plane carries a pure moment M about y, as axial forces F_i = M z_i / Σ z_j² on its spheres (no
net force, so no shear deformation; for n = 1, a chain, a torque M on its one sphere); the mass
damping settles the rod. The curvature is measured away from both ends: a quadratic fit
w(x) = a + b x + c x² of the planes' mean deflection over the middle half of the rod, EI = M/(2c)
(a and b take up the end layers, where the load enters as forces only).

E_macro = EI / (a⁴/12), a = n s the side of the rod's square envelope, against E_bond. The
lattice value: in pure bending every chain of bonds along x stretches by κ z_i and bends by κ
(plane sections stay plane, the transverse bonds carry nothing), so
EI_lattice = E_bond (A_b Σ z_i² + n² I_b) and
E_macro/E_bond = (π R²/s²) (n² - 1)/n² + 3 π R⁴/(s⁴ n²) → π R²/s² = π/4.0804 = 0.770 as n grows
(the bonds' area fraction of the cross-section); the differences shrink as 1/n².

Run: ``python benchmarks/bond_rod_stiffness.py [n ...]`` (default 1 2 3 4 5 6); prints
resolution, spheres, bonds, EI (N m²), E_macro/E_bond, the lattice value and the wall time.
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np

import granum as gr

R = 1e-3
SPACING = 2.02 * R
DENSITY = 1000.0
E_BOND, NU_BOND = 1e8, 0.3
AREA_BOND, INERTIA_BOND = math.pi * R**2, math.pi * R**4 / 4.0


def lattice_ratio(n: int) -> float:
    """E_macro/E_bond of the n × n lattice in pure bending (module docstring)."""
    return (math.pi * R**2 / SPACING**2 * (n * n - 1) / (n * n)
            + 3.0 * math.pi * R**4 / (SPACING**4 * n * n))


def rod_bending(n: int, aspect: int = 4, strain: float = 1e-5, threads: int | None = None,
                settle: float = 30.0) -> dict:
    """Build, load and settle the n × n rod (module docstring); returns its figures."""
    planes = aspect * n + 1
    offset = 0.5 * (n - 1) * SPACING
    grid = np.stack(np.meshgrid(np.arange(planes), np.arange(n), np.arange(n), indexing="ij"),
                    axis=-1).reshape(-1, 3)
    position = grid * SPACING - np.array([0.0, offset, offset])
    length = (planes - 1) * SPACING
    side = n * SPACING
    sim = gr.Simulation(domain=gr.Box((-0.01, -side - 0.01, -side - 0.01),
                                      (length + 0.01, side + 0.01, side + 0.01)),
                        gravity=(0.0, 0.0, 0.0), threads=threads)
    sim.add_material(gr.Material("grain", DENSITY, 1e7, 0.3))
    ids = sim.add_particles(position, R, "grain")
    index = {tuple(g): k for k, g in enumerate(grid.tolist())}
    pairs = [[ids[k], ids[index[(g[0] + dx, g[1] + dy, g[2] + dz)]]]
             for k, g in enumerate(grid.tolist())
             for dx, dy, dz in ((1, 0, 0), (0, 1, 0), (0, 0, 1))
             if (g[0] + dx, g[1] + dy, g[2] + dz) in index]
    law = gr.BeamBond(youngs_modulus=E_BOND, poisson_ratio=NU_BOND, tensile_strength=1e12,
                      shear_strength=1e12)
    sim.add_bonds(law, pairs=pairs)
    sim.fix_particles(ids[grid[:, 0] == 0])
    sim.prepare()
    ei_lattice = lattice_ratio(n) * E_BOND * side**4 / 12.0
    moment = strain * 2.0 * ei_lattice / side  # rim strain κ a/2 ~ strain
    force = np.zeros((len(ids), 3))
    torque = np.zeros((len(ids), 3))
    end = np.flatnonzero(grid[:, 0] == planes - 1)
    slots = np.array([sim.particles.index_of(i) for i in ids])
    z = position[end, 2]
    if n == 1:
        torque[slots[end], 1] = -moment  # bends the tip towards +z
    else:
        force[slots[end], 0] = -moment * z / np.sum(z * z)  # -x at +z: bends towards +z
    sim.set_external_load(force=force, torque=torque)
    mass = DENSITY * 4.0 / 3.0 * math.pi * R**3
    omega = 1.875**2 * math.sqrt(ei_lattice / (n * n * mass / SPACING * length**4))
    sim.bonds.mass_damping = 2.0 * omega
    steps = int(settle / (omega * sim.dt)) + 1
    started = time.perf_counter()
    sim.run(steps=steps)
    wall = time.perf_counter() - started
    order = np.argsort(sim.particles.ids)
    moved = sim.particles.position[order] - position
    plane_w = np.array([moved[grid[:, 0] == p, 2].mean() for p in range(planes)])
    x = np.arange(planes) * SPACING
    middle = (x >= 0.25 * length - 1e-12) & (x <= 0.75 * length + 1e-12)
    curvature = 2.0 * np.polyfit(x[middle], plane_w[middle], 2)[0]
    ei = moment / curvature
    ei_tip = moment * length**2 / (2.0 * plane_w[-1])
    return {"n": n, "spheres": len(ids), "bonds": len(pairs), "EI": ei, "EI_tip": ei_tip,
            "ratio": ei / (E_BOND * side**4 / 12.0), "lattice": lattice_ratio(n),
            "steps": steps, "wall_s": wall, "kinetic_energy": sim.kinetic_energy}


def main(argv: list[str]) -> None:
    resolutions = [int(a) for a in argv] or [1, 2, 3, 4, 5, 6]
    print(f"{'n':>3} {'spheres':>8} {'bonds':>7} {'EI (N m²)':>12} {'E_macro/E_bond':>15} "
          f"{'lattice':>8} {'tip-EI/EI':>10} {'steps':>7} {'wall s':>7}")
    for n in resolutions:
        row = rod_bending(n)
        print(f"{row['n']:>3} {row['spheres']:>8} {row['bonds']:>7} {row['EI']:>12.5g} "
              f"{row['ratio']:>15.5f} {row['lattice']:>8.5f} {row['EI_tip'] / row['EI']:>10.5f} "
              f"{row['steps']:>7} {row['wall_s']:>7.1f}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
