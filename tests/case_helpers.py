"""Small cases for the case-file, output and restart tests (a second or two each)."""

import copy
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]

SMALL_CASE = {
    "domain": {"lower": [0, 0, 0], "upper": [0.04, 0.04, 0.06]},
    "seed": 11,
    "threads": 1,  # 2 threads on a loaded 2-core machine: barriers make tiny cases ~30x slower
    "sort_every": 3,
    "materials": [
        {"name": "soybean", "density": 1200, "youngs_modulus": 2.6e7, "poisson_ratio": 0.25},
        {"name": "steel", "density": 7850, "youngs_modulus": 2e11, "poisson_ratio": 0.3},
    ],
    "interactions": [
        {"first": "soybean", "second": "soybean", "restitution": 0.6, "friction": 0.45},
        {"first": "soybean", "second": "steel", "restitution": 0.6, "friction": 0.3},
    ],
    "walls": [
        {"type": "box", "lower": [0, 0, 0], "upper": [0.04, 0.04, 0.06], "material": "steel",
         "open_top": True},
        {"type": "cylinder", "base": [0.02, 0.02, 0], "axis": [0, 0, 1], "radius": 0.0195,
         "length": 0.06, "material": "steel"},
    ],
    "particles": [
        # a jittered bed resting on the floor (contacts and tangential history from the start)
        {"type": "lattice", "lower": [0.0065, 0.0065, 0.0], "upper": [0.0335, 0.0335, 0.02],
         "spacing": 0.0068, "jitter": 0.3, "radius": {"type": "uniform", "low": 3.2e-3,
                                                      "high": 3.35e-3},
         "material": "soybean"},
        # and beans falling onto it
        {"type": "random", "lower": [0.008, 0.008, 0.03], "upper": [0.032, 0.032, 0.058],
         "count": 20, "radius": 3.3e-3, "material": "soybean", "velocity": [0.1, 0, -0.5]},
    ],
    "run": {"steps": 1200},
    "outputs": [
        {"type": "particles_vtk", "every_steps": 200},
        {"type": "walls_vtk", "every_steps": 600},
        {"type": "contacts_vtk", "every_steps": 300},
        {"type": "series_csv", "every_steps": 50},
        {"type": "checkpoint", "every_steps": 300},
    ],
}


def small_case(**changes) -> dict:
    case = copy.deepcopy(SMALL_CASE)
    case.update(copy.deepcopy(changes))
    return case


def write_case(path: Path, case: dict) -> Path:
    path.write_text(yaml.safe_dump(case, sort_keys=False))
    return path


def granum(*args, timeout=300, **kwargs) -> subprocess.CompletedProcess:
    """Run the ``granum`` command in a new process (the installed entry point's module)."""
    return subprocess.run([sys.executable, "-m", "granum.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, cwd=ROOT, **kwargs)


def glass_bead_box(seed: int, upper=(0.04, 0.04, 0.08)):
    """A closed box from the origin to ``upper`` (m) of glass walls (2500 kg/m³, E = 10 MPa:
    soft, so a 1e-5 s step resolves the contacts), one thread: ``(simulation, glass)``, for
    the factory-fed tests to add their factories and outlets to."""
    import granum as gr

    domain = ((0, 0, 0), tuple(upper))
    sim = gr.Simulation(domain=gr.Box(*domain), dt=1e-5, threads=1, seed=seed)
    glass = sim.add_material(gr.Material("glass", 2500.0, 1e7, 0.3))
    sim.set_default_interaction(restitution=0.5, friction=0.5)
    sim.add_walls(gr.box_walls(*domain, glass))
    return sim, glass


def finished_small_run(folder: Path, steps: int = 600):
    """The small case run through the Runner into ``folder``: (simulation, folder, summary)."""
    import granum as gr

    sim = gr.Simulation.from_case(small_case(run={"steps": steps}))
    summary = gr.Runner(sim, folder, progress=None).run()
    return sim, folder, summary
