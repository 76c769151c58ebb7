"""Shared fixtures: small, fast cases built on the public API."""

import numpy as np
import pytest

import granum as gr


@pytest.fixture
def glass():
    """Glass beads: ρ 2500 kg/m³, E 1e7 Pa (softened, as in the bed benchmark), ν 0.3."""
    return gr.Material("glass", density=2500.0, youngs_modulus=1e7, poisson_ratio=0.3)


@pytest.fixture
def steel():
    return gr.Material("steel", density=7800.0, youngs_modulus=2e11, poisson_ratio=0.3)


def small_bed(glass, threads=1, seed=3, count=60):
    """A few dozen spheres dropped into a box: exercises pairs, walls and rebuilds quickly."""
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.02, 0.02, 0.04)), dt=2e-5, seed=seed,
                        threads=threads)
    sim.add_material(glass)
    sim.set_default_interaction(restitution=0.5, friction=0.5)
    sim.add_walls(gr.box_walls((0, 0, 0), (0.02, 0.02, 0.04), glass))
    sim.fill_random((0, 0, 0), (0.02, 0.02, 0.04), count, gr.Uniform(0.9e-3, 1.1e-3), glass)
    return sim


@pytest.fixture
def bed_factory(glass):
    return lambda **kw: small_bed(glass, **kw)


def pair_distances(position):
    diff = position[:, None, :] - position[None, :, :]
    return np.sqrt((diff ** 2).sum(-1))


# Order of the test files, for the two-worker run (`make test`: pytest -n 2 --dist loadfile).
# Most of a cold run is compiling kernels, one per combination of contact models, and the
# kernel of every rolling, adhesion and cohesion law (tests/validation/laws_kernel.py, seven
# models) alone takes about five minutes cold. Its first user starts first, so one worker
# compiles it while the other goes through the rest; its other users come last, when it is on
# disk (dealt out early, they would compile it a second time on the other worker at once).
# Measured on the 2-core machine, cold: 12.5 min in collection order (with a README run that
# needed its own kernel, since removed).
COMPILES_LONGEST = "tests/validation/test_adhesion.py"
SHARES_ITS_KERNEL = ("tests/validation/test_bulk_sanity.py", "tests/validation/test_rolling.py")


def pytest_collection_modifyitems(session, config, items):
    def rank(item):
        path = item.nodeid.split("::", 1)[0]
        return 0 if path == COMPILES_LONGEST else 2 if path in SHARES_ITS_KERNEL else 1

    items.sort(key=rank)  # stable: the order within each rank is pytest's
