"""Reading a run folder back: ``granum.open_run(folder)``, the EDEMpy-style reader.

::

    run = granum.open_run("out/hopper")
    run.series                      # pandas DataFrame of series.csv; run.units["time"] == "s"
    frame = run.frames.at(0.5)      # the particle frame nearest t = 0.5 s
    frame.position, frame.velocity, frame.ids, frame["force"]
    run.wall_loads["hopper"]        # time, force_x … torque_z of one wall
    run.contacts[-1].pairs          # particle ids of each contact in the last contact frame
    run.bonds[-1]["normal_force"]   # a bonded case: the bonds of the last bond frame
    run.bond_breaks                 # time, x, y, z, mode, first, second of every breakage
    run.case, run.summary

Everything is read when first asked for and read again when its file changed, so a run still in
progress can be followed (its frames, series and index are all written atomically: what is
listed is complete). ``summary.json`` exists only once a run has ended.

Where the units come from: ``series.meta.json`` (written beside ``series.csv`` when a run starts)
when the folder has one; an older run without it gets the units of granum's own columns.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import numpy as np

from . import bond_output, run_folder
from . import units as units_table
from .frame_reader import (
    BodyFrame,
    BondFrame,
    ContactFrame,
    FrameSeries,
    ParticleFrame,
    RunReadError,
    WallFrame,
)

SERIES = "series.csv"
SERIES_META = "series.meta.json"
CASE_COPY = run_folder.CASE_COPY

#: a wall's load columns in series.csv: ``<label>_force_x`` … ``<label>_torque_z``
WALL_COLUMN = re.compile(r"^(?P<label>.+)_(?P<kind>force|torque)_(?P<axis>[xyz])$")

def column_unit(name: str) -> str | None:
    """The unit of one of granum's own series columns (from :mod:`granum.io.units`, the one
    table the writers use too), or None when the name is not one of them."""
    unit, description = units_table.describe(name)
    return unit if description else None


class _FileCache:
    """A value computed from a file, recomputed when the file changed (mtime, size, inode)."""

    def __init__(self, path: Path, load):
        self.path, self.load = path, load
        self.stamp, self.value = None, None

    def get(self):
        stat = os.stat(self.path)
        stamp = (stat.st_mtime_ns, stat.st_size, stat.st_ino)
        if stamp != self.stamp:
            self.value, self.stamp = self.load(self.path), stamp
        return self.value


def _missing(folder: Path, name: str, why: str) -> RunReadError:
    return RunReadError(f"no {name} in {folder}: {why}")


class Run:
    """A granum run folder (see :func:`open_run`)."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self._series = _FileCache(self.folder / SERIES, self._read_series)
        self._breaks = _FileCache(self.folder / bond_output.FILE_NAME, bond_output.read_breaks)
        self._meta = _FileCache(self.folder / SERIES_META,
                                lambda p: json.loads(p.read_text(encoding="utf-8")))
        self._summary = _FileCache(self.folder / run_folder.SUMMARY,
                                   lambda p: json.loads(p.read_text(encoding="utf-8")))
        self._frames = {}

    # -- the case and the run's own figures ------------------------------------------------
    @property
    def summary(self) -> dict:
        """summary.json as a dict (written when the run ends, also when interrupted)."""
        if not (self.folder / run_folder.SUMMARY).is_file():
            raise _missing(self.folder, run_folder.SUMMARY, "it is written when the run ends; "
                           "this run is still going, or was stopped at once (a second Ctrl-C)")
        return self._summary.get()

    @property
    def case(self) -> dict:
        """The case the run was made from: ``case.yaml`` (the copy written when the run starts)
        or, for older runs, the case text stored in ``checkpoint.h5``."""
        text = self.case_text
        import yaml

        return yaml.safe_load(text)

    @property
    def case_text(self) -> str:
        copy = self.folder / CASE_COPY
        if copy.is_file():
            return copy.read_text(encoding="utf-8")
        checkpoint = self.folder / "checkpoint.h5"
        if checkpoint.is_file():
            import h5py

            try:
                with h5py.File(checkpoint, "r") as handle:
                    text = str(handle.attrs.get("case_yaml", ""))
            except OSError as error:
                raise RunReadError(f"{checkpoint} cannot be read ({error}) and there is no "
                                   f"{CASE_COPY} beside it to take the case from") from None
            if text:
                return text
        raise _missing(self.folder, CASE_COPY, "neither a copy of the case nor a checkpoint "
                       "holding it (runs write case.yaml when they start)")

    @property
    def materials(self) -> list[str]:
        """Material names in the order of the frames' ``material`` index."""
        if (self.folder / run_folder.SUMMARY).is_file():
            names = self.summary.get("materials")
            if names:
                return list(names)
        return [m["name"] for m in self.case.get("materials", [])]

    @property
    def densities(self) -> np.ndarray | None:
        """Density (kg/m³) of each material, in frame ``material`` order; None without a case."""
        try:
            case = self.case
        except RunReadError:
            return None
        by_name = {m["name"]: float(m["density"]) for m in case.get("materials", [])}
        try:
            return np.array([by_name[name] for name in self.materials])
        except KeyError:
            return None

    # -- the time series ---------------------------------------------------------------------
    def _read_series(self, path):
        import pandas

        # the floats were written with repr(): read them back to the last bit (pandas 3 does
        # by default and deprecates the option)
        exact = {} if int(pandas.__version__.split(".")[0]) >= 3 else {
            "float_precision": "round_trip"}
        return pandas.read_csv(path, **exact)

    @property
    def series(self):
        """series.csv as a pandas DataFrame (one row per write; units in :attr:`units`, also
        in ``series.attrs["units"]``)."""
        if not (self.folder / SERIES).is_file():
            raise _missing(self.folder, SERIES, "the case has no series_csv output (add "
                           "'- {type: series_csv, every: 0.01}' under outputs), or the run has "
                           "not started")
        frame = self._series.get().copy()
        frame.attrs["units"] = self.units
        return frame

    def _columns_meta(self) -> dict:
        if (self.folder / SERIES_META).is_file():
            columns = self._meta.get().get("columns", {})
            if isinstance(columns, dict):
                return columns
        return {}

    @property
    def units(self) -> dict[str, str]:
        """Unit of each series column ("" dimensionless), from series.meta.json when the run
        wrote one, else granum's own columns' units."""
        meta = self._columns_meta()
        names = list(self._series.get().columns) if (self.folder / SERIES).is_file() else []
        units = {}
        for name in dict.fromkeys([*names, *meta]):
            entry = meta.get(name)
            unit = entry.get("unit") if isinstance(entry, dict) else None
            if unit is None:
                unit = column_unit(name)
            if unit is not None:
                units[name] = unit
        return units

    @property
    def descriptions(self) -> dict[str, str]:
        """What each series column means, from series.meta.json (empty without one)."""
        return {name: entry.get("description", "") for name, entry in
                self._columns_meta().items() if isinstance(entry, dict)}

    @property
    def wall_labels(self) -> list[str]:
        """Labels of the walls that have load columns in the series, in column order."""
        labels = []
        for name in self._series.get().columns if (self.folder / SERIES).is_file() else []:
            match = WALL_COLUMN.match(name)
            if match and match["label"] not in labels:
                labels.append(match["label"])
        return labels

    @property
    def wall_loads(self) -> dict:
        """Each wall's loads over time: ``{label: DataFrame(time, step, force_x, force_y,
        force_z, torque_x, torque_y, torque_z)}`` (N, N·m; what the particles exert on it)."""
        series = self.series
        out = {}
        for label in self.wall_labels:
            columns = {f"{kind}_{axis}": f"{label}_{kind}_{axis}"
                       for kind in ("force", "torque") for axis in "xyz"}
            columns = {short: long for short, long in columns.items() if long in series}
            keep = [c for c in ("time", "step") if c in series]
            table = series[keep + list(columns.values())].rename(
                columns={long: short for short, long in columns.items()})
            table.attrs["units"] = {short: units_table.unit(long) for short, long in
                                    {"time": "time", "step": "step", **columns}.items()}
            out[label] = table
        return out

    # -- frames ------------------------------------------------------------------------------
    def _series_of(self, prefix, frame_type) -> FrameSeries:
        if prefix not in self._frames:
            self._frames[prefix] = FrameSeries(self.folder / f"{prefix}.pvd", frame_type)
        series = self._frames[prefix]
        if series.densities is None and frame_type is ParticleFrame:
            series.densities = self.densities
        return series

    @property
    def frames(self) -> FrameSeries:
        """Particle frames (particles.pvd): ``len``, ``times``, ``steps``, ``[i]``, ``at(t)``,
        iteration; each a :class:`~granum.io.frame_reader.ParticleFrame`."""
        return self._series_of("particles", ParticleFrame)

    @property
    def body_frames(self) -> FrameSeries:
        """Clump frames (bodies.pvd, written by the ``bodies_vtk`` output), each a
        :class:`~granum.io.frame_reader.BodyFrame`: give them to the frame-series measurements
        (``granum.analysis.plane_crossings(run.body_frames, ...)``) to count clumps."""
        return self._series_of("bodies", BodyFrame)

    @property
    def wall_frames(self) -> FrameSeries:
        """Wall surface frames (walls.pvd), each a :class:`~granum.io.frame_reader.WallFrame`."""
        return self._series_of("walls", WallFrame)

    @property
    def contacts(self) -> FrameSeries:
        """Contact network frames (contacts.pvd), each a
        :class:`~granum.io.frame_reader.ContactFrame`."""
        return self._series_of("contacts", ContactFrame)

    @property
    def bonds(self) -> FrameSeries:
        """Bond frames (bonds.pvd, written by the ``bonds_vtk`` output), each a
        :class:`~granum.io.frame_reader.BondFrame`."""
        return self._series_of("bonds", BondFrame)

    @property
    def bond_breaks(self):
        """Every bond breakage so far (bond_breaks.csv, :mod:`granum.io.bond_output`) as a
        pandas DataFrame: ``time`` (s), ``x``, ``y``, ``z`` (m, where the bond broke),
        ``mode`` (``tensile`` or ``shear``), ``first``, ``second`` (particle ids)."""
        if not (self.folder / bond_output.FILE_NAME).is_file():
            raise _missing(self.folder, bond_output.FILE_NAME, "the case has no bonds, or the "
                           "run has not started")
        return self._breaks.get().copy()

    def __repr__(self):
        return f"Run({str(self.folder)!r})"


def open_run(folder) -> Run:
    """Open a granum run folder (finished or in progress) for reading; see :class:`Run`.

    Raises :class:`~granum.io.frame_reader.RunReadError` when ``folder`` does not exist or
    holds none of the files a granum run writes (it names them)."""
    folder = Path(folder)
    if not folder.is_dir():
        what = "is a file, not a folder" if folder.exists() else "does not exist"
        raise RunReadError(f"{folder} {what}: give the output folder of a run (granum run "
                           "CASE --out FOLDER)")
    names, prefixes = run_folder._names()
    expected = [*names, CASE_COPY, SERIES_META]
    # a frame folder without frames: a run that has not written its first frame yet
    if not any((folder / name).is_file() for name in expected) and not any(
            (folder / prefix).is_dir() for prefix in prefixes):
        raise RunReadError(f"{folder} is not a granum run folder: it holds none of "
                           f"{', '.join(dict.fromkeys(expected))} (nor frames under "
                           f"{', '.join(p + '/' for p in prefixes)})")
    return Run(folder)
