"""Synthetic particle frames written with granum's own VTK particle writer, for tests of the
run reader and the frame measurements against motions whose answers are known exactly."""

from __future__ import annotations

import numpy as np

from granum.io.vtk_particles import ParticleVTK


class _Particles:
    def __init__(self, ids, position, velocity, radius):
        n = len(ids)
        self.ids = np.asarray(ids, dtype=np.int64)
        self.position = np.asarray(position, dtype=np.float64).reshape(n, 3)
        self.velocity = np.asarray(velocity, dtype=np.float64).reshape(n, 3)
        self.radius = np.broadcast_to(np.asarray(radius, dtype=np.float64), (n,)).copy()
        self.material = np.zeros(n, dtype=np.int64)
        self.angular_velocity = np.zeros((n, 3))
        self.force = np.zeros((n, 3))

    def __len__(self):
        return len(self.ids)


class _Simulation:
    """What ParticleVTK reads of a simulation: particles, step and time."""

    def __init__(self):
        self.particles, self.step, self.time = None, 0, 0.0


class FrameWriter:
    """Write frames one at a time into ``folder`` (particles.pvd + particles/*.vtu)."""

    def __init__(self, folder):
        self.writer = ParticleVTK(every_steps=1)
        self.simulation = _Simulation()
        self.simulation.particles = _Particles([], np.zeros((0, 3)), np.zeros((0, 3)), 1.0)
        self.writer.start(self.simulation, folder)

    def write(self, step, time, ids, position, velocity, radius=1e-3, rng=None):
        """One frame; ``rng`` shuffles the particles' order (the engine reorders them)."""
        ids = np.asarray(ids)
        order = np.arange(len(ids)) if rng is None else rng.permutation(len(ids))
        position = np.asarray(position, dtype=np.float64).reshape(-1, 3)[order]
        velocity = np.asarray(velocity, dtype=np.float64).reshape(-1, 3)[order]
        radius = np.broadcast_to(np.asarray(radius, dtype=np.float64), (len(ids),))[order]
        self.simulation.particles = _Particles(ids[order], position, velocity, radius)
        self.simulation.step, self.simulation.time = step, time
        self.writer.write(self.simulation)
