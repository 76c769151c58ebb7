"""Discharge of a flat-bottomed hopper for several orifice diameters (Beverloo's law).

A cylindrical silo (inner diameter 70 mm, a triangle mesh from ``granum.walls.parts``) with a
flat bottom and a central circular orifice is filled with 4 mm glass beads while a gate plate
(a mesh wall) closes the orifice. Once the beads have settled the gate slides away (a
prescribed ``Translation`` at 1 m/s); an ``Outlet`` below the hopper deletes the beads that
fall out and counts their mass. The steady discharge rate
(``granum.analysis.mass_flow_rate``) is compared for several orifices with Beverloo et al.
(1961, Chem. Eng. Sci. 15:260)

    W = C ρ_b √g (D₀ - k d)^{5/2},   C ≈ 0.55–0.65,  k ≈ 1.3–2.9,

with the bulk density ρ_b measured in the settled bed (``granum.analysis.packing``).
``examples/beverloo.py`` runs a longer sweep and fits C, k and the exponent.

    python examples/hopper_discharge.py                    # 3 orifices, about 4 minutes
    python examples/hopper_discharge.py --orifices 20,24   # mm

Orifices below about 4.5 bead diameters (18 mm) jam within a few tenths of a second: an arch
forms over the orifice, as in experiments.
"""

from __future__ import annotations

import json
import sys

import numpy as np

import granum as gr

try:
    from . import _common
except ImportError:  # run as a script
    import _common

SILO_DIAMETER = 0.07
SILO_HEIGHT = 0.10
BOTTOM = 0.03  # height of the hopper floor (m)
FILL_HEIGHT = 0.07
BEAD = gr.Uniform(1.9e-3, 2.1e-3)
GLASS = dict(density=2500.0, youngs_modulus=1e7, poisson_ratio=0.3)  # stiffness scaled down
BEAD_BEAD = dict(restitution=0.5, friction=0.4, rolling_friction=0.02)


def build(orifice, threads=None, seed=3, friction=0.4):
    half = max(0.05, SILO_DIAMETER / 2 + 0.01)
    domain = ((-half, -half, 0.0), (half, half, BOTTOM + SILO_HEIGHT + 0.005))
    sim = gr.Simulation(domain=gr.Box(*domain), threads=threads, seed=seed,
                        contact=gr.ContactModel(**_common.CONTACT))
    glass = sim.add_material(gr.Material("glass", **GLASS))
    steel = sim.add_material(gr.Material("steel", **_common.STEEL))
    sim.set_interaction(glass, glass, **dict(BEAD_BEAD, friction=friction))
    sim.set_interaction(glass, steel, restitution=0.5, friction=0.3, rolling_friction=0.02)
    hopper = gr.MeshWall(gr.parts.flat_bottom_hopper(SILO_DIAMETER, SILO_HEIGHT, orifice,
                                                     center=(0, 0, BOTTOM), segments=64),
                         steel, label="hopper")
    gate = gr.MeshWall(gr.parts.rectangle((0, 0, BOTTOM - 0.0005), (0, 0, 1),
                                          (orifice + 0.01, orifice + 0.01)), steel, label="gate")
    sim.add_walls([hopper, gate])
    spacing = 4.3e-3
    lower = (-SILO_DIAMETER / 2, -SILO_DIAMETER / 2, BOTTOM + 0.0025)
    upper = (SILO_DIAMETER / 2, SILO_DIAMETER / 2, BOTTOM + 0.0025 + FILL_HEIGHT)
    sim.fill_lattice(lower, upper, spacing, BEAD, glass, jitter=0.4)
    rho = np.hypot(sim.particles.position[:, 0], sim.particles.position[:, 1])
    sim.remove_particles(rho > SILO_DIAMETER / 2 - 2.4e-3)
    outlet = sim.add_outlet(gr.Outlet(gr.BoxRegion((-half, -half, 0.0), (half, half, 0.012)),
                                      interval=2e-3))
    return sim, gate, outlet


def discharge(orifice, args, settle=0.3, duration=0.5, friction=0.4, folder=None):
    """Settle, open, discharge; returns a dict of the measured figures. With ``folder`` the
    run's frames, series (with the outlet's mass and flow rate), checkpoint and summary.json
    go there, as ``granum run`` writes them."""
    sim, gate, outlet = build(orifice, args.threads, friction=friction)
    if folder is not None:
        _common.add_outputs(sim, every=0.02, series_every=0.005)
    _common.advance(sim, settle, args, folder)
    s = sim.particles
    region = gr.CylinderRegion((0, 0, BOTTOM + 0.01), (0, 0, 1), SILO_DIAMETER / 2 - 0.006,
                               0.03)
    bulk = gr.analysis.packing(s.position, s.radius, s.mass, region).bulk_density
    # the gate slides at 1 m/s until it has cleared the orifice
    travel = max(0.05, orifice + 0.02)
    gate.motion = gr.Translation((1.0, 0, 0), start=sim.time, stop=sim.time + travel)
    opened = sim.time
    _common.advance(sim, duration, args, folder)
    history = outlet.history
    out = {"orifice": orifice, "bulk_density": bulk, "particles": int(len(s)),
           "time": (history["time"] - opened).tolist(), "mass": history["mass"].tolist(),
           "mean_diameter": 2 * float(np.mean(sim.particles.radius)) if len(sim.particles)
           else 4e-3, "statistics": sim.statistics}
    if args.steps is None:
        flow = gr.analysis.mass_flow_rate(history["time"], history["mass"])
        out.update(rate=flow.rate, r_squared=flow.r_squared, window=flow.window)
    return out


def plot(results, fit, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.4))
    for r in results:
        a.plot(r["time"], np.asarray(r["mass"]) * 1e3, label=f"D₀ = {r['orifice'] * 1e3:.0f} mm")
    a.set_xlabel("time since opening (s)")
    a.set_ylabel("discharged mass (g)")
    a.legend()
    d0 = np.array([r["orifice"] for r in results])
    w = np.array([r["rate"] for r in results])
    b.plot(d0 * 1e3, w * 1e3, "o", label="granum")
    if fit is not None:
        xs = np.linspace(d0.min() * 0.9, d0.max() * 1.1, 50)
        rho = np.mean([r["bulk_density"] for r in results])
        d = np.mean([r["mean_diameter"] for r in results])
        b.plot(xs * 1e3, [gr.analysis.beverloo_rate(x, d, rho, fit["C"], fit["k"]) * 1e3
                          for x in xs], "-",
               label=f"Beverloo: C = {fit['C']:.2f}, k = {fit['k']:.2f}")
    b.set_xlabel("orifice diameter D₀ (mm)")
    b.set_ylabel("mass flow rate (g/s)")
    b.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def sweep(orifices, args, out=None, **options):
    results = [discharge(o, args, folder=None if out is None else out / f"run_{o * 1e3:.0f}mm",
                         **options) for o in orifices]
    fit = None
    if args.steps is None and len(results) >= 3:
        rho = float(np.mean([r["bulk_density"] for r in results]))
        d = float(np.mean([r["mean_diameter"] for r in results]))
        fit = gr.analysis.fit_beverloo([r["orifice"] for r in results],
                                       [r["rate"] for r in results], d, rho)
    return results, fit


def main(argv=None):
    args = _common.arguments(__doc__.splitlines()[0], argv,
                             orifices=(str, "18,22,26", "orifice diameters (mm), comma separated"))
    out = _common.output_folder(args, "hopper_discharge")
    orifices = [float(x) * 1e-3 for x in args.orifices.split(",")]
    results, fit = sweep(orifices, args, out)
    summary = {"results": [{k: v for k, v in r.items() if k not in ("time", "mass")}
                           for r in results], "beverloo_fit": fit}
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    if not args.no_plot and args.steps is None:
        plot(results, fit, out / "hopper_discharge.png")
    print(json.dumps(summary, indent=2, default=float))
    return results, fit


if __name__ == "__main__":
    main(sys.argv[1:])
