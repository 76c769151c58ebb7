"""Bonded-block benchmark (issue #11): a bonded block of ~20,000 spheres (~57,000 bonds)
compressed between two plates until it fails, and what a bond costs against a contact.

Case: a random dense packing (granum.bonding.random_dense, solid fraction 0.55, seeded) of
spheres of radius 1 mm in a cube 54 mm wide, bonded within 0.1 r (about 20,600 spheres and
60,000 parallel bonds, k̄_n = 2e10 Pa/m, k̄_s = 0.8e10 Pa/m,
Weibull strengths of mean σ̄_c = τ̄_c = 0.1 MPa, modulus 6, seeded), Hertz–Mindlin between
the spheres and with the plates (ρ = 2500 kg/m³, E = 1e7 Pa, ν = 0.3, e = 0.5, μ = 0.5, as the
bed benchmark), no gravity. The top plate moves down at 0.1 m/s; the bottom plate is fixed;
dt = the default (0.2 × the bonds' stability bound).

Figures (particle-steps per second of the whole step, the time share of the bond pass, the
broken bonds):

- the bonded block, timed over ``--steps`` steps of the compression;
- cost per bond against cost per touching Hertz–Mindlin contact, from three runs of a
  27 × 27 × 27 simple cubic lattice of the same spheres (19,683 spheres, 56,862 bonds to the six
  neighbours): touching unbonded (every neighbour pair a touching contact: centres 0.1 % closer
  than 2 r), gapped unbonded (the same list, no touching contact: 0.1 % farther apart) and
  touching bonded (both): a contact costs (touching − gapped) / contacts per step, a bond
  (bonded − touching) / bonds per step;
- the settled sphere bed (benchmarks/bed.py, phase b after ``--settle`` steps) at the same
  thread count: the block should run at ≥ 70 % of its particle-steps/s.

    python benchmarks/bonds.py                 # 1 and 2 threads
    python benchmarks/bonds.py --threads 2 --settle 3000
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

RADIUS = 1e-3
SIDE = 27
DENSITY, YOUNGS, POISSON = 2500.0, 1e7, 0.3
PLATE_SPEED = 0.1


def lattice(spacing: float) -> np.ndarray:
    axis = RADIUS + spacing * np.arange(SIDE)
    x, y, z = np.meshgrid(axis, axis, axis, indexing="ij")
    return np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)


def neighbour_pairs() -> np.ndarray:
    """Index pairs of lattice neighbours (six per interior sphere), i < j."""
    index = np.arange(SIDE**3).reshape(SIDE, SIDE, SIDE)
    pairs = [np.stack([index[:-1].ravel(), index[1:].ravel()], 1),
             np.stack([index[:, :-1].ravel(), index[:, 1:].ravel()], 1),
             np.stack([index[:, :, :-1].ravel(), index[:, :, 1:].ravel()], 1)]
    return np.concatenate(pairs)


def build(threads: int, spacing_factor: float, bonded: bool, plates: bool,
          random: bool = False):
    """The lattice (centres ``spacing_factor`` × 2 r apart, bonded to its six neighbours), or
    with ``random`` the random dense block of the same size (bonded within 0.1 r)."""
    import granum as gr

    spacing = 2.0 * RADIUS * spacing_factor
    top = RADIUS + spacing * (SIDE - 1) + RADIUS
    margin = 5 * RADIUS
    sim = gr.Simulation(domain=gr.Box((-margin, -margin, -margin),
                                      (top + margin, top + margin, top + margin)),
                        gravity=(0.0, 0.0, 0.0), threads=threads)
    grain = sim.add_material(gr.Material("soil", DENSITY, YOUNGS, POISSON))
    sim.set_default_interaction(restitution=0.5, friction=0.5)
    if random:
        body = gr.bonding.random_dense((0, 0, 0), (top, top, top), RADIUS, seed=7)
        ids = sim.add_particles(np.asarray(body.position), RADIUS, grain)
        pairs = ids[np.asarray(body.pairs)]
    else:
        ids = sim.add_particles(lattice(spacing), RADIUS, grain)
        pairs = ids[neighbour_pairs()]
    if plates:
        sim.add_wall(gr.PlaneWall((0, 0, 0), (0, 0, 1), grain, label="bottom"))
        lid = sim.add_wall(gr.PlaneWall((0, 0, top), (0, 0, -1), grain, label="top"))
        lid.motion = gr.Translation((0.0, 0.0, -PLATE_SPEED))
    if bonded:
        law = gr.ParallelBond(normal_stiffness=2e10, shear_stiffness=0.8e10,
                              tensile_strength=1e5, shear_strength=1e5,
                              strength_distribution="weibull", strength_spread=6.0)
        sim.add_bonds(law, pairs=pairs, tolerance=0.1, seed=7)
    return sim


def timed(sim, steps: int, dt: float | None = None) -> dict:
    if dt is not None:
        sim.dt_requested = dt
    sim.run(steps=1)  # compile or load the kernels outside the timing
    start = time.perf_counter()
    sim.run(steps=steps)
    seconds = time.perf_counter() - start
    return {"seconds": seconds, "rate": steps * len(sim.particles) / seconds,
            "contacts": sim.contact_count, "broken": sim.bonds.broken_count}


def bond_pass_seconds(sim, steps: int) -> float:
    """The bond pass alone, ``steps`` times on the block's current state, updating a copy of
    the bond arrays with a time step of 0 (the same arithmetic and memory traffic as in a
    step; the copy's stored forces do not change, so none breaks)."""
    from granum.kernels.bonds import bond_loads

    bundles = sim._kernel_bundles(0)
    particles, scratch = bundles[0], bundles[6]
    bonds = bundles[7]._replace(**{name: getattr(bundles[7], name).copy() for name in (
        "state", "stress", "broken", "break_step", "break_point", "load")})
    extra_force, extra_torque = scratch.extra_force.copy(), scratch.extra_torque.copy()
    bond_loads(True, 0, 0.0, particles, bonds, extra_force, extra_torque)
    start = time.perf_counter()
    for _ in range(steps):
        bond_loads(True, 0, 0.0, particles, bonds, extra_force, extra_torque)
    return time.perf_counter() - start


def run(threads: int, steps: int, settle: int) -> dict:
    import bed

    out = {"threads": threads}
    block = build(threads, 1.0, bonded=True, plates=True, random=True)
    out["spheres"], out["bonds"] = len(block.particles), len(block.bonds)
    out["dt"] = block.dt
    out["block"] = timed(block, steps)
    out["bond_share"] = bond_pass_seconds(block, steps) / out["block"]["seconds"]
    # to failure: keep compressing until a tenth of the bonds has broken (at most 40 × steps)
    start = time.perf_counter()
    for _ in range(40):
        if block.bonds.broken_count >= 0.1 * len(block.bonds):
            break
        block.run(steps=steps)
    out["to_failure"] = {"steps": block.step, "strain": PLATE_SPEED * block.time / (
        2 * RADIUS * SIDE), "broken": block.bonds.broken_count,
        "tensile": int(np.sum(block.bonds.broken == 1)),
        "shear": int(np.sum(block.bonds.broken == 2)),
        "seconds": time.perf_counter() - start}
    # cost per bond against cost per touching contact, at one dt (the bonded block's)
    dt = out["dt"]
    touching = timed(build(threads, 0.999, bonded=False, plates=False), steps, dt)
    gapped = timed(build(threads, 1.001, bonded=False, plates=False), steps, dt)
    bonded = timed(build(threads, 0.999, bonded=True, plates=False), steps, dt)
    per_step = {name: r["seconds"] / steps for name, r in
                (("touching", touching), ("gapped", gapped), ("bonded", bonded))}
    out["contact_s"] = (per_step["touching"] - per_step["gapped"]) / max(touching["contacts"], 1)
    out["bond_s"] = (per_step["bonded"] - per_step["touching"]) / out["bonds"]
    out["touching_contacts"] = touching["contacts"]
    bed_sim = bed.build(threads)
    bed_sim.run(steps=1)
    bed_sim.run(steps=settle)
    out["bed_rate"] = bed.time_phase(bed_sim, 1000)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, nargs="*", default=[1, 2])
    parser.add_argument("--steps", type=int, default=500)
    parser.add_argument("--settle", type=int, default=3000,
                        help="settling steps of the bed before its timed phase b")
    args = parser.parse_args(argv)
    print(f"bonded block: random dense, {SIDE} diameters a side; load average "
          f"{os.getloadavg()[0]:.2f}")
    for threads in args.threads:
        r = run(threads, args.steps, args.settle)
        b = r["block"]
        f = r["to_failure"]
        print(f"{threads} thread(s): {r['spheres']} spheres, {r['bonds']} bonds, dt "
              f"{r['dt']:.3g} s")
        print(f"  block        {b['rate'] / 1e6:6.2f} M particle-steps/s, bond pass "
              f"{100 * r['bond_share']:.0f} % of the step, {b['contacts']} contacts")
        print(f"  to failure   {f['steps']} steps, strain {f['strain']:.4f}, broken "
              f"{f['broken']} ({f['tensile']} tensile, {f['shear']} shear), {f['seconds']:.1f} s")
        print(f"  cost         bond {r['bond_s'] * 1e9:6.1f} ns, touching Hertz-Mindlin contact "
              f"{r['contact_s'] * 1e9:6.1f} ns ({r['touching_contacts']} contacts) -> "
              f"{r['bond_s'] / r['contact_s']:.2f}x (target <= 1.5x)")
        print(f"  settled bed  {r['bed_rate'] / 1e6:6.2f} M particle-steps/s -> block / bed "
              f"{b['rate'] / r['bed_rate']:.2f} (target >= 0.70)")


if __name__ == "__main__":
    main()
