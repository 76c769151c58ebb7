"""``Simulation.run(..., out=FOLDER, progress=True)``: the command line's run, one call from
Python.

With ``out`` the run goes through :class:`granum.Runner`, as ``granum run`` does: the
simulation's writers (``sim.add_output``, or a case file's ``outputs``) on their schedules, the
checkpoint, ``summary.json``, the compile notice and the progress display (on ``stream``,
default stderr). A simulation without writers gets the ones a user would list first —
particle frames and wall frames 50 times over the call's run, the series 200 times
(``DEFAULT_FRAMES``, ``DEFAULT_ROWS``) — and the call says so. Calling again with the same folder
continues that run there (the frames and series carry on; the phases of a script, e.g. fill then
turn a drum, end up in one run folder); another folder starts a new run, refused if it holds an
earlier run's files unless ``overwrite=True``.

Without ``out``, ``progress=True`` shows the same display on an ordinary run.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from . import kernel_cache
from .errors import ConfigurationError

DEFAULT_FRAMES = 50
DEFAULT_ROWS = 200


def _mode(progress):
    if progress is True:
        return "auto"
    if progress in (None, False, "none"):
        return None
    if progress in ("auto", "bar", "log"):
        return progress
    raise ConfigurationError("progress", progress, "True, False, 'auto', 'bar', 'log' or "
                                                   "'none'")


def add_default_outputs(simulation, steps: int, stream) -> list:
    """The writers a simulation without any gets (see the module docstring)."""
    from .io import ParticleVTK, SeriesCSV, WallVTK

    frames = max(1, steps // DEFAULT_FRAMES)
    writers = [ParticleVTK(every_steps=frames)]
    if simulation.walls:
        writers.append(WallVTK(every_steps=frames))
    writers.append(SeriesCSV(every_steps=max(1, steps // DEFAULT_ROWS)))
    for writer in writers:
        simulation.add_output(writer)
    stream.write("granum: no outputs were added (sim.add_output): writing "
                 + ", ".join(f"{w.type} every {w.every_steps} steps" for w in writers) + "\n")
    return writers


def run(simulation, steps=None, until=None, out=None, progress=None, stream=None,
        overwrite=False):
    """What ``Simulation.run`` does when given ``out`` or ``progress`` (module docstring);
    returns the run's summary with ``out``, else None."""
    from .runner import Progress, Runner, chunk_steps

    stream = sys.stderr if stream is None else stream
    mode = _mode(progress)
    simulation._check_run_arguments(steps, until)
    count = simulation._target_steps(steps, until)
    target = simulation.step + count
    if out is None:
        notice = None if simulation._prepared else kernel_cache.compile_notice(simulation)
        if notice:
            stream.write(f"granum: {notice}\n")
        started = time.perf_counter()
        simulation.prepare()
        if simulation.step < target:  # compiles the stepping kernel too (granum.runner)
            simulation.run(steps=1)
        if notice:
            kernel_cache.kernels_ready(simulation, time.perf_counter() - started, stream)
        display = Progress(stream, target, simulation._time_at(target), mode)
        display.update(simulation)
        chunk = chunk_steps(len(simulation.particles))
        try:
            while simulation.step < target:
                simulation.run(steps=min(target, (simulation.step // chunk + 1) * chunk)
                               - simulation.step)
                display.update(simulation)
            display.update(simulation, final=True)
        finally:
            display.close()
        return None
    folder = Path(out).resolve()
    continued = getattr(simulation, "_run_folder", None) == folder
    if not getattr(simulation, "outputs", None):
        add_default_outputs(simulation, count, stream)
    runner = Runner(simulation, folder, steps=target, progress=mode, stream=stream,
                    overwrite=overwrite and not continued)
    summary = runner.run(continued=continued)
    simulation._run_folder = folder
    return summary
