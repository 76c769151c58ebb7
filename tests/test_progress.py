"""The progress display's ETA (issue #16, item 5): honest after the warm-up, ``--`` before.

A fake clock drives :class:`granum.runner.Progress` through a run whose first chunk spends 60 s
compiling and whose later chunks take 0.5 s ± 20 % (seeded noise): the old display, a rate over
the last 10 s that still held the compile, said about 14 minutes for a run of about a minute.
"""

import io
import re
from types import SimpleNamespace

import numpy as np
import pytest

from granum.runner import Progress


class FakeClock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def fake_run(chunk_seconds, chunk_steps=1000, compile_seconds=60.0):
    """(Progress, stream, list of (ETA shown, true time left)) for one run."""
    clock = FakeClock()
    total = chunk_steps * len(chunk_seconds)
    stream = io.StringIO()
    progress = Progress(stream, total, total * 1e-5, mode="log", log_every=0.0, clock=clock)
    sim = SimpleNamespace(step=0, time=0.0, particles=[0] * 100)
    progress.update(sim)
    seen = []
    for index, seconds in enumerate(chunk_seconds):
        clock.now += seconds + (compile_seconds if index == 0 else 0.0)
        sim.step += chunk_steps
        sim.time = sim.step * 1e-5
        progress.update(sim)
        left = float(np.sum(chunk_seconds[index + 1:]))
        seen.append((progress.eta(sim.step), left))
    return progress, stream, seen


def test_eta_is_unknown_until_a_chunk_after_the_first_is_measured():
    _, stream, seen = fake_run(np.full(10, 0.5))
    assert seen[0][0] is None  # the first chunk (the compile) measures nothing
    lines = stream.getvalue().splitlines()
    assert "ETA --" in lines[0] and "-- particle-steps/s" in lines[0]
    assert seen[1][0] is not None and "ETA --" not in lines[1]


def test_eta_after_the_warm_up_is_within_a_quarter_of_the_time_left():
    rng = np.random.default_rng(5)
    chunks = 0.5 * (1.0 + rng.uniform(-0.2, 0.2, 120))  # a minute of steady chunks
    _, stream, seen = fake_run(chunks)
    # from the third chunk on (two measured after the compile) the recent-rate ETA stays within
    # 25 % of the true time left: chunk times vary ±20 % and the rate averages at least 3 of
    # them, so the error of the mean rate is well inside 20 %; the tail (under 5 s left, where
    # one chunk's noise is a large share) is left out
    for eta, left in seen[2:]:
        if left > 5.0:
            assert eta == pytest.approx(left, rel=0.25)
    text = stream.getvalue().splitlines()[2]
    shown = re.search(r"ETA (\d+):(\d\d)", text)
    assert shown and int(shown[1]) * 60 + int(shown[2]) == pytest.approx(seen[2][1], rel=0.25)


def test_eta_follows_a_change_of_speed_within_the_window():
    # the factory has filled the domain: chunks take 1.0 s instead of 0.25 s from chunk 40 on.
    # No rate predicts a change to come, but once the recent 20 s (Progress.window) hold only
    # slow chunks the ETA is the truth again (within 25 %, as above); a mean over the whole run
    # would still say far too little
    chunks = np.r_[np.full(40, 0.25), np.full(80, 1.0)]
    _, _, seen = fake_run(chunks)
    after = 40 + 21  # 21 slow chunks: more than the 20 s window
    for eta, left in seen[after:]:
        if left > 5.0:
            assert eta == pytest.approx(left, rel=0.25)
    whole_run_mean = 1000 * len(chunks) / (60.0 + chunks.sum())
    assert abs(1000 * 40 / whole_run_mean - seen[after + 19][1]) > 0.25 * seen[after + 19][1]
