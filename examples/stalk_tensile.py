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

The case file examples/stalk_tensile.yaml holds the model; this script checks it against the
parameters above, runs it, measures and plots.

    python examples/stalk_tensile.py          # a few minutes on 2 cores
    granum run examples/stalk_tensile.yaml    # the case alone: frames, series.csv
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

import granum as gr

try:
    from . import _common
except ImportError:  # run as a script
    import _common

DIAMETER = 6e-3  # the case file's stalk
GRIP = 2e-3  # length of each grip (the case file's fixed regions)
SPEED = 0.1  # m/s, the moving grip (the case file)
RIND = dict(youngs_modulus=10e9, tensile_strength=50e6, shear_strength=25e6)
SOFTER = 100.0  # pith and rind-pith bonds: this many times softer and weaker


CASE = Path(__file__).with_name("stalk_tensile.yaml")


def build(threads=None):
    """The case (examples/stalk_tensile.yaml), checked against the parameters above; returns
    the simulation, the ids of the pulled grip and the gauge length (between the grips)."""
    sim = gr.Simulation.from_case(CASE)
    if threads is not None:
        sim.threads = threads
    rind, pith = sim.bonds.laws[0], sim.bonds.laws[1]
    for key in ("youngs_modulus", "tensile_strength", "shear_strength"):
        if getattr(rind, key) != RIND[key] or getattr(pith, key) != RIND[key] / SOFTER:
            raise ValueError(f"{CASE.name}: the bonds' {key} is not the one of this script")
    state = sim.particles
    pulled = np.sort(state.ids[(state.inv_mass == 0.0) & (state.velocity[:, 0] > 0.0)])
    x = state.position[:, 0]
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
    strain, stress = run(sim, pulled, gauge, args, folder=out / "run")
    summary = {"particles": len(sim.particles), "bonds": len(sim.bonds), "dt": sim.dt,
               "gauge_length_mm": gauge * 1e3}
    if args.steps is None:
        summary.update(figures(sim, strain, stress))
        np.savetxt(out / "stress_strain.csv", np.column_stack([strain, stress]),
                   delimiter=",", header="strain,stress_Pa", comments="")
        if not args.no_plot:
            plot(strain, stress, summary, out / "stalk_tensile.png")
    return _common.write_summary(out, summary)


if __name__ == "__main__":
    main(sys.argv[1:])
