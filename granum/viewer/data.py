"""What the viewer reads from a run folder, and the compact binary it sends to the page.

Everything is read from the files a run writes (``particles.pvd`` and its frames,
``walls.pvd`` and its frames, ``series.csv`` with its ``series.meta.json`` sidecar), never
from a running simulation, so the viewer shows a finished run and one in progress alike: the
``.pvd`` indexes are re-read whenever they change on disk (they are replaced atomically after
every frame, :mod:`granum.io.pvd`, so a read never sees a torn index).

A frame goes to the page as one little-endian message: a 4-byte length, a JSON header padded
with spaces to a multiple of 4 bytes, then float32 arrays (positions, radii, the chosen field)
— about 20 bytes a particle, which the page hands to WebGL without parsing. float32 keeps
positions to 1e-7 relative: 0.1 µm in a 1 m domain, far below a pixel.
"""

from __future__ import annotations

import csv
import json
import threading
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import numpy as np

from ..errors import ConfigurationError


def read_index(path: Path) -> list[tuple[float, str]]:
    """``(time, relative file)`` of every frame a ``.pvd`` lists whose file exists, by time."""
    if not path.is_file():
        return []
    try:
        root = ElementTree.parse(path).getroot()
    except ElementTree.ParseError:
        return []  # never torn (atomic writes), but a hand-edited index may be broken
    frames = []
    for entry in root.iter("DataSet"):
        name = entry.get("file")
        try:
            time = float(entry.get("timestep"))
        except (TypeError, ValueError):
            continue  # no time: nowhere to put it on the slider
        if name and np.isfinite(time) and (path.parent / name).is_file():
            frames.append((time, name))
    return sorted(frames, key=lambda frame: frame[0])


def nearest(times: list[float], time: float) -> int | None:
    """Index of the entry of ``times`` (sorted) nearest ``time``; the earlier on a tie."""
    if not times:
        return None
    i = int(np.searchsorted(times, time))
    if i == 0:
        return 0
    if i == len(times):
        return len(times) - 1
    return i if times[i] - time < time - times[i - 1] else i - 1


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


def read_frame(path: Path):
    """A VTU frame as a meshio mesh. meshio 5.3 cannot read back a frame with no points (it
    concatenates zero compressed blocks and fails), which is what a factory-fed run writes
    before its first particle; such a frame is read as an empty mesh with the fields its XML
    header names."""
    import meshio

    try:
        return meshio.read(path)
    except ValueError:
        root = ElementTree.parse(path).getroot()
        piece = root.find("./UnstructuredGrid/Piece")
        if piece is None or int(piece.get("NumberOfPoints", "-1")) != 0:
            raise
        fields = {}
        for array in piece.iterfind("./PointData/DataArray"):
            components = int(array.get("NumberOfComponents", "1"))
            shape = (0,) if components == 1 else (0, components)
            fields[array.get("Name")] = np.zeros(shape)
        return meshio.Mesh(np.zeros((0, 3)), [], point_data=fields)


class _Cache:
    """Frames by (file, modification time): a frame is read once, however often the
    page asks for it (play loops, field changes). Kept small: a 50,000-particle frame is a few
    MB as float64."""

    def __init__(self, size: int = 8):
        self.size = size
        self.items: dict = {}
        self.lock = threading.Lock()

    def get(self, path: Path):
        key = (str(path), path.stat().st_mtime_ns)
        with self.lock:
            if key in self.items:
                return self.items[key]
        mesh = read_frame(path)
        with self.lock:
            self.items[key] = mesh
            while len(self.items) > self.size:
                self.items.pop(next(iter(self.items)))
        return mesh


class RunFolder:
    """The viewable content of one run folder."""

    def __init__(self, folder):
        self.folder = Path(folder)
        if not self.folder.is_dir():
            raise ConfigurationError("RUN_FOLDER", str(folder),
                                     "an existing folder written by granum run (or Runner)")
        self._cache = _Cache()

    def prefetch(self) -> None:
        """Read the first particle frame into the cache (the server does it at start, while
        the browser opens)."""
        frames = self.particle_frames()
        if frames:
            self._cache.get(self.folder / frames[0][1])

    def particle_frames(self) -> list[tuple[float, str]]:
        return read_index(self.folder / "particles.pvd")

    def wall_frames(self) -> list[tuple[float, str]]:
        return read_index(self.folder / "walls.pvd")

    def index(self) -> dict:
        """What the page needs to lay out its controls: frame times, fields, series columns."""
        frames = self.particle_frames()
        fields = []
        if frames:
            # the first frame: the one the page shows first, so this read fills the cache
            mesh = self._cache.get(self.folder / frames[0][1])
            fields = [{"name": name, "components": int(np.prod(np.shape(v)[1:], dtype=int))}
                      for name, v in mesh.point_data.items()]
        columns = self.series_columns()
        return {"folder": str(self.folder.resolve()), "frames": [t for t, _ in frames],
                "wall_frames": [t for t, _ in self.wall_frames()], "fields": fields,
                "series": columns, "has_series": bool(columns)}

    def particles(self, frame: int, field: str | None) -> tuple[dict, list[np.ndarray]]:
        frames = self.particle_frames()
        if not 0 <= frame < len(frames):
            raise ConfigurationError("frame", frame, f"a whole number in [0, {len(frames) - 1}]"
                                     if frames else "none: the run has no particle frames yet")
        time, name = frames[frame]
        mesh = self._cache.get(self.folder / name)
        count = len(mesh.points)
        radius = mesh.point_data.get("radius")
        radius = np.zeros(count) if radius is None else np.asarray(radius, dtype=np.float64)
        if field is None or field == "":
            field = "radius"
        if field not in mesh.point_data:
            raise ConfigurationError("field", field, "one of " + ", ".join(mesh.point_data))
        values = scalar(mesh.point_data[field])
        finite = values[np.isfinite(values)]
        low, high = (float(finite.min()), float(finite.max())) if len(finite) else (0.0, 0.0)
        header = {"frame": frame, "time": time, "file": name, "count": count, "field": field,
                  "min": low, "max": high}
        return header, [np.asarray(mesh.points, dtype=np.float32).reshape(-1),
                        radius.astype(np.float32), values.astype(np.float32)]

    def walls(self, time: float) -> tuple[dict, list[np.ndarray]]:
        """The wall frame nearest ``time`` (walls may be written on another schedule)."""
        frames = self.wall_frames()
        i = nearest([t for t, _ in frames], time)
        if i is None:
            return {"frame": None, "time": None, "triangles": 0, "vertices": 0}, []
        wall_time, name = frames[i]
        mesh = self._cache.get(self.folder / name)
        triangles = [block.data for block in mesh.cells if block.type == "triangle"]
        # a quad (a mesh exported from CAD) as two triangles
        triangles += [block.data[:, k] for block in mesh.cells if block.type == "quad"
                      for k in ([0, 1, 2], [0, 2, 3])]
        triangles = (np.vstack(triangles) if triangles else np.zeros((0, 3))).astype(np.uint32)
        header = {"frame": i, "time": wall_time, "file": name, "triangles": len(triangles),
                  "vertices": len(mesh.points)}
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
