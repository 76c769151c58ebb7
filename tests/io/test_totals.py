"""Factory and outlet totals in series.csv and summary.json, with units (issue #16, item 7).

One run: a factory rains 1 mm glass beads at 4000 /s from t = 0.01 to 0.06 s into a box whose
floor layer is an outlet; every bead falls into it and is deleted. The factory's totals are
checked against the analytic count rate·(t − start), the outlet's against the mass that left
the domain, and the fitted discharge rate against the factory's mass rate: in a steady stream
what goes in at the top comes out at the bottom.
"""

import csv
import json
import math

import numpy as np
import pytest

import granum as gr
from granum.insertion import BoxRegion, Factory, Outlet
from tests.case_helpers import glass_bead_box

R = 1e-3
RATE = 4000.0  # particles/s
INTERVAL = 0.005  # s between insertions
START, STOP, END = 0.01, 0.06, 0.12
BEAD = 2500.0 * 4.0 / 3.0 * math.pi * R ** 3  # kg


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("totals")
    sim, glass = glass_bead_box(seed=3)
    factory = sim.add_factory(Factory(BoxRegion((0.005, 0.005, 0.05), (0.035, 0.035, 0.075)),
                                      glass, R, rate=RATE, interval=INTERVAL, start=START,
                                      stop=STOP, velocity=(0, 0, -1.0)))
    outlet = sim.add_outlet(Outlet(BoxRegion((0, 0, 0), (0.04, 0.04, 0.01)), interval=1e-3))
    sim.add_output(gr.io.SeriesCSV(every=0.005))
    summary = gr.Runner(sim, out, until=END, progress=None).run()
    with open(out / "series.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    return sim, factory, outlet, out, summary, rows


def test_factory_inserted_count_and_mass_follow_the_rate(run):
    sim, factory, _, _, summary, rows = run
    # insertions come every INTERVAL, each bringing what is due since the last: the count at a
    # row is rate·(t − start) less at most one batch (rate·interval = 20 beads)
    batch = RATE * INTERVAL
    for row in rows:
        t = float(row["time"])
        due = RATE * (min(t, STOP) - START) if t > START else 0.0
        assert due - batch - 1e-9 <= int(row["factory0_inserted"]) <= due + 1e-9, t
        # one radius: the mass is the count times one bead's mass
        assert float(row["factory0_inserted_mass"]) == pytest.approx(
            int(row["factory0_inserted"]) * BEAD, rel=1e-12)
    assert factory.inserted == round(RATE * (STOP - START))  # 200: the window holds whole batches
    assert summary["factories"] == [{"index": 0, "inserted": 200,
                                     "inserted_mass": pytest.approx(200 * BEAD, rel=1e-12)}]
    # the rate columns integrate back to the totals (differences over the rows' times)
    times = np.array([float(r["time"]) for r in rows])
    rate = np.array([float(r["factory0_insertion_rate"]) for r in rows])
    assert np.sum(rate[1:] * np.diff(times)) == pytest.approx(200, abs=1e-6)


def test_outlet_removed_mass_is_the_mass_that_left_the_domain(run):
    sim, factory, outlet, _, summary, rows = run
    assert summary["escaped"] == 0
    left = factory.inserted_mass - float(sim.particles.mass.sum())
    assert outlet.mass == pytest.approx(left, rel=1e-12)
    assert outlet.count == factory.inserted - len(sim.particles)
    assert outlet.count > 150  # the stream did reach the outlet
    last = rows[-1]
    assert float(last["outlet0_removed_mass"]) == pytest.approx(outlet.mass, rel=1e-12)
    assert int(last["outlet0_removed"]) == outlet.count
    entry = summary["outlets"][0]
    assert entry["removed"] == outlet.count
    assert entry["removed_mass"] == pytest.approx(outlet.mass, rel=1e-12)
    times = np.array([float(r["time"]) for r in rows])
    flow = np.array([float(r["outlet0_mass_flow"]) for r in rows])
    assert np.sum(flow[1:] * np.diff(times)) == pytest.approx(outlet.mass, rel=1e-9)


def test_mean_discharge_rate_is_the_feed_rate(run):
    _, _, _, _, summary, _ = run
    entry = summary["outlets"][0]
    # 20–80 % of the removed mass falls in the steady part of the stream, where beads leave as
    # fast as they come: RATE·BEAD = 0.0419 kg/s. The feed comes in batches of 20 beads every
    # 5 ms, spread over the region's 25 mm of height (about 15 ms of fall at 1.5 m/s), so the
    # outflow is steady to about a batch in the window: 15 %
    assert entry["mean_discharge_rate"] == pytest.approx(RATE * BEAD, rel=0.15)
    assert START < entry["discharge_fit_start"] < entry["discharge_fit_end"] < END
    assert entry["discharge_fit_samples"] >= 3


def test_units_of_the_series_and_summary(run):
    _, _, _, out, summary, rows = run
    meta = json.loads((out / "series.meta.json").read_text())["columns"]
    assert list(meta) == list(rows[0])  # every column, in order
    expected = {"time": "s", "step": "", "kinetic_energy": "J", "mass_in_domain": "kg",
                "factory0_inserted": "", "factory0_inserted_mass": "kg",
                "factory0_insertion_rate": "1/s", "factory0_mass_rate": "kg/s",
                "outlet0_removed_mass": "kg", "outlet0_mass_flow": "kg/s"}
    for name, unit in expected.items():
        assert meta[name]["unit"] == unit, name
        assert meta[name]["description"], name
    for name in rows[0]:
        if "_force_" in name:
            assert meta[name]["unit"] == "N"
        if "_torque_" in name:
            assert meta[name]["unit"] == "N·m"
    units = summary["units"]
    assert units["mean_discharge_rate"] == "kg/s" and units["dt"] == "s"
    assert units["removed_mass"] == "kg" and units["force"] == "N"
    assert json.loads((out / "summary.json").read_text())["units"] == units
    assert "series.meta.json" in summary["files"]


def numeric_keys(node, found):
    if isinstance(node, dict):
        for key, value in node.items():
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                found.add(key)
            if isinstance(value, list) and value and all(
                    isinstance(v, (int, float)) for v in value):
                found.add(key)
            numeric_keys(value, found)
    elif isinstance(node, list):
        for value in node:
            numeric_keys(value, found)
    return found


def test_every_numeric_key_of_the_summary_has_a_unit(run):
    _, _, _, _, summary, _ = run
    keys = numeric_keys({k: v for k, v in summary.items() if k != "units"}, set())
    keys -= {"escaped_ids"}  # particle ids, not a figure
    assert keys <= set(summary["units"]), keys - set(summary["units"])
