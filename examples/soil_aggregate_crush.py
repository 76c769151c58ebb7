"""A bonded soil aggregate crushed between two plates: force, tensile strength, fragments.

A spherical soil aggregate 12 mm across (``granum.bonding.aggregate``: about 1,000 spheres of
0.5 mm radius in a random dense packing, joined by about 3,000 parallel bonds with Weibull
strengths) lies on a fixed steel plate; a second plate comes down on it at a constant speed
(``Translation``) and crushes it to half its height. The top plate's wall history gives the
crushing force against the plate displacement, its peak F gives the aggregate's tensile
strength after Dexter & Kroesbergen (1985), Y = 0.576 F / d², the bond records the broken
bonds by mode over time, and the connected components of the intact-bond graph the fragments
after failure (``scipy.sparse.csgraph.connected_components``).

    python examples/soil_aggregate_crush.py           # under a minute on 2 cores
"""

from __future__ import annotations

import json
import sys

import numpy as np

import granum as gr
import granum.bonding as gb

try:
    from . import _common
except ImportError:  # run as a script
    import _common

# Geometry: an aggregate of radius 6 mm (sphere centres) of spheres of radius 0.5 mm.
AGGREGATE_RADIUS = 6e-3
SPHERE_RADIUS = 0.5e-3
PACKING_SEED = 3
BOND_SEED = 11
# The soil (illustrative, see docs/examples/soil_aggregate_crush.md): mineral particle density
# 2650 kg/m³ (the packing's solid fraction 0.59 gives a dry aggregate of about 1560 kg/m³);
# grain contacts Hertz-Mindlin with E = 50 MPa, ν = 0.3, restitution 0.5, friction 0.5
# (0.3 against steel); parallel bonds k̄_n = 2e10 Pa/m (a bond modulus k̄_n 2r = 20 MPa),
# k̄_s = 0.4 k̄_n, mean tensile and shear strength 300 kPa, Weibull modulus 5.
SOIL = dict(density=2650.0, youngs_modulus=5e7, poisson_ratio=0.3)
STEEL = dict(density=7850.0, youngs_modulus=2e11, poisson_ratio=0.3)
SOIL_SOIL = dict(restitution=0.5, friction=0.5)
SOIL_STEEL = dict(restitution=0.5, friction=0.3)
BOND = dict(normal_stiffness=2e10, shear_stiffness=0.8e10, tensile_strength=3e5,
            shear_strength=3e5, strength_distribution="weibull", strength_spread=5.0)
#: mass-proportional damping γ (1/s) of the bonded spheres: the aggregate's elastic waves die
#: out within a few of its transit times, so the crushing stays quasi-static
MASS_DAMPING = 1000.0
PLATE_SPEED = 0.1  # m/s
CRUSH = 0.5  # the top plate travels this fraction of the aggregate's height
FAILED = 0.25  # the fragments are counted here too: past the peak, before the crushing
#: Dexter & Kroesbergen (1985): the tensile stress at the centre of a sphere of diameter d
#: loaded by two opposite point forces F, Y = 0.576 F / d²
DEXTER = 0.576


def aggregate():
    """The bonded body, resting on the plane z = 0."""
    body = gb.aggregate(AGGREGATE_RADIUS, SPHERE_RADIUS, seed=PACKING_SEED)
    bottom = float(np.min(body.position[:, 2] - body.radius))
    return body.translated((0.0, 0.0, -bottom))


def build(threads=None, speed=PLATE_SPEED, bond_seed=BOND_SEED):
    body = aggregate()
    height = float(np.max(body.position[:, 2] + body.radius))
    reach = AGGREGATE_RADIUS + 10 * SPHERE_RADIUS
    sim = gr.Simulation(domain=gr.Box((-3 * reach, -3 * reach, -SPHERE_RADIUS),
                                      (3 * reach, 3 * reach, height + 4 * SPHERE_RADIUS)),
                        contact=gr.ContactModel(normal="hertz", tangential="mindlin"),
                        threads=threads, seed=1)
    soil = sim.add_material(gr.Material("soil", **SOIL))
    steel = sim.add_material(gr.Material("steel", **STEEL))
    sim.set_interaction(soil, soil, **SOIL_SOIL)
    sim.set_interaction(soil, steel, **SOIL_STEEL)
    ids = sim.add_particles(body.position, body.radius, soil)
    # the packing bonds the pairs within 0.1 r (granum.bonding.random_dense's tolerance)
    sim.add_bonds(gr.ParallelBond(**BOND), pairs=ids[body.pairs], tolerance=0.1, seed=bond_seed)
    sim.bonds.mass_damping = MASS_DAMPING
    sim.add_wall(gr.PlaneWall((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), steel, label="bottom"))
    top = sim.add_wall(gr.PlaneWall((0.0, 0.0, height), (0.0, 0.0, -1.0), steel, label="top"))
    top.motion = gr.Translation((0.0, 0.0, -speed), stop=CRUSH * height / speed)
    sim.record_walls(interval=2e-5)
    return sim, top, height


def fragments(sim):
    """Fragments: the connected components of the graph of intact bonds over all spheres.
    Returns the fragments' masses (kg) and their numbers of spheres, largest first."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = len(sim.particles)
    pair = sim.bonds.pair[sim.bonds.intact]
    graph = coo_matrix((np.ones(len(pair)), (pair[:, 0], pair[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    mass = np.bincount(label, weights=sim.particles.mass)
    order = np.argsort(mass, kind="stable")[::-1]
    return mass[order], np.bincount(label)[order]


def fragment_table(masses, total):
    """Fragment counts and mass shares by size class (a sieve of mass fractions)."""
    classes = [(0.1, 1.0, "> 10 %"), (0.01, 0.1, "1-10 %"), (0.001, 0.01, "0.1-1 %"),
               (0.0, 0.001, "< 0.1 %")]
    share = masses / total
    return [{"class": name, "fragments": int(np.sum((share > low) & (share <= high))),
             "mass_fraction": float(share[(share > low) & (share <= high)].sum())}
            for low, high, name in classes]


def run(sim, top, height, args, folder=None, speed=PLATE_SPEED):
    """Crush to FAILED × height, count the fragments, crush on to CRUSH × height."""
    _, before = fragments(sim)  # sizes before: the packing's rattlers (spheres without a bond)
    dt = sim.dt  # the step the run takes (sim.dt follows the intact bonds, so read it now)
    spheres, bonds = len(sim.particles), len(sim.bonds)  # escaped spheres take their bonds
    _common.advance(sim, FAILED * height / speed, args, folder)
    failed = fragments(sim)
    _common.advance(sim, (CRUSH - FAILED) * height / speed, args, folder)
    crushed = fragments(sim)
    h = top.history
    force = h.force[:, 2]  # the aggregate pushes the top plate up
    displacement = h.time * speed
    peak = int(np.argmax(force)) if len(force) else 0
    diameter = height  # the gap between the plates when the top one touches the aggregate
    records = sim.bonds.records
    total = float(np.sum(crushed[0]))
    law = sim.bonds.laws[0]
    summary = {
        "spheres": spheres, "bonds": bonds, "dt_s": dt,
        "steps": sim.step, "diameter_mm": diameter * 1e3, "mass_g": total * 1e3,
        "plate_speed_m_s": speed,
        "peak_force_N": float(force[peak]) if len(force) else 0.0,
        "displacement_at_peak_mm": float(displacement[peak] * 1e3) if len(force) else 0.0,
        "bond_tensile_strength_kPa": law.tensile_strength / 1e3,
        "broken_bonds": len(records["mode"]),
        "broken_tensile": int(np.sum(records["mode"] == 1)),
        "broken_shear": int(np.sum(records["mode"] == 2)),
        "rattlers": int(np.sum(before == 1)),
        "first_break_mm": float(records["time"].min() * speed * 1e3) if len(records["time"])
        else None,
    }
    at_peak = records["time"] <= (h.time[peak] if len(force) else 0.0)
    summary["broken_by_peak"] = {"tensile": int(np.sum(at_peak & (records["mode"] == 1))),
                                 "shear": int(np.sum(at_peak & (records["mode"] == 2)))}
    for name, (mass, size), where in (("failed", failed, FAILED), ("crushed", crushed, CRUSH)):
        summary[name] = {
            "plate_displacement_mm": where * diameter * 1e3,
            "broken_bonds": int(np.sum(records["time"] <= where * height / speed)),
            "fragments": len(mass), "single_grains": int(np.sum(size == 1)),
            "largest_fragments_mass_fraction": (mass[:5] / total).tolist(),
            "largest_fragments_spheres": size[:5].tolist(),
            "fragment_classes": fragment_table(mass, total)}
    peak_force = summary["peak_force_N"]
    summary["tensile_strength_kPa"] = DEXTER * peak_force / diameter**2 / 1e3
    summary["strength_ratio"] = summary["tensile_strength_kPa"] / summary[
        "bond_tensile_strength_kPa"]
    summary["run_seconds"] = sim.statistics["wall_seconds"]
    return summary, {"failed": failed[0], "crushed": crushed[0]}


def plot(sim, top, summary, masses, path, speed=PLATE_SPEED):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = top.history
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(13, 3.8))
    a.plot(h.time * speed * 1e3, h.force[:, 2], lw=0.8)
    a.plot(summary["displacement_at_peak_mm"], summary["peak_force_N"], "o", color="C3")
    a.set_xlabel("plate displacement (mm)")
    a.set_ylabel("force on the top plate (N)")
    a.set_title(f"peak {summary['peak_force_N']:.1f} N: Y = 0.576 F/d² = "
                f"{summary['tensile_strength_kPa']:.0f} kPa", fontsize=10)
    records = sim.bonds.records
    order = np.argsort(records["time"], kind="stable")
    x = records["time"][order] * speed * 1e3
    for mode, name in ((1, "tensile"), (2, "shear")):
        chosen = records["mode"][order] == mode
        b.step(np.concatenate([[0.0], x[chosen], [h.time[-1] * speed * 1e3]]),
               np.concatenate([[0], np.arange(1, chosen.sum() + 1), [chosen.sum()]]),
               where="post", label=name)
    b.set_xlabel("plate displacement (mm)")
    b.set_ylabel("broken bonds")
    b.legend(title=f"{summary['broken_bonds']} of {summary['bonds']} bonds broken",
             title_fontsize=9)
    b.secondary_xaxis("top", functions=(lambda d: d / speed, lambda t: t * speed)).set_xlabel(
        "time (ms)")
    for name, where in (("failed", FAILED), ("crushed", CRUSH)):
        mass = np.sort(masses[name])
        c.semilogx(np.repeat(mass * 1e3, 2)[1:],
                   np.repeat(np.cumsum(mass) / mass.sum(), 2)[:-1],
                   label=f"at {100 * where:.0f} % of d: {len(mass)} fragments")
    c.set_xlabel("fragment mass (g)")
    c.set_ylabel("mass fraction in fragments ≤ this")
    c.set_title("fragments: intact-bond connected components", fontsize=10)
    c.legend(fontsize=8)
    fig.suptitle(f"Soil aggregate d = {summary['diameter_mm']:.1f} mm, {summary['spheres']} "
                 f"spheres, {summary['bonds']} parallel bonds (σ̄c = "
                 f"{summary['bond_tensile_strength_kPa']:.0f} kPa, Weibull m = "
                 f"{BOND['strength_spread']:.0f}), plate {speed} m/s", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    args = _common.arguments(__doc__.splitlines()[0], argv,
                             speed=(float, PLATE_SPEED, "plate speed (m/s)"),
                             **{"bond-seed": (int, BOND_SEED, "seed of the bond strengths")})
    out = _common.output_folder(args, "soil_aggregate_crush")
    sim, top, height = build(args.threads, args.speed, args.bond_seed)
    _common.add_outputs(sim, every=CRUSH * height / args.speed / 10,
                        series_every=CRUSH * height / args.speed / 200)
    summary, masses = run(sim, top, height, args, folder=out / "run", speed=args.speed)
    summary["statistics"] = sim.statistics
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    top.history.save_csv(out / "top_plate_history.csv")
    for name, mass in masses.items():
        np.savetxt(out / f"fragment_masses_{name}.csv", mass, header="fragment_mass_kg",
                   comments="")
    if not args.no_plot and args.steps is None:
        plot(sim, top, summary, masses, out / "soil_aggregate_crush.png", args.speed)
    print(json.dumps(summary, indent=2, default=float))
    return summary


if __name__ == "__main__":
    main(sys.argv[1:])
