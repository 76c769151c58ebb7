"""The README's Python examples run as written (an example that no test runs rots)."""

import re
import shutil
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_blocks_run_in_order(tmp_path, monkeypatch, capsys):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert len(blocks) >= 2
    # the blocks write under out/ and read the demo's case from examples/, as from a clone:
    # run them in a scratch folder holding that case
    (tmp_path / "examples").mkdir()
    shutil.copy(README.parent / "examples" / "soybean_box.yaml", tmp_path / "examples")
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for block in blocks:
        exec(compile(block, str(README), "exec"), namespace)
    sim = namespace["sim"]
    # the first example settles 300 soybeans for 0.3 s: the floor then carries most of their
    # weight (a bed still rocking at 0.3 s, so only a loose bound: within 20 %)
    weight = sim.particles.mass.sum() * 9.81
    assert abs(namespace["floor"].force[2] + weight) < 0.2 * weight
    # the run reader gives back what the demo's run holds
    demo, run = namespace["demo"], namespace["run"]
    assert len(run.frames[-1]) == len(demo.particles)
    assert run.series["time"].iloc[-1] == demo.time
