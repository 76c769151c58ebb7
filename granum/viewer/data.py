"""What the viewer reads from a run folder, and the compact binary it sends to the page.

Everything is read from the files a run writes (``particles.pvd`` and its frames,
``walls.pvd`` and its frames, ``series.csv`` with its ``series.meta.json`` sidecar), never
from a running simulation, so the viewer shows a finished run and one in progress alike: the
``.pvd`` indexes are re-read whenever they change on disk (they are replaced atomically after
every frame, :mod:`granum.io.pvd`, so a read never sees a torn index). The index and frame
reading is :mod:`granum.io.frame_reader`'s, the layer ``granum.open_run`` reads with.

A frame goes to the page as one little-endian message: a 4-byte length, a JSON header padded
with spaces to a multiple of 4 bytes, then float32 arrays (positions, radii, the chosen field)
— about 20 bytes a particle, which the page hands to WebGL without parsing. float32 keeps
positions to 1e-7 relative: 0.1 µm in a 1 m domain, far below a pixel.
"""

from __future__ import annotations

import csv
import json
import threading
from pathlib import Path

import numpy as np

from ..errors import ConfigurationError
from ..io.frame_reader import FrameSeries, ParticleFrame, RunReadError, WallFrame


def pack(header: dict, arrays: list[np.ndarray]) -> bytes:
    """One message: uint32 header length, JSON header (space-padded to 4 bytes), then the
    arrays as little-endian float32/uint32 back to back (each a multiple of 4 bytes, so the
    page can view them in place)."""
    text = json.dumps(header).encode()
    text += b" " * (-len(text) % 4)
    parts = [np.uint32(len(text)).tobytes(), text]
    for array in arrays:
        parts.append(np.ascontiguousarray(array).astype(array.dtype.newbyteorder("<"),
                                                        copy=False).tobytes())
    return b"".join(parts)


def scalar(values: np.ndarray) -> np.ndarray:
    """A field as one number per point: vectors by their magnitude (speed for velocity)."""
    values = np.asarray(values, dtype=np.float64)
    if values.ndim == 1:
        return values
    return np.sqrt(np.sum(values ** 2, axis=tuple(range(1, values.ndim))))


def _finite_range(values: np.ndarray) -> tuple[float, float] | None:
    finite = values[np.isfinite(values)]
    return (float(finite.min()), float(finite.max())) if len(finite) else None


class RunFolder:
    """The viewable content of one run folder."""

    def __init__(self, folder):
        self.folder = Path(folder)
        if not self.folder.is_dir():
            raise ConfigurationError("RUN_FOLDER", str(folder),
                                     "an existing folder written by granum run (or Runner)")
        self._particles = FrameSeries(self.folder / "particles.pvd", ParticleFrame)
        self._walls = FrameSeries(self.folder / "walls.pvd", WallFrame)
        # the server answers requests from several threads; the series keep a small cache
        self._lock = threading.Lock()
        # (field, frame file, step, time, mtime) -> the field's (min, max) in that frame, or None
        # when it has no finite value: a run's colour range is read from each frame once
        self._ranges: dict = {}

    def prefetch(self) -> None:
        """Read the first particle frame into the cache (the server does it at start, while
        the browser opens). Not the whole run's colour range: reading every frame then would
        slow the first draw; the page asks for it (:meth:`run_range`) once that is on screen."""
        frames = self.particle_frames()
        if frames:
            _ = frames[0].mesh

    def _relative(self, frame) -> str:
        return frame.path.relative_to(self.folder).as_posix()

    def _listed(self, series: FrameSeries) -> list:
        """The frames a series lists whose file exists (none before the first is written)."""
        with self._lock:
            try:
                frames = list(series)
            except RunReadError:
                return []
        # a hand-edited index may name a file that is gone: nothing to show for it
        return [f for f in frames if f.path.is_file()]

    def particle_frames(self) -> list[ParticleFrame]:
        return self._listed(self._particles)

    def wall_frames(self) -> list[WallFrame]:
        return self._listed(self._walls)

    def index(self) -> dict:
        """What the page needs to lay out its controls: frame times, fields, series columns."""
        frames = self.particle_frames()
        fields = []
        if frames:
            # the first frame: the one the page shows first, so this read fills the cache
            fields = [{"name": name, "components": int(np.prod(np.shape(v)[1:], dtype=int))}
                      for name, v in frames[0].mesh.point_data.items()]
        columns = self.series_columns()
        return {"folder": str(self.folder.resolve()), "frames": [f.time for f in frames],
                "wall_frames": [f.time for f in self.wall_frames()], "fields": fields,
                "series": columns, "has_series": bool(columns)}

    def _frame_range(self, frame, field: str) -> tuple[float, float] | None:
        # the file's mtime too: a run resumed from an earlier checkpoint rewrites its frames
        # under the same names
        key = (field, frame.path.name, frame.step, frame.time, frame.path.stat().st_mtime_ns)
        if key not in self._ranges:
            data = frame.mesh.point_data
            self._ranges[key] = _finite_range(scalar(data[field])) if field in data else None
        return self._ranges[key]

    def run_range(self, field: str) -> dict:
        """The field's range over every particle frame listed so far (a run in progress: the
        frames so far): ``{"field", "min", "max", "frames"}``. Each frame is read for it once
        per field; a frame without the field or without finite values adds nothing."""
        frames = self.particle_frames()
        if frames and field not in frames[0].mesh.point_data:
            raise ConfigurationError("field", field, "one of " + ", ".join(
                frames[0].mesh.point_data))
        found = [r for r in (self._frame_range(f, field) for f in frames) if r is not None]
        low, high = (min(r[0] for r in found), max(r[1] for r in found)) if found else (0, 0)
        return {"field": field, "min": float(low), "max": float(high), "frames": len(frames)}

    def particles(self, frame: int, field: str | None) -> tuple[dict, list[np.ndarray]]:
        """Frame ``frame``'s positions, radii and ``field`` (vectors as magnitudes); the
        header's ``min``/``max`` is the field's range in this frame (the whole run's comes from
        :meth:`run_range`, ``/api/range``)."""
        frames = self.particle_frames()
        if not 0 <= frame < len(frames):
            raise ConfigurationError("frame", frame, f"a whole number in [0, {len(frames) - 1}]"
                                     if frames else "none: the run has no particle frames yet")
        shown = frames[frame]
        mesh = shown.mesh
        count = len(mesh.points)
        radius = mesh.point_data.get("radius")
        radius = np.zeros(count) if radius is None else np.asarray(radius, dtype=np.float64)
        if field is None or field == "":
            field = "radius"
        if field not in mesh.point_data:
            raise ConfigurationError("field", field, "one of " + ", ".join(mesh.point_data))
        values = scalar(mesh.point_data[field])
        low, high = self._frame_range(shown, field) or (0.0, 0.0)
        header = {"frame": frame, "time": shown.time, "file": self._relative(shown),
                  "count": count, "field": field, "min": low, "max": high}
        return header, [np.asarray(mesh.points, dtype=np.float32).reshape(-1),
                        radius.astype(np.float32), values.astype(np.float32)]

    def walls(self, time: float) -> tuple[dict, list[np.ndarray]]:
        """The wall frame nearest ``time`` (walls may be written on another schedule)."""
        frames = self.wall_frames()
        if not frames:
            return {"frame": None, "time": None, "triangles": 0, "vertices": 0}, []
        with self._lock:
            nearest = self._walls.at(time)
        mesh = nearest.mesh
        triangles = [block.data for block in mesh.cells if block.type == "triangle"]
        # a quad (a mesh exported from CAD) as two triangles
        triangles += [block.data[:, k] for block in mesh.cells if block.type == "quad"
                      for k in ([0, 1, 2], [0, 2, 3])]
        triangles = (np.vstack(triangles) if triangles else np.zeros((0, 3))).astype(np.uint32)
        header = {"frame": nearest.index, "time": nearest.time, "file": self._relative(nearest),
                  "triangles": len(triangles), "vertices": len(mesh.points)}
        return header, [np.asarray(mesh.points, dtype=np.float32).reshape(-1),
                        triangles.reshape(-1)]

    def series_columns(self) -> list[str]:
        path = self.folder / "series.csv"
        if not path.is_file():
            return []
        with open(path, newline="") as handle:
            return next(csv.reader(handle), [])

    def series(self) -> dict:
        """``series.csv`` as columns of numbers, with units from ``series.meta.json``."""
        path = self.folder / "series.csv"
        if not path.is_file():
            return {"columns": [], "data": {}, "units": {}}
        with open(path, newline="") as handle:
            rows = list(csv.reader(handle))
        header, rows = (rows[0], rows[1:]) if rows else ([], [])
        rows = [row for row in rows if len(row) == len(header)]
        data = {}
        for k, name in enumerate(header):
            try:
                values = [float(row[k]) for row in rows]
                # JSON has no NaN or infinity: a gap in the plot instead
                data[name] = [v if np.isfinite(v) else None for v in values]
            except ValueError:
                continue  # a text column: nothing to plot
        units = {}
        meta = self.folder / "series.meta.json"
        if meta.is_file():
            try:
                columns = json.loads(meta.read_text()).get("columns", {})
                units = {name: str(entry.get("unit", "")) for name, entry in columns.items()
                         if isinstance(entry, dict)}
            except (ValueError, AttributeError):
                units = {}
        return {"columns": list(data), "data": data, "units": units}
