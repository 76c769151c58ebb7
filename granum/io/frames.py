"""What the VTK writers share: one frame file per output step plus a ``.pvd`` time series,
trimmed back to the resumed step when a run continues from a checkpoint."""

from __future__ import annotations

from pathlib import Path

from .base import Writer
from .pvd import TimeSeries, frame_name, write_mesh


def remove_frames_after(folder: Path, prefix: str, step: int) -> None:
    """Delete frames of ``prefix`` written after ``step`` (a resumed run writes them again)."""
    for path in folder.glob(f"{prefix}_*.vtu"):
        try:
            frame = int(path.stem.rsplit("_", 1)[1])
        except ValueError:
            continue
        if frame > step:
            path.unlink(missing_ok=True)


class FrameSeriesWriter(Writer):
    """A writer of ``<prefix>.pvd`` + ``<prefix>/<prefix>_<step>.vtu``; subclasses build the
    frame in ``mesh(simulation)`` (a meshio.Mesh, or None to skip the frame)."""

    prefix = ""

    def start(self, simulation, directory, resume_step=None):
        super().start(simulation, directory, resume_step)
        (self.directory / self.prefix).mkdir(parents=True, exist_ok=True)
        self.series = TimeSeries(self.directory / f"{self.prefix}.pvd")
        self.series.load(resume_step)
        if resume_step is not None:
            # the index first, then the frames: a run killed in between (or before its first
            # new frame) leaves an index that lists only frames that exist
            self.series.save()
            remove_frames_after(self.directory / self.prefix, self.prefix, resume_step)

    def mesh(self, simulation):
        raise NotImplementedError

    def write(self, simulation):
        mesh = self.mesh(simulation)
        if mesh is None:
            return
        name = frame_name(self.prefix, simulation.step)
        write_mesh(self.directory / name, mesh)
        self.series.add(simulation.time, simulation.step, name)

    def files(self):
        """The index, once it exists: a series that wrote no frame (a walls_vtk of a case
        without walls) has no file to name in the run's file list."""
        name = f"{self.prefix}.pvd"
        if self.directory is not None and not (self.directory / name).is_file():
            return []
        return [name]
