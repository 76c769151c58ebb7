"""A rotating drum half-filled with two labelled sets of soybeans: dynamic angle of repose and
Lacey mixing index over time.

A closed steel drum (radius 70 mm, length 40 mm, a triangle mesh from ``granum.walls.parts``)
holds about 500 soybeans (Boac et al. 2010 parameters, examples/_common.py), the left half
labelled one species and the right half the other — the same beans, told apart only by their
ids. The drum turns at 20 rpm (a prescribed ``Rotation`` about its axis; the contact velocity
is the wall's surface speed). Every 0.25 s the free surface's slope
(``granum.analysis.drum_surface_angle``) and the Lacey index of the two labels over a grid of
samples (``granum.analysis.lacey_index``) are recorded: the angle settles to the dynamic angle
of repose within half a turn while the index climbs from 0 (segregated) towards 1.

    python examples/rotating_drum.py          # 2 turns, about two minutes on 2 cores

The run itself (particle and drum frames for ParaView, series.csv, checkpoint, summary.json)
goes to out/examples/rotating_drum/run/, as ``granum run`` writes it.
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

RADIUS = 0.07
LENGTH = 0.04
RPM = 20.0


def build(threads=None, seed=4):
    domain = ((-0.075, -0.025, -0.075), (0.075, 0.025, 0.075))
    sim, soy, steel = _common.soybean_simulation(domain, threads=threads, seed=seed)
    drum = gr.MeshWall(gr.parts.drum((0, 0, 0), (0, 1, 0), RADIUS, LENGTH, segments=72),
                       steel, label="drum")
    sim.add_wall(drum)
    spacing = 7.6e-3
    half = LENGTH / 2 - 0.0036
    sim.fill_lattice((-RADIUS, -half, -RADIUS), (RADIUS, half, 0.012), spacing,
                     _common.BEAN_RADIUS, soy, jitter=0.3)
    p = sim.particles.position
    sim.remove_particles(np.hypot(p[:, 0], p[:, 2]) > RADIUS - 0.0045)
    p = sim.particles.position
    left_ids = set(sim.particles.ids[p[:, 0] < 0].tolist())
    return sim, drum, left_ids


def measure(sim, left_ids):
    s = sim.particles
    label = np.isin(s.ids, list(left_ids))
    angle = gr.analysis.drum_surface_angle(s.position, s.radius, (0, 0, 0), axis=(0, 1, 0),
                                           bin_width=4 * float(s.radius.mean()))
    lacey = gr.analysis.lacey_index(s.position, label, (-RADIUS, -LENGTH / 2, -RADIUS),
                                    (RADIUS, LENGTH / 2, RADIUS), (7, 1, 7), min_particles=8)
    return angle, lacey.M


def run(sim, drum, left_ids, args, settle=0.3, turns=2.0, every=0.25, folder=None):
    _common.advance(sim, settle, args, folder)
    start = sim.time
    drum.motion = gr.Rotation((0, 1, 0), rpm=RPM, start=start)
    series = {"time": [], "angle": [], "lacey": []}
    total = turns * 60.0 / RPM
    while sim.time - start < total - 1e-9:
        _common.advance(sim, every, args, folder)
        angle, lacey = measure(sim, left_ids)
        series["time"].append(sim.time - start)
        series["angle"].append(angle)
        series["lacey"].append(lacey)
        if args.steps is not None:
            break
    return series


def plot(series, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, a = plt.subplots(figsize=(6, 3.4))
    t = np.asarray(series["time"]) * RPM / 60.0
    a.plot(t, series["angle"], "o-", color="tab:blue")
    a.set_xlabel("drum turns")
    a.set_ylabel("dynamic angle of repose (°)", color="tab:blue")
    b = a.twinx()
    b.plot(t, series["lacey"], "s-", color="tab:red")
    b.set_ylabel("Lacey mixing index", color="tab:red")
    b.set_ylim(0, 1.05)
    a.set_title(f"Soybeans in a {2 * RADIUS * 1e3:.0f} mm drum at {RPM:.0f} rpm")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    args = _common.arguments(__doc__.splitlines()[0], argv,
                             turns=(float, 2.0, "drum turns to simulate"))
    out = _common.output_folder(args, "rotating_drum")
    sim, drum, left_ids = build(args.threads)
    _common.add_outputs(sim)
    series = run(sim, drum, left_ids, args, turns=args.turns, folder=out / "run")
    late = [a for t, a in zip(series["time"], series["angle"], strict=True)
            if t > 0.5 * 60 / RPM]
    summary = {"particles": len(sim.particles), "rpm": RPM,
               "dynamic_angle": float(np.mean(late)) if late else None,
               "lacey_final": series["lacey"][-1] if series["lacey"] else None,
               "series": series, "statistics": sim.statistics,
               "drum_torque_mean": (float(np.mean(drum.history.torque[:, 1]))
                                    if len(drum.history) else None)}
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    if not args.no_plot and args.steps is None:
        plot(series, out / "rotating_drum.png")
    print(json.dumps({k: v for k, v in summary.items() if k != "series"}, indent=2,
                     default=float))
    return summary


if __name__ == "__main__":
    main(sys.argv[1:])
