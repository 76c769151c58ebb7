"""Case files for mesh walls, wall motion, factories and outlets: schema ⇄ Python API, round
trips, validation messages, a short run and a restart that continues identically."""

import copy
import inspect

import numpy as np
import pytest
import yaml

import granum as gr
from granum import case as gc
from granum.io import checkpoint
from granum.walls.motion import MOTIONS
from granum.walls.parts import PARTS
from tests.mesh_kernel import needs_mesh_kernel

HOPPER = {"type": "flat_bottom_hopper", "diameter": 0.04, "height": 0.05,
          "orifice_diameter": 0.016, "center": [0, 0, 0.02], "segments": 24}


def machine_case() -> dict:
    """A vibrating mesh hopper fed by a factory, beads falling through its orifice into an
    outlet: a few hundred steps take well under a second once compiled."""
    return {
        "domain": {"lower": [-0.03, -0.03, 0.0], "upper": [0.03, 0.03, 0.08]},
        "seed": 5, "threads": 1, "dt": 1e-5,
        "materials": [
            {"name": "glass", "density": 2500, "youngs_modulus": 1e7, "poisson_ratio": 0.3},
            {"name": "steel", "density": 7850, "youngs_modulus": 2e11, "poisson_ratio": 0.3}],
        "walls": [
            {"type": "mesh", "mesh": dict(HOPPER), "material": "steel", "label": "hopper",
             "motion": {"type": "vibration", "direction": [0, 0, 1], "amplitude": 2e-4,
                        "frequency": 20}},
            {"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "steel",
             "velocity": [0.1, 0, 0]}],
        # beads already falling through the orifice reach the outlet at different times
        "particles": [{"type": "explicit", "material": "glass", "radius": 1.5e-3,
                       "position": [[0, 0, 0.0135], [0.003, 0, 0.015], [0, 0.003, 0.017],
                                    [-0.003, 0, 0.017]], "velocity": [0, 0, -1.0]}],
        "factories": [{"region": {"type": "cylinder", "base": [0, 0, 0.05],
                                  "axis": [0, 0, 1], "radius": 0.012, "height": 0.015},
                       "material": "glass",
                       "radius": {"type": "uniform", "low": 1.4e-3, "high": 1.6e-3},
                       "rate": 8000, "interval": 0.0005, "velocity": [0, 0, -1.5]}],
        "outlets": [{"region": {"type": "box", "lower": [-0.03, -0.03, 0.0],
                                "upper": [0.03, 0.03, 0.012]}, "interval": 2e-4}],
        "run": {"steps": 600},
    }


def _round_trip(case, tmp_path):
    """Build, write back, read again: the same normal form, a fixed point, the same walls."""
    sim = gr.Simulation.from_case(case)
    written = tmp_path / "written.yaml"
    sim.to_case(written)
    assert gc.normalize_case(written) == gc.normalize_case(case)
    again = gr.Simulation.from_case(written)
    assert again.to_case() == yaml.safe_load(written.read_text())
    assert len(again.walls) == len(sim.walls)
    for a, b in zip(sim.walls, again.walls, strict=True):
        assert type(a) is type(b)
        assert np.array_equal(a.geometry_row(), b.geometry_row())
        if isinstance(a, gr.MeshWall):
            assert np.array_equal(a.triangles, b.triangles)
        if a.motion is not None:
            times = np.linspace(0.0, 0.2, 7)
            for x, y in zip(a.motion.state(times), b.motion.state(times), strict=True):
                assert np.array_equal(x, y)
        assert np.array_equal(a.velocity, b.velocity)
        assert np.array_equal(a.angular_velocity, b.angular_velocity)
    for a, b in [*zip(sim._factories, again._factories, strict=True),
                 *zip(sim._outlets, again._outlets, strict=True)]:
        assert a.region.contains(np.zeros((1, 3))) == b.region.contains(np.zeros((1, 3)))
        assert np.array_equal(a.region.row(), b.region.row())
    return sim, yaml.safe_load(written.read_text())


def test_machine_case_round_trips(tmp_path):
    _, written = _round_trip(machine_case(), tmp_path)
    assert written["walls"][0]["mesh"] == HOPPER | {"center": [0.0, 0.0, 0.02]}
    assert written["walls"][1]["velocity"] == [0.1, 0.0, 0.0]
    assert written["factories"][0]["rate"] == 8000


PLATE = {"type": "plate", "origin": [0, 0, 0.03], "u": [0.02, 0, 0], "v": [0, 0.02, 0]}
# (name, edit of machine_case) for each new key
NEW_KEYS = [
    *[(f"part {name}", {"walls": [{"type": "mesh", "material": "steel", "mesh": part}]})
      for name, part in [
          ("plate", dict(PLATE, divisions=[2, 3])),
          ("rectangle", {"type": "rectangle", "center": [0, 0, 0.03], "normal": [0, 1, 1],
                         "size": [0.02, 0.01], "up": [0, 0, 1]}),
          ("box", {"type": "box", "lower": [-0.01, -0.01, 0.01], "upper": [0.01, 0.01, 0.03],
                   "open_top": True, "divisions": 2}),
          ("disc", {"type": "disc", "center": [0, 0, 0.02], "normal": [0, 0, 1],
                    "radius": 0.02, "inner_radius": 0.005, "segments": 12}),
          ("cone", {"type": "cone", "base": [0, 0, 0.02], "axis": [0, 0, 1],
                    "radius_base": 0.005, "radius_top": 0.02, "height": 0.02,
                    "segments": 12}),
          ("cylinder", {"type": "cylinder", "base": [0, 0, 0.01], "axis": [0, 0, 1],
                        "radius": 0.02, "length": 0.04, "caps": True, "segments": 12}),
          ("drum", {"type": "drum", "center": [0, 0, 0.04], "axis": [1, 0, 0], "radius": 0.02,
                    "length": 0.04, "segments": 16, "divisions": 3}),
          ("hopper", {"type": "hopper", "orifice_diameter": 0.01, "top_diameter": 0.04,
                      "cone_height": 0.02, "cylinder_height": 0.02, "center": [0, 0, 0.02],
                      "segments": 16}),
          ("flat_bottom_hopper", HOPPER),
          ("chute", {"type": "chute", "origin": [-0.02, 0, 0.05], "length": 0.03,
                     "width": 0.01, "angle": 30, "side_height": 0.005,
                     "direction": [1, 1, 0], "divisions": [3, 1]})]],
    ("mesh wall options", {"walls": [{"type": "mesh", "material": "steel", "mesh": PLATE,
                                      "center": [0.01, 0.01, 0.03],
                                      "torque_point": [0, 0, 0.03], "repair": True,
                                      "label": "plate"}]}),
    ("translation", {"walls": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1],
                                "material": "steel", "motion": {
                                    "type": "translation", "velocity": [0, 0, 0.01],
                                    "start": 0.01, "stop": 0.05}}]}),
    ("rotation by rpm", {"walls": [{"type": "cylinder", "base": [0, 0, 0], "axis": [0, 0, 1],
                                    "radius": 0.02, "length": 0.06, "material": "steel",
                                    "motion": {"type": "rotation", "axis": [1, 1, 1],
                                               "rpm": 30, "point": [0.001, 0, 0]}}]}),
    ("table", {"walls": [{"type": "mesh", "material": "steel", "mesh": PLATE, "motion": {
        "type": "table", "times": [0, 0.1, 0.3], "positions": [[0, 0, 0], [0, 0, 0.001],
                                                                   [0.001, 0, 0]],
        "rotations": [[0, 0, 0], [0, 0, 0.1], [0, 0.1, 0.1]], "point": [0.01, 0.01, 0.03],
        "start": 0.02}}]}),
    ("composed motion", {"walls": [{"type": "mesh", "material": "steel", "mesh": PLATE,
                                    "motion": [
                                        {"type": "rotation", "axis": [0, 0, 1],
                                         "angular_velocity": 2.0, "point": [0.01, 0.01, 0]},
                                        {"type": "vibration", "direction": [1, 0, 1],
                                         "amplitude": 1e-4, "frequency": 30, "phase": 0.5}]}]}),
    ("moving box", {"walls": [{"type": "box", "lower": [-0.03, -0.03, 0], "upper": [
        0.03, 0.03, 0.08], "material": "steel", "open_top": True, "motion": {
            "type": "vibration", "direction": [0, 0, 1], "amplitude": 1e-4,
            "frequency": 15}}]}),
    ("belt and roller", {"walls": [
        {"type": "box", "lower": [-0.03, -0.03, 0], "upper": [0.03, 0.03, 0.08],
         "material": "steel", "velocity": [0.2, 0, 0]},
        {"type": "cylinder", "base": [0, 0, 0], "axis": [0, 1, 0], "radius": 0.005,
         "length": 0.02, "material": "steel", "inner": False,
         "angular_velocity": [0, 3.0, 0]}]}),
    ("factory by mass", {"factories": [{
        "region": {"type": "box", "lower": [-0.01, -0.01, 0.05], "upper": [0.01, 0.01, 0.07]},
        "material": "glass", "radius": 1.5e-3, "mass_rate": 0.05, "total_mass": 0.01,
        "start": 0.01, "stop": 0.2, "on_shortfall": "warn", "seed": 3, "max_attempts": 50}]}),
    ("outlet deleting outside", {"outlets": [{
        "region": {"type": "cylinder", "base": [0, 0, 0], "axis": [0, 0, 1], "radius": 0.029,
                   "height": 0.08}, "delete": "outside", "interval": 0.01, "start": 0.05}]}),
]


@needs_mesh_kernel
@pytest.mark.parametrize(("name", "edit"), NEW_KEYS, ids=[k[0] for k in NEW_KEYS])
def test_each_new_key_round_trips(name, edit, tmp_path):
    case = machine_case() | copy.deepcopy(edit)
    _round_trip(case, tmp_path)


def test_mesh_file_round_trips_relative_to_the_case_folder(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    (tmp_path / "parts").mkdir()
    box = trimesh.creation.box(extents=(20.0, 20.0, 10.0))  # millimetres
    box.apply_translation((0.0, 0.0, 30.0))
    box.export(tmp_path / "parts" / "block.stl")
    case = machine_case()
    case["walls"].append({"type": "mesh", "material": "steel",
                          "mesh": {"file": "parts/block.stl", "scale": 1e-3}})
    source = tmp_path / "case.yaml"
    source.write_text(yaml.safe_dump(case))
    sim, written = _round_trip(source, tmp_path)
    mesh = written["walls"][2]["mesh"]
    assert mesh == {"file": str((tmp_path / "parts" / "block.stl").resolve()), "scale": 0.001}
    assert np.allclose(sim.walls[2].mesh.vertices.max(axis=0), (0.01, 0.01, 0.035))
    # the hash follows the mesh, not where the file lies
    moved = tmp_path / "moved"
    moved.mkdir()
    (moved / "block.stl").write_bytes((tmp_path / "parts" / "block.stl").read_bytes())
    elsewhere = copy.deepcopy(case)
    elsewhere["walls"][2]["mesh"]["file"] = str(moved / "block.stl")
    assert gc.case_hash(elsewhere) == gc.case_hash(source)
    trimesh.creation.box(extents=(20.0, 20.0, 11.0)).export(moved / "block.stl")
    assert gc.case_hash(elsewhere) != gc.case_hash(source)


def test_python_built_machines_write_a_case_that_rebuilds_them(tmp_path):
    steel = gr.Material("steel", 7850, 2e11, 0.3)
    glass = gr.Material("glass", 2500, 1e7, 0.3)
    sim = gr.Simulation(domain=gr.Box((-0.03, -0.03, 0), (0.03, 0.03, 0.08)), dt=1e-5)
    sim.add_material(glass)
    hopper = sim.add_wall(gr.MeshWall(gr.parts.flat_bottom_hopper(0.04, 0.05, 0.016,
                                                                  center=(0, 0, 0.02)), steel))
    gate = sim.add_wall(gr.MeshWall(gr.parts.rectangle((0, 0, 0.0195), (0, 0, 1),
                                                       (0.02, 0.02)), steel, label="gate"))
    gate.motion = gr.Translation((1.0, 0, 0), start=0.1, stop=0.12).then(
        gr.Vibration((0, 0, 1), 1e-4, 50.0))
    hopper.motion = {"type": "rotation", "axis": (0, 0, 1), "rpm": 10}  # a make_motion spec
    sim.add_factory(gr.Factory(gr.CylinderRegion((0, 0, 0.05), (0, 0, 1), 0.012, 0.015), glass,
                               gr.Uniform(1.4e-3, 1.6e-3), rate=1000))
    sim.add_outlet(gr.Outlet({"type": "box", "lower": (-0.03, -0.03, 0),
                              "upper": (0.03, 0.03, 0.01)}, interval=2e-3))
    case = sim.to_case(tmp_path / "case.yaml")
    assert case["walls"][1]["motion"] == [
        {"type": "translation", "velocity": [1.0, 0.0, 0.0], "start": 0.1, "stop": 0.12},
        {"type": "vibration", "direction": [0.0, 0.0, 1.0], "amplitude": 0.0001,
         "frequency": 50.0}]
    assert case["walls"][0]["motion"] == {"type": "rotation", "axis": [0.0, 0.0, 1.0],
                                          "rpm": 10}
    assert case["factories"][0]["material"] == "glass"
    assert case["factories"][0]["region"]["type"] == "cylinder"
    assert case["outlets"][0] == {"region": {"type": "box", "lower": [-0.03, -0.03, 0.0],
                                             "upper": [0.03, 0.03, 0.01]}, "interval": 0.002}
    again = gr.Simulation.from_case(tmp_path / "case.yaml")
    assert again.to_case() == case
    assert np.array_equal(again.walls[1].motion.state([0.11])[1], gate.motion.state([0.11])[1])


def test_mesh_wall_from_arrays_is_refused_by_name():
    steel = gr.Material("steel", 7850, 2e11, 0.3)
    sim = gr.Simulation(domain=gr.Box((0, 0, 0), (0.05, 0.05, 0.1)))
    sim.add_wall(gr.PlaneWall((0, 0, 0), (0, 0, 1), steel))
    triangle = (np.array([[0, 0, 0.01], [0.01, 0, 0.01], [0, 0.01, 0.01]]), np.array([[0, 1, 2]]))
    sim.add_wall(gr.MeshWall(triangle, steel))
    moved = gr.parts.plate((0, 0, 0), (0.01, 0, 0), (0, 0.01, 0)).transformed(offset=(0, 0, 0.02))
    sim.add_wall(gr.MeshWall(moved, steel))
    with pytest.raises(gc.CaseError) as caught:
        sim.to_case()
    assert caught.value.paths == ["walls[1]", "walls[2]"]
    assert "from a file" in str(caught.value) and "granum.walls.parts" in str(caught.value)


def _set(case, path, value):
    node = case
    keys = path.split(".")
    for key in keys[:-1]:
        node = node[int(key)] if key.isdigit() else node[key]
    node[int(keys[-1]) if keys[-1].isdigit() else keys[-1]] = value


BAD_INPUTS = [
    ("unknown part lists the known ones", "walls.0.mesh.type", "hoper", "walls[0].mesh.type",
     ["one of plate, rectangle, box, disc, cone, cylinder, drum, hopper, flat_bottom_hopper, "
      "chute", "did you mean 'hopper'"]),
    ("missing mesh file", "walls.0.mesh", {"file": "parts/missing.stl"}, "walls[0].mesh.file",
     ["'parts/missing.stl' is not allowed", "no such file", "case file's folder"]),
    ("negative frequency", "walls.0.motion.frequency", -20, "walls[0].motion.frequency",
     ["-20", "greater than 0", "Hz"]),
    ("factory region outside the domain", "factories.0.region.base", [0, 0, 0.07],
     "factories[0].region", ["must lie inside the domain", "[-0.03, -0.03, 0.0]–[0.03, 0.03, "
                             "0.08]"]),
    ("factory box region outside the domain", "factories.0.region",
     {"type": "box", "lower": [0, 0, 0.05], "upper": [0.01, 0.01, 0.09]},
     "factories[0].region.upper", ["[0.01, 0.01, 0.09]", "inside the domain"]),
    ("misspelt motion", "walls.0.motion.type", "vibraton", "walls[0].motion.type",
     ["one of translation, rotation, vibration, table", "did you mean 'vibration'"]),
    ("motion neither mapping nor list", "walls.0.motion", "shake", "walls[0].motion",
     ["a motion {type: translation|rotation|vibration|table, ...}"]),
    ("stop before start in a composed motion", "walls.0.motion",
     [{"type": "translation", "velocity": [0, 0, 1], "start": 1, "stop": 0.5}],
     "walls[0].motion[0].stop", ["a time after start = 1.0 s"]),
    ("rotation without a rate", "walls.1.motion", {"type": "rotation", "axis": [0, 0, 1]},
     "walls[1].motion.angular_velocity", ["exactly one of angular_velocity (rad/s) or rpm"]),
    ("surface velocity with a motion", "walls.0.velocity", [1, 0, 0], "walls[0].velocity",
     ["not allowed with a motion"]),
    ("part argument refused by the part", "walls.0.mesh.orifice_diameter", 0.05,
     "walls[0].mesh.orifice_diameter", ["< diameter = 0.04 m"]),
    ("unknown part argument", "walls.0.mesh.diamter", 0.05, "walls[0].mesh.diamter",
     ["did you mean 'diameter'"]),
    ("too few segments", "walls.0.mesh.segments", 2, "walls[0].mesh.segments",
     ["greater than or equal to 3"]),
    ("mesh of neither kind", "walls.0.mesh", {"origin": [0, 0, 0]}, "walls[0].mesh",
     ["a mesh file {file: path, scale: 1} or a part {type: plate|"]),
    ("factory with rate and mass rate", "factories.0.mass_rate", 0.1, "factories[0].rate",
     ["exactly one of rate (particles/s) or mass_rate (kg/s)"]),
    ("factory material misspelt", "factories.0.material", "glas", "factories[0].material",
     ["did you mean 'glass'"]),
    ("factory particles larger than the region", "factories.0.radius", 0.01,
     "factories[0].radius", ["must fit in the region"]),
    ("unknown region", "outlets.0.region.type", "sphere", "outlets[0].region.type",
     ["one of box, cylinder"]),
    ("outlet delete misspelt", "outlets.0.delete", "insde", "outlets[0].delete",
     ["'inside' or 'outside'", "did you mean 'inside'"]),
    ("negative outlet interval", "outlets.0.interval", -1, "outlets[0].interval",
     ["greater than 0"]),
]


@pytest.mark.parametrize(("name", "key", "value", "path", "words"), BAD_INPUTS,
                         ids=[b[0] for b in BAD_INPUTS])
def test_bad_machine_input_names_key_path_and_what_is_allowed(name, key, value, path, words,
                                                              tmp_path):
    case = machine_case()
    _set(case, key, value)
    source = tmp_path / "case.yaml"
    source.write_text(yaml.safe_dump(case))
    with pytest.raises(gc.CaseError) as caught:
        gc.validate_case(source)
    issues = {issue.path: issue.message for issue in caught.value.issues}
    assert path in issues, f"{name}: expected {path}, got {caught.value}"
    for word in words:
        assert word in issues[path], f"{name}: {issues[path]!r} lacks {word!r}"


def test_schema_keys_are_the_machine_api_arguments():
    from granum.insertion import BoxRegion, CylinderRegion

    def args(function):
        return [n for n in inspect.signature(function).parameters if n != "self"]

    surface = ["motion", "velocity", "angular_velocity"]
    for model, function in ((gc.PlaneSpec, gr.PlaneWall.__init__),
                            (gc.CylinderSpec, gr.CylinderWall.__init__),
                            (gc.BoxSpec, gr.box_walls)):
        names = [n if n != "point_on_plane" else "point" for n in args(function)]
        assert list(model.model_fields) == ["type", *names, *surface]
    assert list(gc.MeshSpec.model_fields) == ["type", *args(gr.MeshWall.__init__),
                                              "velocity", "angular_velocity"]
    assert list(gc.MeshFileSpec.model_fields) == ["file", "scale"]  # read_mesh(path, scale)
    assert [gc._tag_of(m, "type") for m in gc.PART_MODELS] == list(PARTS)
    for model in gc.PART_MODELS:
        assert list(model.model_fields)[1:] == args(PARTS[gc._tag_of(model, "type")])
    assert [gc._tag_of(m, "type") for m in gc.MOTION_MODELS] == [
        n for n in MOTIONS if n != "composed"]
    for model in gc.MOTION_MODELS:
        assert list(model.model_fields)[1:] == args(MOTIONS[gc._tag_of(model, "type")].__init__)
    for model, cls in zip(gc.REGION_MODELS, (BoxRegion, CylinderRegion), strict=True):
        assert list(model.model_fields)[1:] == args(cls.__init__)
    assert list(gc.schema().factory.model_fields) == args(gr.Factory.__init__)
    assert list(gc.OutletSpec.model_fields) == args(gr.Outlet.__init__)


@needs_mesh_kernel
def test_machine_case_runs_inserts_and_discharges():
    sim = gr.Simulation.from_case(machine_case())
    sim.run(steps=sim.run_length["steps"])
    factory, outlet = sim._factories[0], sim._outlets[0]
    assert factory.inserted > 20
    assert outlet.count == 4  # the four beads below the orifice, none of the factory's yet
    assert len(sim.particles) == 4 + factory.inserted - outlet.count
    assert np.all(np.isfinite(sim.particles.position))
    assert sim.walls[0].pose[1][2] != 0.0  # the hopper vibrates


@needs_mesh_kernel
@pytest.mark.parametrize("saved_lists", [True, False], ids=["current", "without-triangle-lists"])
def test_restart_continues_factories_outlets_and_moving_walls_identically(tmp_path, saved_lists):
    whole = gr.Simulation.from_case(machine_case())
    whole.run(steps=600)
    first = gr.Simulation.from_case(machine_case())
    first.run(steps=230)  # between insertions and outlet checks
    assert 0 < first._outlets[0].count < 4
    path = checkpoint.save(first, tmp_path / "checkpoint.h5", "hash")
    if not saved_lists:  # as written before the triangle lists were saved: searched at restore
        import h5py

        with h5py.File(path, "r+") as handle:
            for name in ("list_start", "list_tris", "list_position"):
                del handle[f"engine/_walls.{name}"]
    resumed = gr.Simulation.from_case(machine_case())
    checkpoint.restore(resumed, path, "hash")
    resumed.run(steps=370)
    for name, values in whole.particles.arrays().items():
        assert np.array_equal(values, resumed.particles.arrays()[name]), name
    for a, b in zip(whole._factories, resumed._factories, strict=True):
        assert (a.inserted, a.inserted_mass) == (b.inserted, b.inserted_mass)
        assert [x.tolist() for x in a.ids] == [x.tolist() for x in b.ids]
    for a, b in zip(whole._outlets, resumed._outlets, strict=True):
        assert (a.mass, a.count) == (b.mass, b.count)
        for key in ("time", "mass", "count"):
            assert np.array_equal(a.history[key], b.history[key]), key
        assert [x.tolist() for x in a.removed_ids] == [x.tolist() for x in b.removed_ids]
    for a, b in zip(whole.walls, resumed.walls, strict=True):
        for key, values in a.history.to_dict().items():
            assert values == b.history.to_dict()[key], key
        assert np.array_equal(a.force, b.force)
    assert whole.statistics["rebuilds"] == resumed.statistics["rebuilds"]
