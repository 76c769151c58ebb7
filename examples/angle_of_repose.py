"""Angle of repose of soybeans by lifting a cylinder.

A steel cylinder (inner diameter 70 mm) stands on a circular base (a mesh disc of 60 mm
radius covered with a layer of glued beans, as in the fixed-base method of heap tests: beans
that run over its edge fall off and are deleted by an outlet below) and is filled with about
seven hundred soybeans (Boac et al. 2010 parameters, see examples/_common.py, with
elastic–plastic rolling resistance).
Once they have settled the cylinder is lifted at 0.05 m/s (a prescribed ``Translation``) and
the beans slump into a heap on the base. The angle of repose is fitted to the heap's free
surface on both sides (``granum.analysis.angle_of_repose``). Boac et al. report a bulk angle of
repose of about 25° for soybeans.

    python examples/angle_of_repose.py                 # about a minute on 2 cores; PNG + JSON
    python examples/angle_of_repose.py --friction 0.2  # a smoother bean: a flatter heap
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

RADIUS = 0.035
HEIGHT = 0.16
BASE_RADIUS = 0.06
DOMAIN = ((-0.1, -0.1, -0.05), (0.1, 0.1, 0.22))


def build(friction=0.45, threads=None, rows=20, seed=1):
    bean_bean = dict(_common.BEAN_BEAN, friction=friction)
    sim, soy, steel = _common.soybean_simulation(DOMAIN, threads=threads, seed=seed,
                                                 bean_bean=bean_bean)
    sim.add_wall(gr.MeshWall(gr.parts.disc((0, 0, 0), (0, 0, 1), BASE_RADIUS, segments=48),
                             steel, label="base"))
    # beans falling off the base are deleted at once (a free-falling bean would force
    # neighbour-list rebuilds every few steps)
    sim.add_outlet(gr.Outlet(gr.BoxRegion(DOMAIN[0], (DOMAIN[1][0], DOMAIN[1][1], -0.004)),
                             interval=1e-3))
    # a rough base: one layer of beans glued to the disc (they never move: zero inverse mass
    # and inertia), as heap tests glue particles to the base so that the heap cannot slide
    step = 6.9e-3
    grid = np.arange(-BASE_RADIUS, BASE_RADIUS + 1e-9, step)
    gx, gy = np.meshgrid(grid, grid)
    keep = np.hypot(gx, gy) <= BASE_RADIUS - 3.3e-3
    glued = np.column_stack([gx[keep], gy[keep], np.full(keep.sum(), 3.3e-3)])
    ids = sim.add_particles(glued, 3.3e-3, soy)
    frozen = np.isin(sim.particles.ids, ids)
    sim.particles.inv_mass[frozen] = 0.0
    sim.particles.inv_inertia[frozen] = 0.0
    cylinder = gr.CylinderWall((0, 0, 0), (0, 0, 1), RADIUS, HEIGHT, steel)
    sim.add_wall(cylinder)
    side = 2 * RADIUS / np.sqrt(2) - 0.002  # the inscribed square
    spacing = 0.0077
    sim.fill_lattice((-side / 2, -side / 2, 0.008), (side / 2, side / 2, 0.008 + rows * spacing),
                     spacing, _common.BEAN_RADIUS, soy, jitter=0.4)
    return sim, cylinder


def run(sim, cylinder, args, settle=0.5, lift_speed=0.05, lift=0.13, after=0.5, folder=None):
    _common.advance(sim, settle, args, folder)
    cylinder.motion = gr.Translation((0, 0, lift_speed), start=sim.time)
    _common.advance(sim, lift / lift_speed + after, args, folder)
    s = sim.particles
    heap = (s.position[:, 2] > 0.0) & (s.inv_mass > 0)  # free beans on the base
    return gr.analysis.angle_of_repose(s.position[heap], s.radius[heap],
                                       center=(0.0, 0.0, 0.0), base=0.0066)


def plot(result, path, friction):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.2))
    for side, sign, colour in (("left", -1, "tab:blue"), ("right", 1, "tab:orange")):
        x, z = result.points[side]
        slope, intercept = result.lines[side]
        ax.plot(sign * x * 1e3, z * 1e3, "o", ms=3, color=colour)
        xs = np.linspace(0, x.max() if len(x) else 0, 10)
        angle = getattr(result, side)
        ax.plot(sign * xs * 1e3, (slope * xs + intercept) * 1e3, "-", color=colour,
                label=f"{side}: {angle:.1f}°")
    ax.set_xlabel("distance from the heap axis (mm)")
    ax.set_ylabel("free surface height (mm)")
    ax.set_title(f"Soybean heap, μ = {friction}: angle of repose {result.mean:.1f}°")
    ax.set_aspect("equal")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    args = _common.arguments(__doc__.splitlines()[0], argv,
                             friction=(float, 0.45, "bean-bean friction coefficient"))
    out = _common.output_folder(args, "angle_of_repose")
    sim, cylinder = build(args.friction, args.threads)
    _common.add_outputs(sim)
    result = run(sim, cylinder, args, folder=out / "run")
    summary = {"friction": args.friction, "angle_left": result.left,
               "angle_right": result.right, "angle": result.mean, "particles": len(sim.particles),
               "simulated_time": sim.time, "statistics": sim.statistics}
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    if not args.no_plot and args.steps is None:
        plot(result, out / "angle_of_repose.png", args.friction)
    print(json.dumps(summary, indent=2, default=float))
    return result


if __name__ == "__main__":
    main(sys.argv[1:])
