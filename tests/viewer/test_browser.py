"""The viewer in a real headless Chromium (WebGL2 on SwiftShader): what it draws is what the
run's files hold.

The page reports its camera (view-projection matrix, canvas rectangle); the test projects the
particle centres and wall vertices of the run — taken from the writers' simulation state and
the wall frame file, not from the page — and checks the screenshot there: a particle's centre
has the colour bar's colour for its speed, its disc ends at its true radius, the walls cover
exactly their projected triangles and everything else is background.

Skipped when no Chromium is installed, unless GRANUM_REQUIRE_BROWSER=1 (CI), then it fails.
"""

import io
import json
import os
import time

import meshio
import numpy as np
import pytest

from granum.viewer import start
from granum.viewer.browser import Chromium, find_chromium
from tests.viewer.run_folder import write_run

BACKGROUND = (32, 34, 38)  # the page's clear colour, viewer.js BACKGROUND
WIDTH, HEIGHT = 900, 600
# ready, and coloured over the range asked for (the whole run's arrives after the first draw)
STATUS = ("(s => s.state === 'ready' && s.rangeOver === s.rangeWanted || s.state === 'error' "
          "|| s.state === 'empty' ? JSON.stringify(s) : '')"
          "(document.getElementById('status').dataset)")


@pytest.fixture(scope="module")
def browser():
    executable = find_chromium()
    if executable is None:
        if os.environ.get("GRANUM_REQUIRE_BROWSER") == "1":
            pytest.fail("GRANUM_REQUIRE_BROWSER=1 but no Chromium found (apt install chromium)")
        pytest.skip("no Chromium installed (Debian: apt install chromium); set "
                    "GRANUM_REQUIRE_BROWSER=1 to make this a failure")
    with Chromium(executable, WIDTH, HEIGHT) as chromium:
        yield chromium


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("viewed")
    states = write_run(folder, count=7, frames=3)
    server, url = start(folder)
    yield folder, url, states
    server.shutdown()
    server.server_close()


def load(browser, url, **wait):
    browser.navigate(url)
    status = json.loads(browser.wait_for(STATUS, **wait))
    assert status["state"] != "error", status.get("error")
    return status


def image(browser):
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(browser.screenshot())).convert("RGB")).astype(int)


def projector(status):
    """Page pixel coordinates (x right, y down) and clip w of world points, by the page's own
    view-projection matrix and canvas rectangle."""
    matrix = np.array(json.loads(status["viewProjection"])).reshape(4, 4).T  # column-major
    left, top, width, height = json.loads(status["canvas"])

    def project(points):
        points = np.atleast_2d(points)
        clip = np.c_[points, np.ones(len(points))] @ matrix.T
        ndc = clip[:, :3] / clip[:, 3:]
        return np.c_[left + (ndc[:, 0] + 1) / 2 * width,
                     top + (1 - ndc[:, 1]) / 2 * height], clip[:, 3]
    return project


def screen_radius(project, status, centre, radius):
    """A sphere's radius on screen: the centre and a point one radius away across the line of
    sight, both projected (independent of the page's point-size formula)."""
    camera = json.loads(status["camera"])
    sight = np.asarray(camera["target"]) - np.asarray(camera["eye"])
    across = np.cross(sight, [0.0, 0.0, 1.0])
    across /= np.linalg.norm(across)
    (a, b), _ = project(np.vstack([centre, centre + radius * across]))
    return float(np.linalg.norm(a - b))


def inside_triangles(points, triangles, margin):
    """Whether each 2D point lies inside any triangle, more than ``margin`` px from its edges
    (+1), outside all by more than ``margin`` (-1), or near an edge (0)."""
    result = np.full(len(points), -1)
    for a, b, c in triangles:
        edges = [(a, b), (b, c), (c, a)]
        area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        if abs(area) < 1e-9:
            continue
        distances = []
        for p, q in edges:
            edge = q - p
            cross = edge[0] * (points[:, 1] - p[1]) - edge[1] * (points[:, 0] - p[0])
            distances.append(np.sign(area) * cross / np.linalg.norm(edge))  # > 0 inside
        distances = np.min(distances, axis=0)
        result[distances > margin] = 1
        near = (np.abs(distances) <= margin) & (result != 1)
        result[near] = 0
    return result


def bar_colour(browser, picture, fraction):
    """The colour bar's colour at ``fraction`` of its length (drawn by the 2D canvas from the
    same stops: a second, independent renderer of the colour map)."""
    rect = json.loads(browser.evaluate(
        "JSON.stringify(document.getElementById('colorbar').getBoundingClientRect())"))
    x = int(rect["left"] + min(max(fraction, 0.0), 1.0) * (rect["width"] - 1) + 0.5)
    return picture[int(rect["top"] + rect["height"] / 2), x]


def crowded(project, status, states, index, where):
    """Whether another particle than ``index`` reaches pixel ``where`` on screen (in front or
    behind: either way the pixel is not a clean sample of particle ``index``)."""
    _, positions, radii, _ = states
    centres, _ = project(positions)
    for j in range(len(positions)):
        reach = screen_radius(project, status, positions[j], radii[j]) + 2.0
        if j != index and np.linalg.norm(centres[j] - where) < reach:
            return True
    return False


def field_values(state, field):
    _, _, radii, velocities = state
    return {"velocity": np.linalg.norm(velocities, axis=1), "radius": radii}[field]


@pytest.mark.parametrize(("frame", "field", "over"), [(0, "velocity", "run"),
                                                     (2, "velocity", "frame")])
def test_the_page_draws_every_particle_and_wall_of_the_frame_where_they_are(browser, run,
                                                                             frame, field,
                                                                             over):
    folder, url, states = run
    status = load(browser, url + f"?frame={frame}&field={field}&range={over}")
    picture = image(browser)
    time_, positions, radii, velocities = states[frame]
    walls = meshio.read(folder / f"walls/walls_{10 * frame:010d}.vtu")

    # counts: what was drawn is what the files hold
    assert int(status["frame"]) == frame
    assert int(status["particles"]) == len(positions) == 7
    assert int(status["triangles"]) == len(walls.cells_dict["triangle"]) == 12
    assert float(status["time"]) == time_

    project = projector(status)
    centres, _ = project(positions)
    assert status["field"] == field
    speed = field_values(states[frame], field)  # the colouring field, from the state
    # the colour range: over every frame of the run (the default) or over this frame
    spanned = np.concatenate([field_values(state, field) for state in states]) \
        if over == "run" else speed
    low, high = spanned.min(), spanned.max()
    assert status["rangeOver"] == over
    assert json.loads(status["range"]) == pytest.approx([low, high], rel=1e-6)
    checked = 0
    for i, (centre, radius) in enumerate(zip(centres, radii, strict=True)):
        if crowded(project, status, states[frame], i, centre):
            continue
        checked += 1
        expected = bar_colour(browser, picture, (speed[i] - low) / (high - low))
        x, y = int(centre[0]), int(centre[1])
        # the centre faces the camera: shading 1, so the colour bar's colour; SwiftShader and
        # the 2D canvas round differently and the bar is sampled at a whole pixel (the steepest
        # viridis segment changes ~2.3 levels a pixel): 8 levels of 255
        assert np.abs(picture[y, x] - expected).max() <= 8, (i, picture[y, x], expected)
        # true size: the disc reaches 0.8 of the projected radius and stops by 1.25 of it
        # (the sprite is the sphere's outline to within one pixel at these sizes)
        pixels = screen_radius(project, status, positions[i], radius)
        assert pixels > 6  # big enough on screen for the ring checks to mean something
        for angle in np.linspace(0, 2 * np.pi, 8, endpoint=False):
            direction = np.array([np.cos(angle), np.sin(angle)])
            inner = centre + 0.8 * pixels * direction
            outer = centre + (1.25 * pixels + 1.5) * direction
            if crowded(project, status, states[frame], i, outer):
                continue
            shade = 0.3 + 0.7 * np.sqrt(1 - 0.8 ** 2)  # viewer.js sphere shading at 0.8 r
            got = picture[int(inner[1]), int(inner[0])]
            assert np.abs(got - shade * expected).max() <= 14, (i, angle, got, shade * expected)
            backdrop = picture[int(outer[1]), int(outer[0])]
            # no particle colour there: background or grey glass (viridis is never grey)
            assert np.ptp(backdrop) <= 20, (i, angle, backdrop)
    assert checked >= 5

    check_walls(picture, status, project, walls, centres, positions, radii)


def test_the_same_speed_has_the_same_colour_in_every_frame(browser, tmp_path):
    """Two beans, still in place, whose speeds change between two frames: 0.1 and 0.5 m/s,
    then 0.5 and 2.0 m/s. With the whole run's range (the default) the bean at 0.5 m/s has
    one colour in both frames (where the bar puts 0.5 in 0.1 … 2.0); with each frame's own
    range it would be the top colour in one frame and the bottom in the other."""
    import granum as gr
    from granum.io import ParticleVTK

    sim = gr.Simulation(gr.Box(np.zeros(3), np.array([0.1, 0.06, 0.08])), dt=1e-4)
    bean = sim.add_material(gr.Material("soybean", 1200, 2.6e7, 0.25))
    sim.add_particles([[0.03, 0.03, 0.04], [0.07, 0.03, 0.04]], 0.008, bean,
                      velocity=[[0.1, 0, 0], [0, 0, 0.5]])
    writer = ParticleVTK(every_steps=10)
    writer.start(sim, tmp_path)
    writer.write(sim)
    sim.particles.velocity[:] = [[0, 0.5, 0], [2.0, 0, 0]]
    sim.step, sim.time = 10, 1e-3
    writer.write(sim)
    server, url = start(tmp_path)
    try:
        def colour(frame, bean, over):
            status = load(browser, url + f"?frame={frame}&field=velocity&range={over}")
            assert status["rangeOver"] == over and int(status["frame"]) == frame
            (centre,), _ = projector(status)(sim.particles.position[bean])
            picture = image(browser)
            return picture, picture[int(centre[1]), int(centre[0])]

        picture, first = colour(0, 1, "run")
        _, second = colour(1, 0, "run")
        expected = bar_colour(browser, picture, (0.5 - 0.1) / (2.0 - 0.1))
        # the page and the 2D-canvas bar round differently (see the test above): 8 levels
        assert np.abs(first - expected).max() <= 8, (first, expected)
        assert np.abs(second - expected).max() <= 8, (second, expected)
        # each frame's own range: the same speed at opposite ends of the bar
        _, top = colour(0, 1, "frame")
        _, bottom = colour(1, 0, "frame")
        assert np.abs(top - bar_colour(browser, picture, 1.0)).max() <= 8
        assert np.abs(bottom - bar_colour(browser, picture, 0.0)).max() <= 8
    finally:
        server.shutdown()
        server.server_close()


def check_walls(picture, status, project, walls, centres, positions, radii, sampled=200):
    """Pixels inside the projected wall triangles are glass, outside is the background."""
    left, top, width, height = json.loads(status["canvas"])
    xs, ys = np.meshgrid(np.linspace(left + 2, left + width - 3, 60),
                         np.linspace(top + 2, top + height - 3, 40))
    grid = np.c_[xs.ravel(), ys.ravel()]
    corners, _ = project(walls.points)
    coverage = inside_triangles(grid, corners[walls.cells_dict["triangle"]], margin=2.0)
    near_particle = np.zeros(len(grid), bool)
    for centre, position, radius in zip(centres, positions, radii, strict=True):
        reach = screen_radius(project, status, position, radius) + 3
        near_particle |= np.linalg.norm(grid - centre, axis=1) < reach
    samples = picture[grid[:, 1].astype(int), grid[:, 0].astype(int)]
    background = np.all(samples == BACKGROUND, axis=1)
    outside = (coverage == -1) & ~near_particle
    inside = (coverage == 1) & ~near_particle
    assert outside.sum() > sampled and inside.sum() > sampled  # both regions well sampled
    assert background[outside].all()
    assert not background[inside].any()


def test_the_page_follows_a_run_in_progress(browser, tmp_path):
    server, url = start(tmp_path)  # the run has written nothing yet
    try:
        status = load(browser, url)
        assert status["state"] == "empty"
        write_run(tmp_path, count=4, frames=2)
        started = time.monotonic()
        # the page re-reads the index every 2 s and, following, shows the newest frame
        status = json.loads(browser.wait_for(
            "(s => s.state === 'ready' && s.frame === '1' ? JSON.stringify(s) : '')"
            "(document.getElementById('status').dataset)", timeout=15))
        assert int(status["particles"]) == 4 and int(status["triangles"]) == 12
        assert time.monotonic() - started < 10
    finally:
        server.shutdown()
        server.server_close()


def test_walls_move_with_the_particles_nearest_frame_in_time(browser, tmp_path):
    """A gate plate written at its own times (0, 0.9, 2.2 ms) beside particle frames at 0, 1
    and 2 ms: each particle frame shows the gate frame nearest in time, where its file puts
    it."""
    from granum.io.pvd import TimeSeries, frame_name, write_mesh

    states = write_run(tmp_path, count=3, frames=3, walls=False)
    series = TimeSeries(tmp_path / "walls.pvd")
    (tmp_path / "walls").mkdir()
    gates = []
    for step, (time_, shift) in enumerate([(0.0, 0.0), (0.9e-3, 0.03), (2.2e-3, 0.06)]):
        # an upright plate across the line of sight, sliding along x
        corners = np.array([[0.01, 0.0, 0.0], [0.03, 0.0, 0.0], [0.03, 0.0, 0.08],
                            [0.01, 0.0, 0.08]]) + [shift, 0.03, 0.0]
        gate = meshio.Mesh(corners, [("triangle", np.array([[0, 1, 2], [0, 2, 3]]))])
        name = frame_name("walls", step)
        write_mesh(tmp_path / name, gate)
        series.add(time_, step, name)
        gates.append(gate)
    server, url = start(tmp_path)
    try:
        for frame, expected in [(0, 0), (1, 1), (2, 2)]:
            status = load(browser, url + f"?frame={frame}")
            assert int(status["wallFrame"]) == expected and int(status["triangles"]) == 2
            project = projector(status)
            _, positions, radii, _ = states[frame]
            centres, _ = project(positions)
            check_walls(image(browser), status, project, gates[expected], centres, positions,
                        radii, sampled=50)
    finally:
        server.shutdown()
        server.server_close()


def test_play_runs_through_the_frames(browser, run):
    _, url, states = run
    load(browser, url)
    browser.evaluate("document.getElementById('play').click()")
    status = json.loads(browser.wait_for(
        f"(s => s.frame === '{len(states) - 1}' ? JSON.stringify(s) : '')"
        "(document.getElementById('status').dataset)", timeout=15))
    assert float(status["time"]) == states[-1][0]
    # the series plot beside: its line is drawn (blue pixels on the white plot)
    picture = image(browser)
    rect = json.loads(browser.evaluate(
        "JSON.stringify(document.getElementById('plot').getBoundingClientRect())"))
    plot = picture[int(rect["top"]):int(rect["top"] + rect["height"]),
                   int(rect["left"]):int(rect["left"] + rect["width"])]
    line = (plot[..., 2] > 150) & (plot[..., 0] < 80)
    assert line.sum() > 50


def test_a_run_made_by_the_runner_is_drawn_whole(browser, tmp_path):
    """A real (short) run of the small test case — open box and cylinder, falling beans —
    with particle frames every 200 steps and wall frames every 600: every frame draws all the
    particles and triangles of its files, and the wall frame nearest in time."""
    import granum as gr
    from granum.io.pvd import TimeSeries
    from tests.case_helpers import small_case

    sim = gr.Simulation.from_case(small_case(run={"steps": 600}))
    gr.Runner(sim, tmp_path, progress=None).run()
    particles, walls = TimeSeries(tmp_path / "particles.pvd"), TimeSeries(tmp_path / "walls.pvd")
    particles.load(10**12)
    walls.load(10**12)
    assert [f[1] for f in particles.frames] == [0, 200, 400, 600]
    assert [f[1] for f in walls.frames] == [0, 600]
    server, url = start(tmp_path)
    try:
        for frame, wall_frame in [(1, 0), (2, 1), (3, 1)]:
            status = load(browser, url + f"?frame={frame}")
            points = meshio.read(tmp_path / particles.frames[frame][2]).points
            triangles = meshio.read(tmp_path / walls.frames[wall_frame][2]).cells_dict
            assert int(status["particles"]) == len(points) == len(sim.particles)
            assert int(status["wallFrame"]) == wall_frame
            assert int(status["triangles"]) == len(triangles["triangle"]) > 0
    finally:
        server.shutdown()
        server.server_close()
