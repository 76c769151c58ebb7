"""What a user sees of a run (issue #16): the compile notice (item 5) and the run from Python
with the command line's outputs and progress (item 10)."""

import io
import xml.etree.ElementTree as ET
from pathlib import Path
from types import SimpleNamespace

import granum as gr
from granum import kernel_cache
from granum.cli import main
from tests.case_helpers import small_case, write_case


def test_a_kernel_without_cached_machine_code_is_not_cached(tmp_path):
    source = tmp_path / "granum_kernel_abc.py"
    source.write_text("")
    module = SimpleNamespace(__file__=str(source))
    assert not kernel_cache.kernel_cached(module)
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    (cache / "granum_kernel_abc.compute_forces-759.py311.nbi").write_text("")
    assert not kernel_cache.kernel_cached(module)  # the stepping kernel is what takes long
    (cache / "granum_kernel_abc.advance-684.py311.nbi").write_text("")
    assert kernel_cache.kernel_cached(module)


def test_machine_code_kept_under_numba_cache_dir_counts_as_cached(tmp_path, monkeypatch):
    """With $NUMBA_CACHE_DIR set Numba keeps the index there, not beside the module: a run
    must not announce a compile it will not do."""
    import importlib.util

    import numba

    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path / "numba"))
    source = tmp_path / "granum_kernel_elsewhere.py"
    source.write_text("import numba\n\n\n@numba.njit(cache=True)\ndef advance(x):\n"
                      "    return x + 1\n")
    spec = importlib.util.spec_from_file_location("granum_kernel_elsewhere", source)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert not kernel_cache.kernel_cached(module)
    assert module.advance(1) == 2  # compiles and saves the machine code
    assert kernel_cache.kernel_cached(module)
    assert not (tmp_path / "__pycache__").exists()  # it is not beside the module


def test_the_kernels_in_use_are_cached_after_a_run():
    sim = gr.Simulation.from_case(small_case(run={"steps": 2}))
    sim.run(steps=2)
    assert kernel_cache.kernel_cached(sim._module)
    assert kernel_cache.compile_notice(sim) is None  # no notice when nothing compiles


def test_an_uncompiled_kernel_is_announced_with_its_laws_and_then_ready(tmp_path,
                                                                         monkeypatch):
    monkeypatch.setattr(kernel_cache, "kernel_cached", lambda module: False)
    monkeypatch.setattr(kernel_cache, "phases_cached", lambda module: False)
    monkeypatch.setattr(kernel_cache, "_folder", lambda folder=None: tmp_path)
    stream = io.StringIO()
    sim = gr.Simulation.from_case(small_case(run={"steps": 60}))
    gr.Runner(sim, tmp_path / "run", progress="log", stream=stream).run()
    lines = stream.getvalue().splitlines()
    notice = next(i for i, line in enumerate(lines) if "compiling the contact kernels" in line)
    assert "normal:hertz + tangential:mindlin" in lines[notice]
    assert f"about {kernel_cache.USUAL_COMPILE_SECONDS:.0f} s" in lines[notice]
    ready = next(i for i, line in enumerate(lines) if line.startswith("granum: kernels ready ("))
    progress = [i for i, line in enumerate(lines) if "ETA" in line]
    assert notice < ready < progress[0]
    # the time measured is kept and quoted next time
    seconds, source = kernel_cache.usual_seconds(tmp_path)
    assert source == "the last such compile on this machine" and seconds >= 0
    assert f"about {seconds:.0f} s (the last such compile" in kernel_cache.compile_notice(sim)
    # a law kernel whose phases are cached is quoted from its own memory
    monkeypatch.setattr(kernel_cache, "phases_cached", lambda module: True)
    assert (f"about {kernel_cache.USUAL_LAW_SECONDS:.0f} s (measured on a 2-core machine)"
            in kernel_cache.compile_notice(sim))


def _files(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file()}


def test_python_run_writes_what_granum_run_writes_and_shows_progress(tmp_path, capsys):
    case = small_case(run={"steps": 300})
    path = write_case(tmp_path / "case.yaml", case)
    assert main(["run", str(path), "--out", str(tmp_path / "cli"), "--progress", "none"]) == 0
    capsys.readouterr()

    stream = io.StringIO()
    sim = gr.Simulation.from_case(path)
    summary = sim.run(steps=300, out=tmp_path / "python", progress="log", stream=stream)
    assert _files(tmp_path / "python") == _files(tmp_path / "cli")
    assert summary["final"]["step"] == 300
    text = stream.getvalue()
    assert "100%" in text and "step 300/300" in text and "ETA" in text
    captured = capsys.readouterr()
    assert "ETA" not in captured.err + captured.out  # all of it on the stream given


def test_python_run_in_phases_continues_one_run_folder(tmp_path):
    sim = gr.Simulation.from_case(small_case(run={"steps": 200}))
    sim.outputs = []  # as a script builds it: no writers given
    stream = io.StringIO()
    sim.run(steps=100, out=tmp_path, progress=None, stream=stream)
    assert "no outputs were added" in stream.getvalue()
    summary = sim.run(steps=100, out=tmp_path, stream=stream)  # the second phase
    assert summary["final"]["step"] == 200
    indexed = [d.get("file") for d in ET.parse(tmp_path / "particles.pvd").iter("DataSet")]
    steps = sorted(int(p.stem.split("_")[-1]) for p in (tmp_path / "particles").glob("*.vtu"))
    assert steps[0] == 0 and steps[-1] == 200 and len(steps) == len(set(steps))
    rows = (tmp_path / "series.csv").read_text().splitlines()
    assert rows[1].split(",")[1] == "0" and rows[-1].split(",")[1] == "200"
    assert sorted(int(Path(f).stem.split("_")[-1]) for f in indexed) == steps


def test_progress_without_an_output_folder_goes_to_the_stream(tmp_path):
    sim = gr.Simulation.from_case(small_case())
    stream = io.StringIO()
    assert sim.run(steps=40, progress="log", stream=stream) is None
    assert sim.step == 40
    assert "step 40/40" in stream.getvalue() and "100%" in stream.getvalue()
    assert not list(tmp_path.iterdir())  # nothing written


def test_progress_without_an_output_folder_announces_a_compile(monkeypatch, tmp_path):
    monkeypatch.setattr(kernel_cache, "kernel_cached", lambda module: False)
    monkeypatch.setattr(kernel_cache, "phases_cached", lambda module: False)
    monkeypatch.setattr(kernel_cache, "_folder", lambda folder=None: tmp_path)
    sim = gr.Simulation.from_case(small_case())
    stream = io.StringIO()
    sim.run(steps=20, progress="log", stream=stream)
    text = stream.getvalue()
    assert text.index("compiling the contact kernels") < text.index("kernels ready (") < \
        text.index("ETA")
    assert sim.step == 20
