"""A CSV time series of global figures: time (s), step, particles, kinetic and rotational
energy (J), potential energy (J), contact count, particle mass in the domain (kg), and each
wall's force (N) and torque (N·m) as ``<wall>_force_x`` ... columns, then each factory's and
outlet's totals and rates (:mod:`granum.io.totals`: ``factoryK_inserted``,
``outletK_removed_mass``, ``outletK_mass_flow`` in kg/s since the previous row on the
writer's schedule, ...).

One header row of plain names, so ``pandas.read_csv`` reads it as is; the unit and meaning of
every column are in the sidecar ``series.meta.json`` (:mod:`granum.io.units`), written
atomically when the series starts.

The file is rewritten atomically at every write (rows kept in memory) rather than appended, so a
killed run never leaves a torn last line; the cost is linear in the rows written so far
(measured here: 1000 rows × 40 columns, 0.77 MB, rewritten with fsync in about 18 ms — the
demo writes 121 rows), small beside the steps between two rows of any real bed.
"""

from __future__ import annotations

import csv
import io
import json

from . import atomic, totals
from .base import Writer
from .figures import global_figures
from .units import columns_meta


def series_figures(simulation, before: dict | None = None) -> dict:
    """One row: the global figures, the factory and outlet totals, and their rates since the
    row ``before`` (the previous row's figures, None for the first)."""
    figures = {**global_figures(simulation), **totals.totals(simulation)}
    figures.update(totals.rates(figures, before))
    return figures


class SeriesCSV(Writer):
    """Global figures over time (``series.csv``)."""

    type = "series_csv"
    summary = ("a CSV time series of energies, contact count, mass in the domain and wall "
               "loads (series.csv)")
    file_name = "series.csv"
    meta_name = "series.meta.json"
    extra_files = [meta_name]

    def start(self, simulation, directory, resume_step=None):
        super().start(simulation, directory, resume_step)
        self.path = self.directory / self.file_name
        self.columns = list(series_figures(simulation))
        self.rows: list[list[str]] = []
        self.previous = None
        if resume_step is not None and self.path.exists():
            with open(self.path, newline="") as handle:
                reader = csv.reader(handle)
                header = next(reader, None)
                if header == self.columns:
                    step = self.columns.index("step")
                    self.rows = [row for row in reader
                                 if len(row) == len(header) and int(row[step]) <= resume_step]
                self.previous = self._last_on_schedule(simulation, resume_step + 1)
        atomic.write_text(self.directory / self.meta_name,
                          json.dumps(columns_meta(self.columns), indent=2,
                                     ensure_ascii=False) + "\n")

    def write(self, simulation):
        step = self.columns.index("step")
        self.rows = [row for row in self.rows if int(row[step]) != simulation.step]
        if self.previous is not None and self.previous["step"] >= simulation.step:
            # the same step written again (the run's last write)
            self.previous = self._last_on_schedule(simulation, simulation.step)
        figures = series_figures(simulation, self.previous)
        self.rows.append([repr(figures[c]) if isinstance(figures[c], float) else str(figures[c])
                          for c in self.columns])
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(self.columns)
        writer.writerows(self.rows)
        atomic.write_text(self.path, buffer.getvalue())
        if simulation.step % self._steps_between_rows(simulation) == 0:
            self.previous = figures

    def _steps_between_rows(self, simulation) -> int:
        # the step in use once the run is set up; a simulation written without being run (a
        # script placing particles by hand) has only its requested or Rayleigh step
        dt = getattr(simulation, "_dt", None)
        return self.interval(dt if dt is not None else simulation.dt)

    def _last_on_schedule(self, simulation, before: int) -> dict | None:
        """The last row kept before step ``before`` at a multiple of this writer's interval, as
        numbers. Rates count
        from rows on the schedule only: a run writes one more row where it ends, and a run
        continued from there (resumed, or extended) must give the next row the rates an
        uninterrupted run gives it."""
        step = self.columns.index("step")
        between = self._steps_between_rows(simulation)
        for row in reversed(self.rows):
            if int(row[step]) % between == 0 and int(row[step]) < before:
                return {c: float(v) for c, v in zip(self.columns, row, strict=True)}
        return None

    def files(self):
        return [self.file_name, self.meta_name]
