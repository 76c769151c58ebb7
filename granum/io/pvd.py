"""ParaView time series index (.pvd): one ``DataSet`` entry per frame file.

meshio writes the frames but has no .pvd writer, so the index is built with
:mod:`xml.etree.ElementTree` (not hand-written strings) and rewritten atomically after every
frame: a run killed at any moment leaves an index that lists only complete frames.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from pathlib import Path

from . import atomic


def read_entries(path) -> list[tuple[float, int, str]]:
    """``(time, step, relative file name)`` of each frame an index lists, in its order (entries
    whose file is not a granum frame name are skipped)."""
    entries = []
    for entry in ElementTree.parse(path).getroot().iter("DataSet"):
        step = frame_step(entry.get("file"))
        if step is not None:
            entries.append((float(entry.get("timestep")), step, entry.get("file")))
    return entries


class TimeSeries:
    """The frames of one series: ``(time, step, relative file name)``."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self.frames: list[tuple[float, int, str]] = []

    def load(self, keep_until_step: int | None) -> None:
        """Read an existing index, keeping frames at steps ≤ ``keep_until_step``."""
        self.frames = []
        if keep_until_step is None or not self.path.exists():
            return
        self.frames = [f for f in read_entries(self.path) if f[1] <= keep_until_step]

    def add(self, time: float, step: int, file: str) -> None:
        self.frames = [f for f in self.frames if f[1] != step]
        self.frames.append((time, step, file))
        self.save()

    def save(self) -> None:
        root = ElementTree.Element("VTKFile", type="Collection", version="0.1",
                                   byte_order="LittleEndian")
        collection = ElementTree.SubElement(root, "Collection")
        for time, _step, file in self.frames:
            ElementTree.SubElement(collection, "DataSet", timestep=repr(time), group="",
                                   part="0", file=file)
        ElementTree.indent(root)
        text = ElementTree.tostring(root, encoding="unicode", xml_declaration=True)
        atomic.write_text(self.path, text + "\n")


def write_mesh(path: Path, mesh) -> None:
    """Write a meshio mesh as .vtu (binary, zlib-compressed) atomically, with its field data
    (:mod:`granum.io.vtu_fields`)."""
    import meshio

    from .vtu_fields import insert_field_data

    with atomic.atomic_path(path) as temporary:
        meshio.write(temporary, mesh, file_format="vtu")
        insert_field_data(temporary, mesh.field_data)  # meshio writes none


def frame_name(prefix: str, step: int) -> str:
    """Frames are named by step (``particles/particles_0000001000.vtu``), so a resumed run
    writes the same names as an uninterrupted one."""
    return f"{prefix}/{prefix}_{step:010d}.vtu"


def frame_step(name: str | None) -> int | None:
    try:
        return int(Path(name).stem.rsplit("_", 1)[1])
    except (TypeError, ValueError, IndexError):
        return None
