"""Reading a run back in Python: the hopper discharge of examples/hopper_discharge.yaml.

    granum run examples/hopper_discharge.yaml --out out/hopper_discharge
    python examples/read_run.py out/hopper_discharge

prints what the run holds (the series with its units, frames, wall loads), then measures from
the frames the discharge through the orifice, the time beads spend in the silo and the path of
a few beads. The page docs/examples/reading_a_run.md walks through the same calls with the
figures of a run; this script works on a run still in progress too (it reads what is there).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

import granum as gr
from granum import analysis

# the geometry of examples/hopper_discharge.yaml: the floor (with its 22 mm orifice) at
# z = 30 mm, the silo 70 mm wide and 100 mm tall above it
FLOOR = 0.03
ORIFICE = gr.CylinderRegion(base=(0.0, 0.0, FLOOR - 0.005), axis=(0, 0, 1), radius=0.011,
                            height=0.01)
SILO = gr.CylinderRegion(base=(0.0, 0.0, FLOOR), axis=(0, 0, 1), radius=0.035, height=0.1)


def describe(run) -> None:
    series = run.series
    print(f"{run.folder}: {len(series)} series rows, {len(run.frames)} particle frames "
          f"(t = {run.frames.times[0]:.3g} … {run.frames.times[-1]:.3g} s)")
    for name in ("time", "particles", "kinetic_energy", "mass_in_domain"):
        print(f"  {name:16s} [{run.units.get(name, '?') or '-'}]  last {series[name].iloc[-1]:.4g}")
    for label, loads in run.wall_loads.items():
        print(f"  wall {label}: mean vertical force {loads['force_z'].mean():.4g} "
              f"{loads.attrs['units']['force_z']}")


def discharge(run) -> float:
    """Steady discharge rate (kg/s) through the orifice, from beads crossing the floor plane
    downwards inside the orifice, and the same from the mass left in the domain."""
    flow = analysis.plane_mass_flow(run, point=(0, 0, FLOOR), normal=(0, 0, -1),
                                    region=ORIFICE)
    print(f"  through the orifice: {flow.forward_count.sum()} beads, "
          f"{1e3 * flow.total_mass:.1f} g")
    if flow.total_mass <= 0:
        return math.nan
    rate = analysis.mass_flow_rate(flow.end, flow.cumulative_mass)
    print(f"  steady rate (20-80 % of the mass): {rate.rate:.4f} kg/s, r² {rate.r_squared:.4f}")
    series = run.series
    late = series[series["time"] >= 0.7]
    if len(late) > 2:
        slope = -np.polyfit(late["time"], late["mass_in_domain"], 1)[0]
        print(f"  slope of mass_in_domain after 0.7 s: {slope:.4f} kg/s")
    return rate.rate


def residence(run) -> None:
    visits = analysis.residence_times(run, SILO)
    print(f"  visits to the silo: {len(visits.ids)}, complete {visits.complete}; "
          f"mean residence {visits.mean:.3g} s, median {visits.median:.3g} s")


def paths(run, count: int = 3) -> None:
    last = run.frames[-1]
    first = run.frames[0] if len(run.frames[0]) else run.frames[min(5, len(run.frames) - 1)]
    ids = np.setdiff1d(first.ids, last.ids)[:count]  # beads that left through the orifice
    if ids.size == 0:
        return
    track = analysis.tracks(run, ids)
    length = track.path_length()
    for k, bead in enumerate(track.ids):
        z = track.position[k, track.present[k], 2]
        print(f"  bead {bead}: seen in {z.size} frames, from z = {1e3 * z[0]:.1f} mm to "
              f"{1e3 * z[-1]:.1f} mm, path {1e3 * length[k]:.0f} mm")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=Path, nargs="?", default=Path("out/hopper_discharge"))
    args = parser.parse_args(argv)
    try:
        run = gr.open_run(args.folder)
    except gr.GranumError as error:
        print(f"{error}\nrun first: granum run examples/hopper_discharge.yaml --out "
              f"{args.folder}", file=sys.stderr)
        return 1
    describe(run)
    if len(run.frames) >= 2:
        discharge(run)
        residence(run)
        paths(run)
    return 0


if __name__ == "__main__":
    sys.exit(main())
