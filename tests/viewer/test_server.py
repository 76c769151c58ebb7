"""The viewer's server: what it sends is what the run's files hold, it follows a run in
progress, and bad input is refused by name. No browser needed (see test_browser.py)."""

import json
import subprocess
import sys
import urllib.error
import urllib.request

import meshio
import numpy as np
import pytest

from granum.errors import ConfigurationError
from granum.viewer import start
from granum.viewer.data import RunFolder
from tests.viewer.run_folder import write_run


def get(url):
    with urllib.request.urlopen(url, timeout=10) as reply:
        return reply.read(), reply.headers


def unpack(body, arrays):
    """Split a binary reply by the format in granum.viewer.data.pack (written again here from
    its description, not imported, so a change of format on one side fails this test)."""
    length = int(np.frombuffer(body[:4], "<u4")[0])
    header = json.loads(body[4:4 + length])
    out, offset = [], 4 + length
    for dtype, count in arrays(header):
        size = np.dtype(dtype).itemsize * count
        out.append(np.frombuffer(body[offset:offset + size], dtype))
        offset += size
    assert offset == len(body)
    return header, out


@pytest.fixture()
def served(tmp_path):
    states = write_run(tmp_path, count=7, frames=3)
    server, url = start(tmp_path)
    yield tmp_path, url, states
    server.shutdown()
    server.server_close()


def test_a_particle_frame_arrives_as_float32_positions_radii_and_speeds(served):
    folder, url, states = served
    body, headers = get(url + "api/particles?frame=2&field=velocity")
    header, (position, radius, speed) = unpack(body, lambda h: [
        ("<f4", 3 * h["count"]), ("<f4", h["count"]), ("<f4", h["count"])])
    time, expected_position, expected_radius, velocity = states[2]
    assert header["count"] == 7 and header["frame"] == 2 and header["time"] == time
    # float32 holds 24 bits: 6e-8 relative, i.e. < 1e-8 m in this 0.1 m box
    np.testing.assert_allclose(position.reshape(-1, 3), expected_position, rtol=0, atol=1e-8)
    np.testing.assert_allclose(radius, expected_radius, rtol=1e-7)
    # a vector field is sent as its magnitude (the speed), computed here from the state
    np.testing.assert_allclose(speed, np.linalg.norm(velocity, axis=1), rtol=1e-6)
    assert header["min"] == pytest.approx(speed.min(), rel=1e-6)
    assert header["max"] == pytest.approx(speed.max(), rel=1e-6)
    assert float(headers["X-Granum-Seconds"]) >= 0.0


def test_the_whole_runs_colour_range_spans_every_frame_so_far(served):
    """/api/range: the field over every frame (the page's default colour range, so the same
    speed gets the same colour in every frame); a frame's own range comes with the frame."""
    folder, url, states = served
    speeds = [np.linalg.norm(velocity, axis=1) for *_, velocity in states]
    whole = np.concatenate(speeds)
    answer = json.loads(get(url + "api/range?field=velocity")[0])
    # float64 in the frame files and here: equal but for the sum's rounding in the norm
    assert answer["field"] == "velocity" and answer["frames"] == 3
    assert answer["min"] == pytest.approx(whole.min(), rel=1e-12)
    assert answer["max"] == pytest.approx(whole.max(), rel=1e-12)
    for frame in range(3):
        header = _header(url, frame)
        assert header["min"] == pytest.approx(speeds[frame].min(), rel=1e-12)
        assert header["max"] == pytest.approx(speeds[frame].max(), rel=1e-12)
    # a run in progress: a fourth frame joins the range (faster beans widen it)
    later = write_run(folder, count=7, frames=4, seed=3, spread=0.25)
    later_whole = np.concatenate([np.linalg.norm(v, axis=1) for *_, v in later])
    answer = json.loads(get(url + "api/range?field=velocity")[0])
    assert answer["frames"] == 4
    assert answer["max"] == pytest.approx(later_whole.max(), rel=1e-12)
    with pytest.raises(urllib.error.HTTPError) as caught:
        get(url + "api/range?field=colour")
    assert caught.value.code == 400 and "velocity" in json.loads(caught.value.read())["error"]


def _header(url, frame):
    body = get(url + f"api/particles?frame={frame}&field=velocity")[0]
    length = int(np.frombuffer(body[:4], "<u4")[0])
    return json.loads(body[4:4 + length])


def test_the_walls_sent_are_the_triangles_of_the_wall_frame_file(served):
    folder, url, states = served
    body, _ = get(url + f"api/walls?time={states[1][0]}")
    header, (vertices, triangles) = unpack(body, lambda h: [
        ("<f4", 3 * h["vertices"]), ("<u4", 3 * h["triangles"])])
    mesh = meshio.read(folder / header["file"])
    assert header["frame"] == 1
    # a closed box of six planes clipped to the domain: six rectangles, two triangles each
    assert header["triangles"] == 12 == len(mesh.cells_dict["triangle"])
    np.testing.assert_array_equal(triangles.reshape(-1, 3), mesh.cells_dict["triangle"])
    np.testing.assert_allclose(vertices.reshape(-1, 3), mesh.points, atol=1e-8)


def test_the_wall_frame_nearest_in_time_is_chosen(tmp_path):
    from granum.io.pvd import TimeSeries, frame_name, write_mesh

    (tmp_path / "walls").mkdir()
    triangle = meshio.Mesh(np.eye(3), [("triangle", [[0, 1, 2]])])
    index = TimeSeries(tmp_path / "walls.pvd")
    for step, time in enumerate([0.0, 2.0, 4.0]):
        write_mesh(tmp_path / frame_name("walls", step), triangle)
        index.add(time, step, frame_name("walls", step))
    run = RunFolder(tmp_path)
    frame = lambda time: run.walls(time)[0]["frame"]  # noqa: E731
    assert [frame(2.9), frame(3.1), frame(-1.0), frame(9.0)] == [1, 2, 0, 2]
    assert frame(3.0) == 1  # a tie: the earlier frame
    assert RunFolder(tmp_path / "walls").walls(1.0)[0]["frame"] is None  # no wall frames


def test_the_series_comes_by_column_with_units_from_the_sidecar(served):
    folder, url, states = served
    (folder / "series.meta.json").write_text(json.dumps(
        {"columns": {"kinetic_energy": {"unit": "J", "description": "translational"}}}))
    series = json.loads(get(url + "api/series")[0])
    assert series["data"]["time"] == [s[0] for s in states]
    assert series["units"]["kinetic_energy"] == "J"


def test_bad_requests_name_the_parameter_and_the_range(served):
    folder, url, _ = served
    for query, words in [("frame=7", ["frame", "[0, 2]"]), ("frame=x", ["frame", "whole"]),
                         ("frame=0&field=colour", ["field", "velocity", "radius"])]:
        with pytest.raises(urllib.error.HTTPError) as caught:
            get(url + "api/particles?" + query)
        assert caught.value.code == 400
        message = json.loads(caught.value.read())["error"]
        assert all(word in message for word in words), message
    for path in ["static/..%2Fdata.py", "static/data.py", "nothing"]:
        with pytest.raises(urllib.error.HTTPError) as caught:
            get(url + path)
        assert caught.value.code == 404


def test_a_missing_folder_or_a_taken_port_is_refused_by_name(tmp_path):
    with pytest.raises(ConfigurationError, match="RUN_FOLDER"):
        RunFolder(tmp_path / "no such run")
    server, url = start(tmp_path)
    try:
        port = server.server_address[1]
        with pytest.raises(ConfigurationError, match="--port"):
            start(tmp_path, port=port)
    finally:
        server.shutdown()
        server.server_close()
    with pytest.raises(ConfigurationError, match=r"--port.*65535"):
        start(tmp_path, port=70000)


def test_granum_view_serves_the_folder_until_stopped(tmp_path):
    write_run(tmp_path, frames=1)
    process = subprocess.Popen([sys.executable, "-m", "granum.cli", "view", str(tmp_path),
                                "--port", "0", "--no-browser"], stderr=subprocess.PIPE,
                               text=True)
    try:
        line = process.stderr.readline()
        assert "http://127.0.0.1:" in line, line
        url = line.split(" at ")[1].split()[0]
        page, headers = get(url)
        assert b"granum view" in page and headers["Content-Type"].startswith("text/html")
        assert json.loads(get(url + "api/index")[0])["frames"] == [0.0]
    finally:
        process.terminate()
        process.wait(timeout=10)
    missing = subprocess.run([sys.executable, "-m", "granum.cli", "view",
                              str(tmp_path / "absent"), "--no-browser"], capture_output=True,
                             text=True, timeout=60)
    assert missing.returncode == 2 and "RUN_FOLDER" in missing.stderr


def test_quads_in_a_wall_frame_are_sent_as_two_triangles_each(tmp_path):
    from granum.io.pvd import TimeSeries, frame_name, write_mesh

    (tmp_path / "walls").mkdir()
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    write_mesh(tmp_path / frame_name("walls", 0), meshio.Mesh(square, [("quad", [[0, 1, 2, 3]])]))
    TimeSeries(tmp_path / "walls.pvd").add(0.0, 0, frame_name("walls", 0))
    header, (vertices, triangles) = RunFolder(tmp_path).walls(0.0)
    assert header["triangles"] == 2
    faces = triangles.reshape(-1, 3)
    # the two triangles cover the unit square: their areas add up to 1
    area = sum(0.5 * np.linalg.norm(np.cross(square[b] - square[a], square[c] - square[a]))
               for a, b, c in faces)
    assert area == pytest.approx(1.0)


def test_a_frame_with_no_particles_yet_is_shown_empty(tmp_path):
    """A factory-fed run writes its first frames before any particle exists; meshio cannot
    read such a frame back, the viewer can (an empty frame, its fields named)."""
    import granum as gr
    from granum.io import ParticleVTK

    sim = gr.Simulation(gr.Box(np.zeros(3), np.ones(3)), dt=1e-4)
    bean = sim.add_material(gr.Material("soybean", 1200, 2.6e7, 0.25))
    writer = ParticleVTK(every_steps=1)
    writer.start(sim, tmp_path)
    writer.write(sim)  # no particles yet
    sim.add_particles([[0.5, 0.5, 0.5]], 0.01, bean)
    sim.step, sim.time = 1, 1e-4
    writer.write(sim)
    with pytest.raises(ValueError):  # why the viewer reads empty frames itself
        meshio.read(tmp_path / "particles/particles_0000000000.vtu")
    run = RunFolder(tmp_path)
    assert {f["name"] for f in run.index()["fields"]} >= {"radius", "velocity"}
    header, (position, radius, speed) = run.particles(0, "velocity")
    assert header["count"] == 0 and len(position) == len(radius) == len(speed) == 0
    assert run.particles(1, "radius")[0]["count"] == 1
