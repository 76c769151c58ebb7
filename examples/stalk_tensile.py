"""Tensile test of a bonded maize-stalk segment: a stiff rind around a soft pith, pulled apart.

A segment 20 mm long of a pithy stalk 6 mm across (granum.bonding.stem, solid, spheres of
0.5 mm radius, hexagonally staggered sections) has its outer ring of spheres labelled rind and
the rest pith. Bonds take a law per pair of materials (the per-pair parameters of the bonded
particle model): rind-rind Timoshenko beam bonds with E = 10 GPa, in the 6-16 GPa Al-Zube, Sun,
Robertson & Cook (2018, "The elastic modulus for maize stems", Plant Methods 14:11) measured on
maize rind; pith-pith and rind-pith bonds 100 times softer and weaker (illustrative: the pith is
a soft foam). Strengths (illustrative): rind 50 MPa in tension, 25 MPa in shear, Weibull
modulus 8 (seeded); pith 0.5 / 0.25 MPa.

The spheres of the first and last 2 mm are the grips (``fix_particles``): one held, the other
pulled along the axis at 0.1 m/s until the segment breaks. The pull force is the load the bonds
and contacts put on the moving grip's spheres; stress = force / the stalk's section π D²/4,
strain = grip travel / gauge length.

What the run gives: the stress-strain curve, the segment's apparent Young's modulus (the slope
of the first part) against the bond modulus (a bonded packing is softer than its bonds, the
ratio is what a calibration of the model fixes), the tensile strength, the broken bonds by mode
and where the segment broke.

    python examples/stalk_tensile.py          # under a minute after compiling
"""

from __future__ import annotations

import json
import math
import sys

import numpy as np

import granum as gr

try:
    from . import _common
except ImportError:  # run as a script
    import _common

LENGTH, DIAMETER, SPHERE = 20e-3, 6e-3, 0.5e-3
GRIP = 2e-3
SPEED = 0.1  # m/s, the moving grip
RIND = dict(youngs_modulus=10e9, poisson_ratio=0.3, tensile_strength=50e6,
            shear_strength=25e6, strength_distribution="weibull", strength_spread=8.0)
SOFTER = 100.0  # pith and rind-pith bonds: this many times softer and weaker
DENSITY = 1000.0  # kg/m³ of a sphere (a green stalk)
MASS_DAMPING = 2e4  # 1/s: quasi-static pull


def pith_law() -> gr.BeamBond:
    values = dict(RIND)
    for key in ("youngs_modulus", "tensile_strength", "shear_strength"):
        values[key] = RIND[key] / SOFTER
    return gr.BeamBond(**values)


def build(threads=None, seed=3):
    stalk = gr.bonding.stem(length=LENGTH, outer_diameter=DIAMETER, sphere_radius=SPHERE)
    position = np.asarray(stalk.position)
    margin = 2e-3
    sim = gr.Simulation(domain=gr.Box((-margin, -DIAMETER, -DIAMETER),
                                      (LENGTH + 5 * margin, DIAMETER, DIAMETER)),
                        gravity=(0.0, 0.0, 0.0), threads=threads, seed=seed)
    rind = sim.add_material(gr.Material("rind", DENSITY, RIND["youngs_modulus"], 0.3))
    pith = sim.add_material(gr.Material("pith", DENSITY, RIND["youngs_modulus"] / SOFTER, 0.3))
    sim.set_default_interaction(restitution=0.3, friction=0.5)
    outer = np.asarray(stalk.group) == gr.bonding.RIND
    ids = np.empty(len(position), dtype=np.int64)
    ids[outer] = sim.add_particles(position[outer], SPHERE, rind)
    ids[~outer] = sim.add_particles(position[~outer], SPHERE, pith)
    tolerance = 0.1
    sim.add_bonds(gr.BeamBond(**RIND), materials="rind", tolerance=tolerance)
    sim.add_bonds(pith_law(), materials="pith", tolerance=tolerance)
    sim.add_bonds(pith_law(), materials=("rind", "pith"), tolerance=tolerance)
    sim.bonds.mass_damping = MASS_DAMPING
    x = position[:, 0]
    held, pulled = ids[x < GRIP], ids[x > x.max() - GRIP]
    sim.fix_particles(held)
    sim.fix_particles(pulled, velocity=(SPEED, 0.0, 0.0))
    return sim, pulled, float(x.max() - x.min() - 2 * GRIP)


def run(sim, pulled, gauge, args, strain_to=0.02, folder=None):
    state = sim.particles
    record = {"strain": [], "stress": []}
    area = math.pi * DIAMETER**2 / 4
    start = sim.time

    def watch(simulation):
        slots = np.isin(state.ids, pulled)
        record["strain"].append(SPEED * (simulation.time - start) / gauge)
        record["stress"].append(-float(state.force[slots, 0].sum()) / area)

    sim.add_callback(watch, every=max(int(2e-6 / sim.dt), 1))
    _common.advance(sim, strain_to * gauge / SPEED, args, folder)
    return np.asarray(record["strain"]), np.asarray(record["stress"])


def figures(sim, strain, stress):
    peak = int(np.argmax(stress))
    early = (stress > 0.05 * stress[peak]) & (stress < 0.5 * stress[peak])
    early[peak:] = False
    modulus = float(np.polyfit(strain[early], stress[early], 1)[0]) if early.sum() >= 3 \
        else math.nan
    records = sim.bonds.records
    point = records["point"]
    return {"apparent_youngs_GPa": modulus * 1e-9,
            "rind_bond_youngs_GPa": RIND["youngs_modulus"] * 1e-9,
            "tensile_strength_MPa": float(stress[peak]) * 1e-6,
            "strain_at_peak": float(strain[peak]),
            "broken_bonds": {"total": sim.bonds.broken_count,
                             "tensile": int(np.sum(records["mode"] == 1)),
                             "shear": int(np.sum(records["mode"] == 2))},
            "break_position_mm": (float(np.median(point[:, 0])) * 1e3 if len(point)
                                  else None)}


def plot(strain, stress, summary, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, a = plt.subplots(figsize=(6, 3.6))
    a.plot(strain * 100, stress * 1e-6)
    a.set_xlabel("strain (%)")
    a.set_ylabel("stress on the section (MPa)")
    a.set_title(f"Bonded maize-stalk segment in tension: E = "
                f"{summary['apparent_youngs_GPa']:.2f} GPa, strength "
                f"{summary['tensile_strength_MPa']:.1f} MPa", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    args = _common.arguments(__doc__.splitlines()[0], argv)
    out = _common.output_folder(args, "stalk_tensile")
    sim, pulled, gauge = build(args.threads)
    duration = 0.02 * gauge / SPEED
    sim.add_output(gr.io.ParticleVTK(every=duration / 10))  # no walls: the grips hold it
    sim.add_output(gr.io.BondVTK(every=duration / 10))
    sim.add_output(gr.io.SeriesCSV(every=duration / 200))
    strain, stress = run(sim, pulled, gauge, args, folder=out / "run")
    summary = {"particles": len(sim.particles), "bonds": len(sim.bonds), "dt": sim.dt,
               "gauge_length_mm": gauge * 1e3}
    if args.steps is None:
        summary.update(figures(sim, strain, stress))
        np.savetxt(out / "stress_strain.csv", np.column_stack([strain, stress]),
                   delimiter=",", header="strain,stress_Pa", comments="")
        if not args.no_plot:
            plot(strain, stress, summary, out / "stalk_tensile.png")
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    print(json.dumps(summary, indent=2, default=float))
    return summary


if __name__ == "__main__":
    main(sys.argv[1:])
