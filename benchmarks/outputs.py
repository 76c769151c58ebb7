"""Per-frame cost of each writer on the demo case (examples/soybean_box.yaml, ``make demo``).

Runs the demo's case to ``--until`` (default 0.3 s: the beans have landed, so the contact
network is full) without writing, then times one frame of each of its writers ``--repeat``
times into a temporary folder and prints the median per frame, the demo's frame count per
writer and what they add up to over the demo (the writers' share of its run time):

    python benchmarks/outputs.py
    python benchmarks/outputs.py --case examples/hopper_discharge.yaml --until 0.6

The contact writer's cost grows with the contacts (a Python call per law and contact, see
granum/io/vtk_contacts.py), the wall writer's with the triangles of moving walls.
"""

from __future__ import annotations

import argparse
import math
import statistics
import tempfile
import time
from pathlib import Path

import granum as gr
from granum.io.checkpoint import Checkpoint
from granum.io.frames import FrameSeriesWriter

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--case", default=str(ROOT / "examples" / "soybean_box.yaml"))
    parser.add_argument("--until", type=float, default=0.3, help="simulated time first (s)")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()

    sim = gr.Simulation.from_case(args.case)
    run = sim.run_length or {}
    started = time.perf_counter()
    sim.run(until=args.until)
    compute = time.perf_counter() - started
    steps_total = run.get("steps") or int(round(run["until"] / sim.dt))
    print(f"{args.case}: {len(sim.particles)} particles, {sim.contact_count} contacts at "
          f"t = {sim.time:.3g} s; {sim.step} steps took {compute:.2f} s")
    total = 0.0
    with tempfile.TemporaryDirectory() as folder:
        for writer in sim.outputs:
            if isinstance(writer, Checkpoint):
                continue
            probe = type(writer)(every_steps=1, **{k: v for k, v in writer.arguments().items()
                                                   if k not in ("every", "every_steps")})
            directory = Path(folder) / writer.type
            directory.mkdir()
            probe.start(sim, directory)
            times = []
            for _ in range(args.repeat):
                begin = time.perf_counter()
                probe.write(sim)
                times.append(time.perf_counter() - begin)
            per_frame = statistics.median(times)
            # at step 0, every interval, and the last step (Runner forces a final write)
            frames = math.ceil(steps_total / writer.interval(sim.dt)) + 1
            total += frames * per_frame
            kind = "frame" if isinstance(writer, FrameSeriesWriter) else "row"
            print(f"  {writer.type:14s} {1e3 * per_frame:8.2f} ms per {kind} × {frames:5d} = "
                  f"{frames * per_frame:6.3f} s over the run")
    estimate = compute * steps_total / max(sim.step, 1)
    print(f"  writers: {total:.3f} s over the run, {100 * total / estimate:.1f} % of its "
          f"~{estimate:.1f} s of stepping")


if __name__ == "__main__":
    main()
