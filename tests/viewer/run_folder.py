"""A small real run folder for the viewer tests, written by granum's own writers.

No kernel is compiled: the particles are placed and moved by hand between frames (the writers
only read the simulation's state), so the folder is made in well under a second, yet every file
is exactly what ``granum run`` writes.
"""

import numpy as np

import granum as gr
from granum.io import ParticleVTK, SeriesCSV, WallVTK

LOWER = np.zeros(3)
UPPER = np.array([0.10, 0.06, 0.08])


def write_run(folder, count: int = 7, frames: int = 3, seed: int = 3,
              walls: bool = True, spread: float = 0.25):
    """Write ``frames`` frames of ``count`` spheres inside a closed box (six planes) and
    return the simulation's states per frame: [(time, positions, radii, velocities)]."""
    sim = gr.Simulation(gr.Box(LOWER, UPPER), dt=1e-4)
    bean = sim.add_material(gr.Material("soybean", 1200, 2.6e7, 0.25))
    steel = sim.add_material(gr.Material("steel", 7850, 2e11, 0.3))
    if walls:
        sim.add_walls(gr.box_walls(LOWER, UPPER, steel))
    rng = np.random.default_rng(seed)
    # well-separated centres on a coarse grid, so that no two spheres overlap on screen much
    cells = np.array([(i, j, k) for i in range(4) for j in range(3) for k in range(3)], float)
    chosen = cells[rng.choice(len(cells), size=count, replace=False)]
    position = LOWER + (chosen + 0.5) / np.array([4, 3, 3]) * (UPPER - LOWER)
    radius = rng.uniform(0.004, 0.0065, count)
    velocity = rng.normal(0.0, 0.2, (count, 3))
    sim.add_particles(position, radius, bean, velocity=velocity)
    writers = [ParticleVTK(every_steps=10), SeriesCSV(every_steps=10)]
    if walls:
        writers.append(WallVTK(every_steps=10))
    for writer in writers:
        writer.start(sim, folder)
    states = []
    for frame in range(frames):
        if frame:
            s = sim.particles
            s.position[:] += spread * 0.01 * rng.normal(size=s.position.shape)
            s.velocity[:] = rng.normal(0.0, 0.2, s.velocity.shape)
            sim.step += 10
            sim.time = sim.step * 1e-4
        for writer in writers:
            writer.write(sim)
        s = sim.particles
        states.append((sim.time, s.position.copy(), s.radius.copy(), s.velocity.copy()))
    return states
