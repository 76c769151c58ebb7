"""A tine pulled through a settled bed of soybeans: draft and vertical force.

A bed of about 3,000 soybeans (Boac et al. 2010 parameters, examples/_common.py) settles in a
steel bin 240 × 100 mm, 55 mm deep. A flat tine 30 mm wide (a triangle mesh plate at a rake
angle of 60° to the travel direction, leaning back) working 30 mm deep is then pulled along the
bin at 0.5 m/s
(a prescribed ``Translation``). The tine's wall history gives the draft (the horizontal
resistance) and the vertical force every millisecond (``granum.analysis.draft_statistics``:
mean, spread and the standard error of the mean over the steady part of the pass), and the
draft power.

    python examples/tillage_tool.py           # about a minute on 2 cores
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

BIN = (0.24, 0.10, 0.10)
BED_DEPTH = 0.055
WIDTH = 0.03
DEPTH = 0.03
RAKE = 60.0  # degrees between the tine face and the travel direction
SPEED = 0.5


def tine():
    """A flat tine: its lower edge at the working depth and 60 mm along the bin, its top
    leaning back against the travel direction at the rake angle (the face lifts the beans).
    Returns the mesh and its corner and edge vectors."""
    rake = math.radians(RAKE)
    bottom = BED_DEPTH - DEPTH
    length = (BIN[2] - bottom) / math.sin(rake)
    up = length * np.array([-math.cos(rake), 0.0, math.sin(rake)])
    across = np.array([0.0, WIDTH, 0.0])
    origin = np.array([0.06, BIN[1] / 2 - WIDTH / 2, bottom])
    return gr.parts.plate(origin, across, up, (3, 8)), origin, across, up


def build(threads=None, seed=5):
    domain = ((0.0, 0.0, 0.0), BIN)
    sim, soy, steel = _common.soybean_simulation(domain, threads=threads, seed=seed)
    sim.add_walls(gr.box_walls((0, 0, 0), BIN, steel, open_top=True))
    mesh, origin, across, up = tine()
    tool = gr.MeshWall(mesh, steel, label="tine", torque_point=origin + 0.5 * across)
    sim.add_wall(tool)
    spacing = 7.6e-3
    sim.fill_lattice((0.004, 0.004, 0.004), (BIN[0] - 0.004, BIN[1] - 0.004, BED_DEPTH + 0.02),
                     spacing, _common.BEAN_RADIUS, soy, jitter=0.3)
    # clear the beans the tine stands in
    p = sim.particles.position
    near = np.zeros(len(p), dtype=bool)
    for a in np.linspace(0, 1, 40):
        for b in np.linspace(0, 1, 10):
            near |= np.linalg.norm(p - (origin + a * up + b * across), axis=1) < 0.006
    sim.remove_particles(near)
    sim.record_walls(interval=1e-3)
    return sim, tool


def run(sim, tool, args, settle=0.35, travel=0.15, folder=None):
    _common.advance(sim, settle, args, folder)
    start = sim.time
    tool.motion = gr.Translation((SPEED, 0.0, 0.0), start=start, stop=start + travel / SPEED)
    _common.advance(sim, travel / SPEED, args, folder)
    steady = start + 0.3 * travel / SPEED  # the tine has built up its surcharge
    stats = (gr.analysis.draft_statistics(tool.history, start=steady, end=sim.time)
             if args.steps is None else None)
    return start, stats


def plot(tool, start, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = tool.history
    keep = h.time >= start
    x = (h.time[keep] - start) * SPEED * 1e3
    fig, a = plt.subplots(figsize=(6, 3.4))
    a.plot(x, -h.force[keep, 0], label="draft (-Fx)")
    a.plot(x, h.force[keep, 2], label="vertical (Fz)")
    a.set_xlabel("tine travel (mm)")
    a.set_ylabel("force on the tine (N)")
    a.set_title(f"Tine {WIDTH * 1e3:.0f} mm wide, {DEPTH * 1e3:.0f} mm deep, rake {RAKE:.0f}°, "
                f"{SPEED} m/s")
    a.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    args = _common.arguments(__doc__.splitlines()[0], argv)
    out = _common.output_folder(args, "tillage_tool")
    sim, tool = build(args.threads)
    _common.add_outputs(sim, every=0.02, series_every=0.002)
    start, stats = run(sim, tool, args, folder=out / "run")
    summary = {"particles": len(sim.particles), "statistics": sim.statistics}
    if stats is not None:
        summary.update({name: vars(value) for name, value in stats.items()})
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    tool.history.save_csv(out / "tine_history.csv")
    if not args.no_plot and args.steps is None:
        plot(tool, start, out / "tillage_tool.png")
    print(json.dumps(summary, indent=2, default=float))
    return summary


if __name__ == "__main__":
    main(sys.argv[1:])
