"""How fast ``granum view`` opens a large frame: a 50,000-particle run folder written by
granum's own writers (particle frames, box walls, series.csv), then, in headless Chromium
(WebGL2 on SwiftShader, Chromium's CPU renderer, the slowest case):

- ``granum view`` as a user starts it (a new Python process: imports, server start), page
  load, first frame drawn — the time from starting the command to the first frame on screen;
- the page's own timing (``firstFrameMs``: from the page's request to its first frame drawn);
- the time until the whole run's colour range (every frame read once) recolours it;
- the server's time per frame request (meshio read + float32 packing, ``X-Granum-Seconds``),
  for a frame read for the first time and for a frame read again (cached).

    python benchmarks/viewer.py --particles 50000 --frames 4
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

import numpy as np

import granum as gr
from granum.io import ParticleVTK, SeriesCSV, WallVTK

ROOT = Path(__file__).resolve().parents[1]


def write_folder(folder: Path, particles: int, frames: int, seed: int = 1) -> None:
    """A settled-looking bed: a jittered lattice of 2 mm beans in a box, moved a little
    between frames (no kernel is run: the writers only read the state)."""
    side = int(np.ceil(particles ** (1 / 3)))
    spacing = 0.0042
    upper = np.array([side * spacing, side * spacing, side * spacing * 1.5])
    sim = gr.Simulation(gr.Box(np.zeros(3), upper), dt=1e-5)
    bean = sim.add_material(gr.Material("soybean", 1200, 2.6e7, 0.25))
    steel = sim.add_material(gr.Material("steel", 7850, 2e11, 0.3))
    sim.add_walls(gr.box_walls(np.zeros(3), upper, steel, open_top=True))
    rng = np.random.default_rng(seed)
    grid = np.stack(np.meshgrid(*[np.arange(side)] * 3, indexing="ij"), -1).reshape(-1, 3)
    position = (grid[:particles] + 0.5) * spacing + rng.uniform(-2e-4, 2e-4, (particles, 3))
    sim.add_particles(position, rng.uniform(1.9e-3, 2.05e-3, particles), bean,
                      velocity=rng.normal(0, 0.1, (particles, 3)))
    writers = [ParticleVTK(every_steps=100), WallVTK(every_steps=100),
               SeriesCSV(every_steps=100)]
    for writer in writers:
        writer.start(sim, folder)
    for frame in range(frames):
        if frame:
            sim.particles.position[:] += rng.normal(0, 1e-4, (particles, 3))
            sim.step += 100
            sim.time = sim.step * 1e-5
        for writer in writers:
            writer.write(sim)


def seconds_per_request(url: str) -> float:
    with urllib.request.urlopen(url, timeout=60) as reply:
        reply.read()
        return float(reply.headers["X-Granum-Seconds"])


def main() -> None:
    from granum.viewer.browser import Chromium

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--particles", type=int, default=50_000)
    parser.add_argument("--frames", type=int, default=4)
    parser.add_argument("--repeat", type=int, default=3, help="opens of the page timed")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        t0 = time.perf_counter()
        write_folder(folder, args.particles, args.frames)
        frame_bytes = (folder / "particles/particles_0000000000.vtu").stat().st_size
        print(f"wrote {args.frames} frames of {args.particles} particles in "
              f"{time.perf_counter() - t0:.1f} s ({frame_bytes / 1e6:.2f} MB a frame)")
        env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep +
               os.environ.get("PYTHONPATH", "")}
        opens, page_ms, whole_run = [], [], []
        with Chromium(width=1200, height=800) as browser:
            for _ in range(args.repeat):
                started = time.perf_counter()
                process = subprocess.Popen(
                    [sys.executable, "-m", "granum.cli", "view", str(folder), "--port", "0",
                     "--no-browser"], stderr=subprocess.PIPE, text=True, env=env)
                try:
                    url = process.stderr.readline().split(" at ")[1].split()[0]
                    browser.navigate(url)
                    status = json.loads(browser.wait_for(
                        "(s => s.state === 'ready' || s.state === 'error' ? JSON.stringify(s)"
                        " : '')(document.getElementById('status').dataset)", timeout=120))
                    opens.append(time.perf_counter() - started)
                    assert status["state"] == "ready", status
                    assert int(status["particles"]) == args.particles
                    page_ms.append(float(status["firstFrameMs"]))
                    # then the colours over the whole run's range (read from every frame)
                    browser.wait_for("(s => s.rangeOver === 'run' ? 'yes' : '')"
                                     "(document.getElementById('status').dataset)", timeout=120)
                    whole_run.append(time.perf_counter() - started)
                    cold = [seconds_per_request(f"{url}api/particles?frame={i}&field=velocity")
                            for i in range(1, args.frames)]
                    warm = [seconds_per_request(f"{url}api/particles?frame={i}&field=velocity")
                            for i in range(1, args.frames)]
                finally:
                    process.terminate()
                    process.wait(timeout=10)
        print(f"granum view, start to first frame drawn ({args.particles} particles): "
              f"median {statistics.median(opens):.2f} s (runs: "
              + ", ".join(f"{t:.2f}" for t in opens) + ")")
        print(f"… to the frame coloured over the whole run's range ({args.frames} frames "
              f"read): median {statistics.median(whole_run):.2f} s")
        print(f"page's own time, request to first frame drawn: median "
              f"{statistics.median(page_ms) / 1000:.2f} s")
        print(f"server per frame request: first read {1000 * statistics.median(cold):.0f} ms, "
              f"again (cached) {1000 * statistics.median(warm):.1f} ms")


if __name__ == "__main__":
    main()
