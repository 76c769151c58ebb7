"""A blade cutting a bonded wheat straw internode: cutting force, energy and broken bonds.

A hollow straw internode 10 mm long, 4 mm across with a 0.5 mm wall (``granum.bonding.stem``:
483 spheres of 0.25 mm radius, one ring of 21 per section, staggered sections; 1,407 Timoshenko
beam bonds with wheat straw's modulus and strengths after O'Dogherty et al. 1995) is clamped
over 1 mm at both ends (``fix_particles``). A thin steel blade (a ``MeshWall`` plate, the
plane x = 5 mm through the middle section's centres, its lower edge the cutting edge) comes
down across it at a constant speed (``Translation``) from 0.1 mm above the straw to below it.
The blade's wall history gives the cutting force over the blade travel, its peak, the cutting
energy ∫F dx, and the bond records the broken bonds by mode; the connected components of the
intact bonds tell whether the straw is cut through.

Mass scaling: the straw's density is multiplied by ``--density-scale`` (100) so that the time
step, which the bonds' stability limit sets, is √100 = 10 times larger
(docs/examples/stalk_cutting.md: the effect of the scaling, measured).

    python examples/stalk_cutting.py           # about a minute on 2 cores
"""

from __future__ import annotations

import json
import sys
import warnings

import numpy as np

import granum as gr
import granum.bonding as gb
from granum.guards import EscapeWarning

try:
    from . import _common
except ImportError:  # run as a script
    import _common

# Geometry (a typical wheat straw internode; illustrative): outer diameter 4 mm, wall 0.5 mm
LENGTH = 10e-3
OUTER_DIAMETER = 4e-3
INNER_DIAMETER = 3e-3
CLAMP = 1e-3  # the spheres this close to either end are held still
# Wheat straw after O'Dogherty, Huber, Dyson & Marshall (1995), J. Agric. Eng. Res.
# 62:133-142: Young's modulus 4.76-6.58 GPa, tensile strength 21.2-31.2 MPa, shear strength
# 4.91-7.26 MPa; the bonds take the middle of each range. Poisson's ratio 0.3, the density of
# the wall 1000 kg/m³ and the contacts (restitution 0.5, friction 0.3) are illustrative.
YOUNGS_MODULUS = 5.67e9
TENSILE_STRENGTH = 26.2e6
SHEAR_STRENGTH = 6.09e6
POISSON = 0.3
DENSITY = 1000.0
DENSITY_SCALE = 100.0
#: viscous damping of every bond mode, a fraction of critical: the spheres' own ringing on
#: their bonds dies out in a few periods (docs/examples/stalk_cutting.md: its share of the
#: cutting energy)
DAMPING_RATIO = 0.1
STEEL = dict(density=7850.0, youngs_modulus=2e11, poisson_ratio=0.3)
CONTACT = dict(restitution=0.5, friction=0.3)
BLADE_SPEED = 0.1  # m/s
GAP = 0.1e-3  # between the blade's edge and the top of the straw at the start
BLADE_WIDTH = 8e-3  # across the straw (y)


def straw():
    """The bonded body: axis along x from 0 to LENGTH, centred on y = z = 0."""
    return gb.stem(LENGTH, OUTER_DIAMETER, INNER_DIAMETER)


def build(threads=None, speed=BLADE_SPEED, density_scale=DENSITY_SCALE,
          damping_ratio=DAMPING_RATIO):
    body = straw()
    r = float(body.radius.max())
    sim = gr.Simulation(domain=gr.Box((-0.01, -0.015, -0.015), (LENGTH + 0.01, 0.015, 0.015)),
                        gravity=(0.0, 0.0, 0.0),  # a hundredfold weight would bend the straw
                        contact=gr.ContactModel(normal="hertz", tangential="mindlin"),
                        threads=threads, seed=1)
    wall = sim.add_material(gr.Material("straw", DENSITY * density_scale, YOUNGS_MODULUS,
                                        POISSON))
    steel = sim.add_material(gr.Material("steel", **STEEL))
    sim.set_interaction(wall, wall, **CONTACT)
    sim.set_interaction(wall, steel, **CONTACT)
    ids = sim.add_particles(body.position, body.radius, wall)
    law = gr.BeamBond(youngs_modulus=YOUNGS_MODULUS, poisson_ratio=POISSON,
                      tensile_strength=TENSILE_STRENGTH, shear_strength=SHEAR_STRENGTH)
    x = body.position[:, 0]
    clamps = [ids[x < CLAMP], ids[x > LENGTH - CLAMP]]
    # held before they are bonded, as a case file orders them (a bond's damping sees the
    # clamped sphere's infinite mass)
    sim.fix_particles(np.concatenate(clamps))
    # the stem's pairs: ring and section neighbours, up to its largest gap (0.15 r)
    sim.add_bonds(law, pairs=ids[body.pairs], tolerance=0.2, damping_ratio=damping_ratio)
    # the blade in the plane of the middle section's centres: that ring is the kerf
    sections = np.unique(np.round(x, 9))
    cut = float(sections[np.argmin(np.abs(sections - LENGTH / 2))])
    top = float(np.max(body.position[:, 2])) + r
    edge = top + GAP
    mesh = gr.parts.plate((cut, -BLADE_WIDTH / 2, edge), (0.0, BLADE_WIDTH, 0.0),
                          (0.0, 0.0, 8e-3), (4, 4))
    blade = gr.MeshWall(mesh, steel, label="blade",
                        torque_point=(cut, 0.0, edge))
    sim.add_wall(blade)
    travel = edge - float(np.min(body.position[:, 2])) + r  # the edge clears the straw
    blade.motion = gr.Translation((0.0, 0.0, -speed), stop=travel / speed)
    sim.record_walls(every=10)
    return sim, blade, clamps, travel


def cut_through(sim, clamps) -> bool:
    """True when no chain of intact bonds joins the two clamped ends any more."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = len(sim.particles)
    pair = sim.bonds.pair[sim.bonds.intact]
    graph = coo_matrix((np.ones(len(pair)), (pair[:, 0], pair[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    from granum.bonding.api import particle_slots

    ends = [set(label[particle_slots(sim.particles, c, "clamp")].tolist()) for c in clamps]
    return not (ends[0] & ends[1])


def smoothed(travel, force, window=0.1e-3):
    """The force averaged over ``window`` of blade travel (a centred running mean)."""
    if len(force) < 2:
        return force
    step = float(np.median(np.diff(travel)))
    k = max(1, int(round(window / step)))
    return np.convolve(force, np.ones(k) / k, mode="same")


def run(sim, blade, clamps, travel, args, speed=BLADE_SPEED, folder=None):
    dt = sim.dt  # the step the run takes (sim.dt follows the intact bonds, so read it now)
    spheres, bonds = len(sim.particles), len(sim.bonds)  # escaped spheres take their bonds
    with warnings.catch_warnings():
        # spheres of the kerf, cut free, fly off at a few m/s (the strain energy of their
        # bonds); those that leave the domain are removed and counted in statistics["escaped"]
        warnings.simplefilter("ignore", EscapeWarning)
        _common.advance(sim, travel / speed, args, folder)
    h = blade.history
    x = h.time * speed  # blade travel (m)
    force = h.force[:, 2]  # the straw pushes the descending blade up: the cutting force
    energy = float(np.trapezoid(force, x)) if len(force) > 1 else 0.0
    mean = smoothed(x, force)
    records = sim.bonds.records
    summary = {
        "spheres": spheres, "bonds": bonds, "dt_s": dt,
        "steps": sim.step, "blade_speed_m_s": speed,
        "density_kg_m3": float(sim.materials[0].density), "blade_travel_mm": travel * 1e3,
        "peak_force_N": float(force.max()) if len(force) else 0.0,
        "peak_force_0.1mm_mean_N": float(mean.max()) if len(force) else 0.0,
        "travel_at_peak_mm": float(x[np.argmax(mean)] * 1e3) if len(force) else 0.0,
        "cutting_energy_mJ": energy * 1e3,
        # from the records: a freed sphere that leaves the domain takes its bonds with it
        "broken_bonds": len(records["mode"]),
        "broken_tensile": int(np.sum(records["mode"] == 1)),
        "broken_shear": int(np.sum(records["mode"] == 2)),
        "cut_through": cut_through(sim, clamps),
        "escaped": sim.statistics.get("escaped", 0),
        "run_seconds": sim.statistics["wall_seconds"],
    }
    wall_area = np.pi / 4 * (OUTER_DIAMETER**2 - INNER_DIAMETER**2)
    summary["shear_strength_times_wall_area_N"] = SHEAR_STRENGTH * wall_area
    summary["specific_cutting_energy_kJ_m2"] = energy / wall_area / 1e3
    return summary


def plot(sim, blade, summary, path, speed=BLADE_SPEED):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = blade.history
    x = h.time * speed
    force = h.force[:, 2]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 3.8))
    a.plot(x * 1e3, force, lw=0.4, color="0.7", label="sampled every 10 steps")
    a.plot(x * 1e3, smoothed(x, force), color="C0", label="mean over 0.1 mm of travel")
    a.set_xlabel("blade travel (mm)")
    a.set_ylabel("cutting force on the blade (N)")
    a.set_title(f"peak {summary['peak_force_0.1mm_mean_N']:.1f} N (0.1 mm mean), energy "
                f"{summary['cutting_energy_mJ']:.2f} mJ", fontsize=10)
    e = a.twinx()
    e.plot(x * 1e3, np.concatenate([[0.0], np.cumsum(0.5 * (force[1:] + force[:-1])
                                                      * np.diff(x))]) * 1e3, color="C3",
           label="∫F dx (right)")
    e.set_ylabel("∫F dx (mJ)", color="C3")
    e.set_ylim(bottom=0.0)
    lines = a.get_legend_handles_labels()
    more = e.get_legend_handles_labels()
    a.legend(lines[0] + more[0], lines[1] + more[1], fontsize=8, loc="center right")
    records = sim.bonds.records
    order = np.argsort(records["time"], kind="stable")
    t = records["time"][order] * speed * 1e3
    for mode, name in ((1, "tensile"), (2, "shear")):
        chosen = records["mode"][order] == mode
        b.step(np.concatenate([[0.0], t[chosen], [x[-1] * 1e3]]),
               np.concatenate([[0], np.arange(1, chosen.sum() + 1), [chosen.sum()]]),
               where="post", label=name)
    b.set_xlabel("blade travel (mm)")
    b.set_ylabel("broken bonds")
    b.set_title(f"{summary['broken_bonds']} of {summary['bonds']} bonds broken; cut through: "
                f"{summary['cut_through']}", fontsize=10)
    b.legend()
    fig.suptitle(f"Wheat straw Ø {OUTER_DIAMETER * 1e3:.0f} mm, wall "
                 f"{(OUTER_DIAMETER - INNER_DIAMETER) / 2 * 1e3:.1f} mm (E = "
                 f"{YOUNGS_MODULUS / 1e9:.2f} GPa, σ = {TENSILE_STRENGTH / 1e6:.1f} MPa, τ = "
                 f"{SHEAR_STRENGTH / 1e6:.2f} MPa), blade {speed} m/s, density × "
                 f"{summary['density_kg_m3'] / DENSITY:.0f}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    args = _common.arguments(
        __doc__.splitlines()[0], argv,
        speed=(float, BLADE_SPEED, "blade speed (m/s)"),
        **{"density-scale": (float, DENSITY_SCALE, "mass scaling factor of the straw"),
           "damping-ratio": (float, DAMPING_RATIO, "bond damping, a fraction of critical")})
    out = _common.output_folder(args, "stalk_cutting")
    sim, blade, clamps, travel = build(args.threads, args.speed, args.density_scale,
                                       args.damping_ratio)
    _common.add_outputs(sim, every=travel / args.speed / 10,
                        series_every=travel / args.speed / 200)
    summary = run(sim, blade, clamps, travel, args, args.speed, folder=out / "run")
    summary["statistics"] = sim.statistics
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    blade.history.save_csv(out / "blade_history.csv")
    if not args.no_plot and args.steps is None:
        plot(sim, blade, summary, out / "stalk_cutting.png", args.speed)
    print(json.dumps(summary, indent=2, default=float))
    return summary


if __name__ == "__main__":
    main(sys.argv[1:])
