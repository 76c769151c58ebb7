"""Bad input, one table: every case-file snippet or API call below must fail with its error
class and a message that names the offending key or argument (and the allowed range, where one
exists). Issue #17: wrong meanings accepted, checks that ``check`` skipped and ``run`` made,
tracebacks instead of messages.

Nothing here steps a simulation: each error fires before the stepping kernel is compiled
(``granum check`` builds the case and runs ``Simulation.validate``, which imports the kernel
module but compiles nothing), so the table runs in seconds.
"""

from __future__ import annotations

import copy
import math
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml

import granum as gr
from granum import case as gc
from granum import cli, memory
from granum.errors import (
    ConfigurationError,
    GeometryError,
    TimeStepError,
    UnknownNameError,
)
from granum.runner import Runner
from granum.walls.mesh import MeshWall, TriangleMesh, read_mesh

# Memory available to a run, pinned so that the memory refusals do not depend on the machine:
# 16 GB, far below what 10⁹ particles need (≈ 370 bytes each: granum.memory.run_bytes).
AVAILABLE = 16e9


@pytest.fixture(autouse=True)
def _pinned_memory(monkeypatch):
    monkeypatch.setattr(memory, "available_bytes", lambda: int(AVAILABLE))


def base_case() -> dict:
    """A small valid case (20 beans in a box) every bad input below is one edit away from."""
    return {
        "domain": {"lower": [0, 0, 0], "upper": [0.05, 0.05, 0.1]},
        "seed": 1,
        "threads": 1,
        "materials": [
            {"name": "soybean", "density": 1200, "youngs_modulus": 2.6e7, "poisson_ratio": 0.25},
            {"name": "steel", "density": 7850, "youngs_modulus": 2e11, "poisson_ratio": 0.3},
        ],
        "walls": [{"type": "box", "lower": [0, 0, 0], "upper": [0.05, 0.05, 0.1],
                   "material": "steel", "open_top": True}],
        "particles": [{"type": "random", "lower": [0.005, 0.005, 0.05],
                       "upper": [0.045, 0.045, 0.095], "count": 20, "radius": 3e-3,
                       "material": "soybean"}],
        "run": {"steps": 20},
    }


def _write(folder: Path, case: dict, name="case.yaml") -> Path:
    path = folder / name
    path.write_text(yaml.safe_dump(case, sort_keys=False))
    return path


# -- mesh files -------------------------------------------------------------------------------
def _plate_obj(folder: Path, extra_faces="", vertices="") -> Path:
    """A 1 m × 1 m plate at z = 0.03 m (two triangles), optionally with more."""
    path = folder / "plate.obj"
    path.write_text("v -0.5 -0.5 0.03\nv 0.5 -0.5 0.03\nv 0.5 0.5 0.03\nv -0.5 0.5 0.03\n"
                    + vertices + "f 1 2 3\nf 1 3 4\n" + extra_faces)
    return path


def _degenerate_obj(folder):  # a third triangle of three collinear corners: zero area
    return _plate_obj(folder, "f 1 2 5\n", "v 1.5 -0.5 0.03\n")


def _nan_obj(folder):
    return _plate_obj(folder, "f 1 2 5\n", "v 0.2 nan 0.03\n")


def _all_degenerate_obj(folder):
    path = folder / "line.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")
    return path


def _truncated_stl(folder: Path) -> Path:
    """A binary STL whose header announces 12 triangles but that holds 5 and a half."""
    path = folder / "truncated.stl"
    triangle = struct.pack("<12fH", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0)
    path.write_bytes(b"granum test".ljust(80, b" ") + struct.pack("<I", 12) + triangle * 5
                     + triangle[:25])
    return path


def _folder_as_mesh(folder: Path) -> Path:
    path = folder / "meshes"
    path.mkdir()
    return path


def _mesh_wall(mesh_file) -> dict:
    return {"type": "mesh", "mesh": {"file": mesh_file}, "material": "steel"}


# -- the actions a table row performs -----------------------------------------------------------
def check_case(edit):
    """``granum check`` on the base case after ``edit(case, folder)``."""
    def action(folder):
        case = base_case()
        edit(case, folder)
        cli.check_case(_write(folder, case))
    return action


def check_yaml(edit_text):
    """``granum check`` on the base case written as YAML, its text edited."""
    def action(folder):
        text = yaml.safe_dump(base_case(), sort_keys=False, default_flow_style=None)
        path = folder / "case.yaml"
        path.write_text(edit_text(text))
        cli.check_case(path)
    return action


def _set(key, value):
    """Edit ``a.0.b`` = value (``value(folder)`` when callable)."""
    def edit(case, folder):
        node = case
        *path, last = key.split(".")
        for part in path:
            node = node[int(part)] if part.isdigit() else node[part]
        node[int(last) if last.isdigit() else last] = value(folder) if callable(value) else value
    return edit


def _add(key, entry):
    def edit(case, folder):
        case.setdefault(key, []).append(entry(folder) if callable(entry) else entry)
    return edit


def _both(*edits):
    def edit(case, folder):
        for e in edits:
            e(case, folder)
    return edit


def _seed_twice(text):
    """``seed`` given twice: at line 4 of the dumped base case and again at line 6."""
    return text.replace("threads: 1\n", "threads: 1\nseed: 2\n", 1)


def _wall_material_twice(text):
    """The box's ``material`` given twice: at line 13 and again at line 15."""
    return text.replace("  open_top: true\n", "  open_top: true\n  material: steel\n", 1)


def _sim(**arguments):
    sim = gr.Simulation(gr.Box((0, 0, 0), (0.1, 0.1, 0.1)), threads=1, **arguments)
    bean = sim.add_material(gr.Material("soybean", 1200, 2.6e7, 0.25))
    return sim, bean


def _sim_args(**arguments):
    return gr.Simulation(gr.Box((0, 0, 0), (0.1, 0.1, 0.1)), **arguments)


def _two_beans(**arguments):
    sim, bean = _sim(**arguments)
    sim.add_particles([[0.03, 0.05, 0.05], [0.07, 0.05, 0.05]], 3e-3, bean)
    return sim


def api(function):
    return lambda folder: function(folder)


RIGID = gr.Material("rigid", 7850, math.inf, 0.3)
STEEL = gr.Material("steel", 7850, 2e11, 0.3)
FAST_FLOOR = {"type": "plane", "point": [0, 0, 0.001], "normal": [0, 0, 1], "material": "steel",
              "motion": {"type": "translation", "velocity": [0, 0, 100.0]}}
FACTORY_ACROSS_PLATE = {"region": {"type": "box", "lower": [0.01, 0.01, 0.02],
                                   "upper": [0.04, 0.04, 0.04]},
                        "material": "soybean", "radius": 2e-3, "rate": 100}
OVERLAPPING = {"type": "explicit", "position": [[0.02, 0.02, 0.02], [0.0235, 0.02, 0.02]],
               "radius": 2e-3, "material": "soybean"}
# a 5 mm bean whose centre is 2.7 mm above the floor: 2.3 mm into it (the case)
IN_THE_FLOOR = {"type": "explicit", "position": [[0.02, 0.02, 0.0027]], "radius": 5e-3,
                "material": "soybean"}


@dataclass(frozen=True)
class Bad:
    name: str
    action: object  # action(folder) must raise
    error: type
    key: str  # the key path or argument the message must name
    allowed: str | None = None  # the allowed range (or what to do), where one exists


BAD = [
    # -- already tested elsewhere (tests/test_case.py, test_simulation.py, test_materials.py,
    #    walls/test_mesh_wall.py, insertion/test_factory_outlet.py), gathered here
    Bad("negative radius", check_case(_set("particles.0.radius", -1e-3)), gc.CaseError,
        "particles[0].radius", "greater than 0"),
    Bad("Poisson ratio 0.5", check_case(_set("materials.0.poisson_ratio", 0.5)), gc.CaseError,
        "materials[0].poisson_ratio", "less than 0.5"),
    Bad("dt above Rayleigh", check_case(_set("dt", 1e-3)), gc.CaseError, "dt",
        "Rayleigh time step"),
    Bad("unknown contact law", check_case(_set("contact", {"normal": "hertzz"})), gc.CaseError,
        "contact.normal", "did you mean 'hertz'"),
    Bad("unknown wall material", check_case(_set("walls.0.material", "stel")), gc.CaseError,
        "walls[0].material", "did you mean 'steel'"),
    Bad("fill outside the domain", check_case(_set("particles.0.upper", [0.045, 0.045, 0.2])),
        gc.CaseError, "particles[0].upper", "inside the domain"),
    Bad("missing mesh file", check_case(_add("walls", _mesh_wall("missing.stl"))), gc.CaseError,
        "walls[1].mesh.file", "no such file"),
    Bad("API negative radius", api(lambda f: _sim()[0].add_particles(
        [[0.05, 0.05, 0.05], [0.02, 0.02, 0.02]], [1e-3, -1e-3], "soybean")),
        ConfigurationError, "radius[1]", "> 0"),
    Bad("API Poisson ratio 0.55", api(lambda f: gr.Material("x", 1000, 1e7, 0.55)),
        ConfigurationError, "poisson_ratio", "(-1.0, 0.5)"),
    Bad("API unknown law", api(lambda f: gr.ContactModel(normal="hertzz")), UnknownNameError,
        "hertzz", "hertz"),
    Bad("API dt above Rayleigh", api(lambda f: _two_beans(dt=1e-2).validate()), TimeStepError,
        "dt", "Rayleigh time step"),
    Bad("API particle outside the domain", api(lambda f: _sim_outside()), GeometryError,
        "particle id 0", "outside the domain"),
    Bad("API degenerate mesh", api(lambda f: MeshWall(read_mesh(_degenerate_obj(f)), STEEL)),
        GeometryError, "degenerate", "repair=True"),
    # -- 8. wrong meanings accepted
    Bad("density: true", check_yaml(lambda t: t.replace("density: 1200", "density: true")),
        gc.CaseError, "materials[0].density", "not a truth value"),
    Bad("count: true", check_yaml(lambda t: t.replace("count: 20", "count: true")),
        gc.CaseError, "particles[0].count", "not a truth value"),
    Bad("duplicate key", check_yaml(_seed_twice), gc.CaseError, "seed", "at lines 4 and 6"),
    Bad("duplicate nested key", check_yaml(_wall_material_twice), gc.CaseError,
        "walls[0].material", "at lines 13 and 15"),
    Bad("API density=True", api(lambda f: gr.Material("x", True, 1e7, 0.3)),
        ConfigurationError, "material[x].density", "not a truth value"),
    Bad("API threads=True", api(lambda f: _sim_args(threads=True)), ConfigurationError,
        "threads", "whole number"),
    Bad("API sort_every=True", api(lambda f: _sim_args(sort_every=True)), ConfigurationError,
        "sort_every", "whole number ≥ 0"),
    Bad("API negative overlap_tolerance", api(lambda f: _sim_args(overlap_tolerance=-0.1)),
        ConfigurationError, "overlap_tolerance", "finite number ≥ 0"),
    Bad("overlap_tolerance: true", check_case(_set("overlap_tolerance", True)), gc.CaseError,
        "overlap_tolerance", "not a truth value"),
    Bad("API N×2 positions", api(lambda f: _sim()[0].add_particles(
        np.full((4, 2), 0.05), 1e-3, "soybean")), ConfigurationError, "position", "(N, 3)"),
    Bad("API radius per particle of the wrong length", api(lambda f: _sim()[0].add_particles(
        np.full((4, 3), 0.05), [1e-3, 1e-3], "soybean")), ConfigurationError, "radius", "(4,)"),
    Bad("API velocity of two numbers", api(lambda f: _sim()[0].add_particles(
        np.full((1, 3), 0.05), 1e-3, "soybean", velocity=[1.0, 0.0])), ConfigurationError,
        "velocity", "(3,)"),
    # -- 9. what run refuses, check refuses (see also test_check_refuses_what_run_refuses)
    Bad("infinite density", check_case(_set("materials.0.density", math.inf)), gc.CaseError,
        "materials[0].density", "finite"),
    Bad("degenerate mesh", check_case(_add("walls", lambda f: _mesh_wall(str(
        _degenerate_obj(f).name)))), gc.CaseError, "walls[1]", "repair=True"),
    # engine messages name the case entry (walls[1]), not the engine's wall (walls[5]: the
    # open box is five planes)
    Bad("wall motion too fast", check_case(_add("walls", FAST_FLOOR)), ConfigurationError,
        "walls[1].motion", "max_step_fraction"),
    Bad("overlapping particles", check_case(_set("particles", [OVERLAPPING])), GeometryError,
        "overlap_tolerance", "overlap at start"),
    Bad("particle started inside a wall", check_case(_set("particles", [IN_THE_FLOOR])),
        GeometryError, "overlap_tolerance", "overlap a wall at start"),
    Bad("factory region cutting a triangle", check_case(_both(
        _add("walls", lambda f: _mesh_wall(str(_plate_obj(f)))),
        _add("factories", FACTORY_ACROSS_PLATE))), GeometryError, "factories[0].region",
        "overlaps walls[1] (mesh"),
    # -- 11. a rigid particle material
    Bad("youngs_modulus: .inf on a particle material", check_case(
        _set("materials.0.youngs_modulus", math.inf)), gc.CaseError,
        "materials[0].youngs_modulus", "only wall materials may be rigid"),
    Bad("API rigid particle material, no walls", api(lambda f: _sim()[0].add_particles(
        [0.05, 0.05, 0.05], 1e-3, RIGID)), ConfigurationError, "material[rigid].youngs_modulus",
        "finite number > 0"),
    # -- 12. seeds, huge counts
    Bad("seed: -1", check_case(_set("seed", -1)), gc.CaseError, "seed",
        "greater than or equal to 0"),
    Bad("fill seed -1", check_case(_set("particles.0.seed", -1)), gc.CaseError,
        "particles[0].seed", "greater than or equal to 0"),
    Bad("API seed=-1", api(lambda f: _sim(seed=-1)), ConfigurationError, "seed", "≥ 0"),
    Bad("API fill seed=-1", api(lambda f: _sim()[0].fill_random(
        (0.01,) * 3, (0.09,) * 3, 5, 1e-3, "soybean", seed=-1)), ConfigurationError,
        "fill.seed", "≥ 0"),
    Bad("10⁹ particles", check_case(_set("particles.0.count", 10 ** 9)), gc.CaseError,
        "particles[0].count", "available"),
    Bad("lattice over a 100 m cube", check_case(_both(
        _set("domain", {"lower": [0, 0, 0], "upper": [100, 100, 100]}),
        _set("walls", []), _set("particles", [{
            "type": "lattice", "lower": [0, 0, 0], "upper": [100, 100, 100], "spacing": 0.01,
            "radius": 4e-3, "material": "soybean"}]))), gc.CaseError, "particles[0].spacing",
        "available"),
    Bad("a factory of 10⁹ particles", check_case(_add("factories", {
        **FACTORY_ACROSS_PLATE, "total": 10 ** 9})), gc.CaseError, "factories[0].total",
        "available"),
    Bad("API factory of 10⁹ particles", api(lambda f: _factory_sim(10 ** 9).validate()),
        ConfigurationError, "factories[0].total", "available"),
    Bad("API 10⁹ particles", api(lambda f: _sim()[0].fill_random(
        (0.01,) * 3, (0.09,) * 3, 10 ** 9, 1e-4, "soybean")), ConfigurationError, "fill.count",
        "available"),
    Bad("API lattice over a 100 m cube", api(lambda f: gr.Simulation(
        gr.Box((0, 0, 0), (100, 100, 100))).fill_lattice(
        (0, 0, 0), (100, 100, 100), 0.01, 4e-3, STEEL)), ConfigurationError, "lattice.spacing",
        "available"),
    # -- 13. run arguments
    Bad("API run(until=nan)", api(lambda f: _two_beans().run(until=math.nan)),
        ConfigurationError, "run.until", "finite"),
    Bad("API run(steps=2.5)", api(lambda f: _two_beans().run(steps=2.5)), ConfigurationError,
        "run.steps", "whole number ≥ 0"),
    Bad("API run(steps=True)", api(lambda f: _two_beans().run(steps=True)), ConfigurationError,
        "run.steps", "whole number ≥ 0"),
    # -- 14. meshes
    Bad("truncated binary STL", api(lambda f: read_mesh(_truncated_stl(f))), GeometryError,
        "truncated.stl", "announces 12 triangles"),
    Bad("truncated binary STL in a case", check_case(_add("walls", lambda f: _mesh_wall(
        _truncated_stl(f).name))), gc.CaseError, "walls[1].mesh.file", "truncated"),
    Bad("NaN vertex", api(lambda f: read_mesh(_nan_obj(f))), GeometryError, "plate.obj",
        "non-finite coordinates"),
    Bad("a folder as a mesh file", api(lambda f: read_mesh(_folder_as_mesh(f))), GeometryError,
        "meshes", "a folder, not a file"),
    Bad("a folder as a mesh file in a case", check_case(_add("walls", lambda f: _mesh_wall(
        _folder_as_mesh(f).name))), gc.CaseError, "walls[1].mesh.file", "a folder"),
    Bad("all-degenerate mesh, repair", api(lambda f: MeshWall(
        TriangleMesh([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]]), STEEL, repair=True)),
        GeometryError, "all 1 triangles", "would leave none"),
]


def _factory_sim(total):
    sim, bean = _sim()
    sim.add_factory(gr.Factory(gr.insertion.BoxRegion((0.02,) * 3, (0.08,) * 3), bean, 2e-3,
                               rate=100, total=total))
    return sim


def _sim_outside():
    sim, bean = _sim()
    sim.add_particles([0.05, 0.05, 0.5], 1e-3, bean)
    sim.validate()


@pytest.mark.parametrize("bad", BAD, ids=[b.name for b in BAD])
def test_bad_input_is_refused_naming_the_key(bad, tmp_path):
    with pytest.raises(bad.error) as caught:
        bad.action(tmp_path)
    message = str(caught.value)
    assert bad.key in message, f"{bad.name}: {message!r} does not name {bad.key!r}"
    if bad.allowed:
        assert bad.allowed in message, f"{bad.name}: {message!r} lacks {bad.allowed!r}"


# -- 9. check and run refuse the same cases with the same error -----------------------------------
SAME = {
    "infinite density": _set("materials.0.density", math.inf),
    "degenerate mesh": _add("walls", lambda f: _mesh_wall(str(_degenerate_obj(f).name))),
    "wall motion too fast": _add("walls", FAST_FLOOR),
    "overlapping particles": _set("particles", [OVERLAPPING]),
    "factory region cutting a triangle": _both(
        _add("walls", lambda f: _mesh_wall(str(_plate_obj(f)))),
        _add("factories", FACTORY_ACROSS_PLATE)),
}


def _raised(action):
    try:
        action()
    except gr.GranumError as error:
        return error
    return None


@pytest.mark.parametrize("name", list(SAME))
def test_check_refuses_what_run_refuses(name, tmp_path, capsys):
    case = base_case()
    SAME[name](case, tmp_path)
    path = _write(tmp_path, case)
    checked = _raised(lambda: cli.check_case(path))
    ran = _raised(lambda: Runner(gc.build_simulation(path), tmp_path / "out",
                                 progress=None).run())
    assert ran is not None, f"{name}: run accepted the case"
    assert type(checked) is type(ran), (checked, ran)
    assert str(checked) == str(ran)
    # and the command says so: exit 2 (the case is invalid), the same message
    assert cli.main(["check", str(path)]) == cli.EXIT_INVALID
    assert str(ran).splitlines()[-1].strip() in capsys.readouterr().err


def test_check_passes_a_valid_case_with_a_rigid_wall_material(tmp_path, capsys):
    """Walls may be rigid (youngs_modulus: .inf), and check reports the particle count."""
    case = base_case()
    case["materials"][1]["youngs_modulus"] = math.inf
    assert cli.main(["check", str(_write(tmp_path, case))]) == 0
    assert "≥ 20 particles" in capsys.readouterr().out


def test_validate_does_not_change_the_run(tmp_path):
    """Validating first leaves the run as it would be: same rebuild count and state after a
    few steps (bit for bit: the same operations in the same order)."""
    def bed(validate):
        sim = gr.Simulation(gr.Box((0, 0, 0), (0.05, 0.05, 0.05)), threads=1, seed=3)
        bean = sim.add_material(gr.Material("soybean", 1200, 2.6e7, 0.25))
        sim.add_walls(gr.box_walls((0, 0, 0), (0.05, 0.05, 0.05), bean))
        sim.fill_random((0.005,) * 3, (0.045,) * 3, 30, 3e-3, bean)
        if validate:
            sim.validate(steps=50)
        sim.run(steps=50)
        return sim
    plain, checked = bed(False), bed(True)
    assert plain.statistics["rebuilds"] == checked.statistics["rebuilds"]
    assert np.array_equal(plain.particles.position, checked.particles.position)


# -- 10. a relative mesh path from any working directory ------------------------------------------
def test_relative_mesh_path_resolves_against_the_case_folder(tmp_path, monkeypatch, capsys):
    folder = tmp_path / "case"
    folder.mkdir()
    _plate_obj(folder)
    case = base_case()
    case["walls"].append(_mesh_wall("plate.obj"))
    path = _write(folder, case)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    assert cli.main(["check", str(path)]) == 0
    assert cli.main(["info", str(path)]) == 0, capsys.readouterr().err
    sim = gc.build_simulation(path)
    assert gc.case_hash(sim.case) == gc.case_hash(path)
    assert Runner(sim, tmp_path / "out")._case()[0] == gc.case_hash(path)


# -- 12. memory: estimated before anything is allocated ------------------------------------------
def test_memory_refusal_names_the_estimate_and_the_limit():
    # 10⁶ particles, one thread, 3 history slots, no walls: 200 + 48 + 7 × (8 + 24 + 1) = 479
    # bytes per particle plus the 8-byte row starts, i.e. 487 MB (granum.memory.run_bytes)
    estimate = memory.run_bytes(10 ** 6, threads=1, history_slots=3)
    assert estimate["total"] == pytest.approx(487e6, rel=1e-3)
    assert memory.require_fits("fill.count", 10 ** 6, history_slots=3,
                               available=10 ** 9)["total"] == estimate["total"]
    with pytest.raises(ConfigurationError) as caught:
        memory.require_fits("fill.count", 10 ** 6, history_slots=3, available=10 ** 8)
    message = str(caught.value)
    assert "fill.count" in message and "487 MB" in message and "100 MB are available" in message


def test_info_prints_the_memory_estimate_before_building(tmp_path, capsys):
    path = _write(tmp_path, base_case())
    assert cli.main(["info", str(path)]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("estimate before building: 20 particles") and "memory about" in first
    huge = base_case()
    huge["particles"][0]["count"] = 10 ** 9
    assert cli.main(["info", str(_write(tmp_path, huge, "huge.yaml"))]) == cli.EXIT_INVALID
    err = capsys.readouterr().err
    assert "particles[0].count" in err and "need about" in err and "16 GB are available" in err


# -- the case file and the API stay one-to-one on what they refuse ------------------------------
def test_a_truth_value_where_a_boolean_is_meant_is_kept(tmp_path):
    case = base_case()
    case["walls"][0]["open_top"] = False
    spec = gc.validate_case(copy.deepcopy(case))
    assert spec.walls[0].open_top is False
