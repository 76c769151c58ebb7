"""Three-point bending of a wheat straw modelled as a chain of spheres joined by beam bonds.

A wheat straw internode (outer diameter 4 mm, wall 0.4 mm, illustrative dimensions) lies on two
steel rollers 80.8 mm apart; a third roller presses its middle down at 20 mm/s until it breaks.
The straw's wall material is that O'Dogherty, Huber, Dyson & Marshall (1995, "A study of the
physical and mechanical properties of wheat straw", J. Agric. Eng. Res. 62:133-142) measured:
Young's modulus 4.76-6.58 GPa by transverse loading (here the middle, 5.67 GPa) and tensile
strength 21.2-31.2 MPa (here 26 MPa, taken as the strength of the outer fibres in bending).

The case file examples/straw_bending.yaml holds the model; this script checks its derived values,
runs it, measures and plots. One sphere per section (radius 2 mm, the straw's outer radius;
centres 4.04 mm apart: a gapped packing one sphere wide, granum.bonding.gapped, so that
neighbours do not touch and only their bond acts) and a Timoshenko beam bond between neighbours
(granum.BeamBond). A bond's section is a solid disc of radius 2 mm; its Young's modulus is set so
that the bond's flexural rigidity is the straw tube's, E_b I_b = E I_tube, and its strength so
that it breaks at the tube's breaking moment M = σ I_tube / (D/2): the chain bends like the
tube (its axial and shear stiffness are then not the tube's, which three-point bending barely
sees). The linear density is the tube's (wall density 800 kg/m³). Mass-proportional damping
(γ = 2e4 1/s, a damping ratio of ~3 % in the first mode) keeps the test quasi-static.

What the run gives: the force on the loading roller against the deflection of the middle
sphere; the bending stiffness from its slope, as an apparent Young's modulus
E = k L³ / (48 I_tube) (Euler–Bernoulli, simply supported, central load) to compare with the
published range; the break force against the beam-theory value F = 4 M / L.

    python examples/straw_bending.py          # about a minute on 2 cores
    granum run examples/straw_bending.yaml    # the case alone: frames, series.csv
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

OUTER, WALL = 4e-3, 0.4e-3  # straw outer diameter and wall thickness (m)
YOUNGS, STRENGTH = 5.67e9, 26e6  # O'Dogherty et al. 1995, middle of the measured ranges
WALL_DENSITY = 800.0  # kg/m³ of the straw wall
SECTIONS = 25  # spheres in the chain (the case file)
SPACING_FACTOR = 2.02  # centre spacing / sphere radius: a small gap, no contact law
SPEED = 0.02  # loading roller (m/s), as in the case file


def tube_inertia() -> float:
    inner = OUTER - 2 * WALL
    return math.pi * (OUTER**4 - inner**4) / 64.0


CASE = Path(__file__).with_name("straw_bending.yaml")


def derived_parameters() -> dict:
    """What the case file's bond and sphere values follow from (module docstring), to check
    them against: the bond modulus and strength that give the chain the tube's flexural
    rigidity and breaking moment, the sphere density that gives it the tube's mass per
    length."""
    radius = OUTER / 2
    inner = OUTER - 2 * WALL
    tube_area = math.pi * (OUTER**2 - inner**2) / 4
    bond_inertia = math.pi * radius**4 / 4
    ratio = tube_inertia() / bond_inertia
    return {"bond_youngs_modulus": YOUNGS * ratio,
            "bond_tensile_strength": STRENGTH * ratio,  # R̄ = D/2: (R̄ / (D/2)) = 1
            "sphere_density": WALL_DENSITY * tube_area * SPACING_FACTOR * radius
            / (4 / 3 * math.pi * radius**3)}


def build(threads=None):
    """The case (examples/straw_bending.yaml), checked against the derivation."""
    sim = gr.Simulation.from_case(CASE)
    if threads is not None:
        sim.threads = threads
    law = sim.bonds.laws[0]
    derived = derived_parameters()
    for name, value in (("bond_youngs_modulus", law.youngs_modulus),
                        ("bond_tensile_strength", law.tensile_strength),
                        ("sphere_density", sim.materials[0].density)):
        if abs(value / derived[name] - 1.0) > 1e-4:  # the case file rounds to 5 digits
            raise ValueError(f"{CASE.name}: {name} = {value} but the straw gives "
                             f"{derived[name]:.5g}")
    nose = next(w for w in sim.walls if w.label == "loading_roller")
    supports = [w for w in sim.walls if w.label.startswith("support")]
    span = abs(float(supports[1].base[0] - supports[0].base[0]))
    sim.record_walls(interval=2e-5)
    return sim, nose, np.sort(sim.particles.ids), span


def run(sim, nose, ids, args, settle=2e-3, travel=2.5e-3, folder=None):
    """Settle on the supports, then press (the roller's motion starts at ``settle``, in the
    case file)."""
    middle = int(ids[SECTIONS // 2])
    record = {"time": [], "deflection": []}
    state = sim.particles

    def watch(simulation):
        record["time"].append(simulation.time)
        record["deflection"].append(-state.position[state.index_of(middle), 2])

    _common.advance(sim, settle, args, folder)  # the straw settles on its supports
    rest = float(state.position[state.index_of(middle), 2])
    sim.add_callback(watch, every=max(int(2e-5 / sim.dt), 1))
    start = nose.motion.start
    _common.advance(sim, travel / SPEED, args, folder)
    deflection = np.asarray(record["deflection"]) + rest
    h = nose.history
    force = np.interp(record["time"], h.time, h.force[:, 2]) if len(h.time) else np.zeros(0)
    return start, np.asarray(record["time"]), deflection, force


def figures(deflection, force, span, breaks):
    """Slope of the loading branch (10-60 % of the peak), apparent E, peak and break force."""
    peak = int(np.argmax(force)) if force.size else 0
    loading = slice(0, peak + 1)
    f, d = force[loading], deflection[loading]
    window = (f >= 0.1 * force[peak]) & (f <= 0.6 * force[peak])
    slope = float(np.polyfit(d[window], f[window], 1)[0]) if window.sum() >= 3 else math.nan
    apparent = slope * span**3 / (48.0 * tube_inertia())
    moment = STRENGTH * tube_inertia() / (OUTER / 2)
    return {"span_mm": span * 1e3, "stiffness_N_per_mm": slope * 1e-3,
            "apparent_youngs_GPa": apparent * 1e-9,
            "published_youngs_GPa": [4.76, 6.58],
            "expected_stiffness_N_per_mm": 48 * YOUNGS * tube_inertia() / span**3 * 1e-3,
            "peak_force_N": float(force[peak]) if force.size else math.nan,
            "deflection_at_peak_mm": float(deflection[peak]) * 1e3 if force.size else math.nan,
            "beam_theory_break_force_N": 4 * moment / span,
            # the chain has no bond at mid-span: its most loaded bonds sit half a spacing to
            # either side, under the moment F (span - spacing)/4
            "chain_break_force_N": 4 * moment / (span - SPACING_FACTOR * OUTER / 2),
            "broken_bonds": breaks}


def plot(deflection, force, summary, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, a = plt.subplots(figsize=(6, 3.6))
    a.plot(deflection * 1e3, force, label="granum: force on the loading roller")
    k = summary["expected_stiffness_N_per_mm"]
    top = summary["beam_theory_break_force_N"]
    a.plot([0, top / k], [0, top], "--", label=f"beam theory, E = {YOUNGS * 1e-9:.2f} GPa")
    a.axhline(top, color="grey", lw=0.8, ls=":", label="beam theory break force 4M/L")
    a.axhline(summary["chain_break_force_N"], color="grey", lw=0.8, ls="--",
              label="the chain's break force 4M/(L - s)")
    a.set_xlabel("mid-span deflection (mm)")
    a.set_ylabel("force (N)")
    a.set_title(f"Wheat straw, three-point bending over {summary['span_mm']:.1f} mm")
    a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    args = _common.arguments(__doc__.splitlines()[0], argv)
    out = _common.output_folder(args, "straw_bending")
    sim, nose, ids, span = build(args.threads)
    start, time, deflection, force = run(sim, nose, ids, args, folder=out / "run")
    breaks = {"total": sim.bonds.broken_count,
              "first_break_s": (float(sim.bonds.records["time"][0] - start)
                                if len(sim.bonds.records["time"]) else None)}
    summary = {"particles": len(sim.particles), "bonds": len(sim.bonds), "dt": sim.dt}
    if args.steps is None:
        summary.update(figures(deflection, force, span, breaks))
        np.savetxt(out / "force_deflection.csv", np.column_stack([time - start, deflection,
                                                                   force]),
                   delimiter=",", header="time_s,deflection_m,force_N", comments="")
        if not args.no_plot:
            plot(deflection, force, summary, out / "straw_bending.png")
    return _common.write_summary(out, summary)


if __name__ == "__main__":
    main(sys.argv[1:])
